// The convergence study's plan and analysis: every integrator from one initial state over one
// strain window, errors against a tight BDF reference, observed orders, work-precision.
#include "oobleck/app/study_convergence.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include "oobleck/integrators/registry.hpp"
#include "oobleck/util/errors.hpp"

namespace oobleck {

namespace {

constexpr double nan = ConvergenceMeasurement::unknown;

// The integrator table says which methods are swept by rtol and which by dt, and the order
// Richardson extrapolation of a fixed-step method assumes.
bool is_adaptive(const std::string& m) { return integrator_named(m, "--methods").adaptive(); }
int nominal_order(const std::string& m) { return integrator_named(m, "--methods").order; }

ConvergencePoint point(const std::string& method, const std::string& kind, double parameter,
                       const std::vector<std::string>& window_keys, const std::vector<std::string>& keys) {
  ConvergencePoint p;
  p.method = kind == "reference" ? "reference" : method;
  p.kind = kind;
  p.parameter = parameter;
  p.run.name = kind == "reference" ? fmt::format("reference-bdf-rtol{:g}", parameter)
                                   : fmt::format("{}-{}{:g}", method, kind, parameter);
  p.run.overrides = window_keys;
  p.run.overrides.push_back("integrator.method=" + method);
  p.run.overrides.insert(p.run.overrides.end(), keys.begin(), keys.end());
  return p;
}

// Relative L2 distance of two η_r series at the same rows (NaN if they do not align).
double series_error(const RunRecord& a, const RunRecord& ref) {
  const auto& sa = a.series.column("strain");
  const auto& sr = ref.series.column("strain");
  if (sa.size() != sr.size() || sa.empty()) return nan;
  const auto& ea = a.series.column("viscosity");
  const auto& er = ref.series.column("viscosity");
  double num = 0, den = 0;
  for (std::size_t k = 0; k < sa.size(); ++k) {
    if (std::abs(sa[k] - sr[k]) > 1e-9 * std::max(1.0, std::abs(sr[k]))) return nan;
    num += (ea[k] - er[k]) * (ea[k] - er[k]);
    den += er[k] * er[k];
  }
  return den > 0 ? std::sqrt(num / den) : nan;
}

// The snapshot at the run's end strain (null if the run stopped before it).
const Snapshot* final_snapshot(const RunRecord& r) {
  if (r.snapshots.empty()) return nullptr;
  const Snapshot& s = r.snapshots.back();
  return std::abs(s.strain - r.end_strain) <= 1e-9 * std::max(1.0, std::abs(r.end_strain)) ? &s : nullptr;
}

// Status and counters of one run's record.
ConvergenceMeasurement costs_of(const RunRecord& r) {
  ConvergenceMeasurement t;
  t.status = r.status;
  t.wall = r.stats.wall_seconds;
  t.rhs = static_cast<double>(r.stats.rhs_evals);
  t.steps = static_cast<double>(r.stats.steps);
  t.newton = static_cast<double>(r.stats.newton_iters);
  t.error_test_fails = static_cast<double>(r.stats.error_test_fails);
  t.nonlinear_fails = static_cast<double>(r.stats.nonlinear_fails);
  if (r.series.rows()) t.final_viscosity = r.series.column("viscosity").back();
  return t;
}

// Points of the plan that belong to method m (indices into plan.points).
std::vector<std::size_t> points_of(const ConvergencePlan& plan, const std::string& m) {
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < plan.points.size(); ++k)
    if (plan.points[k].method == m) out.push_back(k);
  return out;
}

// The fit uses the asymptotic range only: a run whose η_r series is off by more than
// kAsymptoticError (an unstable explicit step, a tolerance too loose to follow the contacts)
// would fit the stability cliff, not the order. Also sets the local orders of the points.
ObservedOrder observed_order(const ConvergencePlan& plan, const std::string& m, ConvergenceAnalysis& a) {
  constexpr double kAsymptoticError = 0.1;
  ObservedOrder order;
  order.method = m;
  order.adaptive = is_adaptive(m);
  const std::vector<std::size_t> pts = points_of(plan, m);
  std::vector<double> x, e, p;
  for (std::size_t k : pts) {
    const ConvergenceMeasurement& t = a.points[k];
    if (!(t.eta_error <= kAsymptoticError)) {
      order.excluded += std::isfinite(t.eta_error) ? 1 : 0;
      continue;
    }
    x.push_back(plan.points[k].parameter), e.push_back(t.eta_error), p.push_back(t.position_rms);
  }
  order.eta = log_log_slope(x, e);
  order.position = log_log_slope(x, p);
  for (std::size_t k = 1; k < pts.size(); ++k)
    a.points[pts[k]].local_order = log_log_slope({plan.points[pts[k - 1]].parameter, plan.points[pts[k]].parameter},
                                                 {a.points[pts[k - 1]].eta_error, a.points[pts[k]].eta_error});
  return order;
}

// RMS distance to the reference of the Richardson extrapolant of the final positions.
double extrapolated_position_distance(const Snapshot& sc, const Snapshot& sf, const Snapshot& sr, double q) {
  double psum = 0;
  const auto& box = sr.configuration.box;
  for (std::size_t i = 0; i < sr.configuration.size(); ++i) {
    const Vec3 step = box.minimum_image(sf.configuration.positions[i] - sc.configuration.positions[i], sr.strain);
    const Vec3 extrapolated = sf.configuration.positions[i] + step / q;
    const double d = box.minimum_image(extrapolated - sr.configuration.positions[i], sr.strain).norm();
    psum += d * d;
  }
  return std::sqrt(psum / static_cast<double>(std::max<std::size_t>(1, sr.configuration.size())));
}

// Richardson extrapolation from the two finest finished fixed-step runs of method m (none if fewer).
std::optional<RichardsonCheck> richardson_check(const ConvergencePlan& plan, const std::string& m,
                                                const ConvergenceAnalysis& a, const std::vector<StudyRun>& runs) {
  std::vector<std::size_t> done;
  for (std::size_t k : points_of(plan, m))
    if (runs[k].record && a.points[k].status == "finished" && std::isfinite(a.points[k].eta_error) &&
        final_snapshot(*runs[k].record))
      done.push_back(k);
  if (done.size() < 2) return std::nullopt;
  std::sort(done.begin(), done.end(),
            [&](std::size_t x, std::size_t y) { return plan.points[x].parameter > plan.points[y].parameter; });
  const std::size_t coarse = done[done.size() - 2], fine = done.back();
  RichardsonCheck r;
  r.method = m;
  r.order_used = nominal_order(m);
  r.coarse_dt = plan.points[coarse].parameter;
  r.fine_dt = plan.points[fine].parameter;
  const double q = std::pow(r.coarse_dt / r.fine_dt, r.order_used) - 1;
  const RunRecord& rc = *runs[coarse].record;
  const RunRecord& rf = *runs[fine].record;
  const RunRecord& rr = *runs[0].record;
  const auto& ec = rc.series.column("viscosity");
  const auto& ef = rf.series.column("viscosity");
  const auto& er = rr.series.column("viscosity");
  double num = 0, den = 0;
  for (std::size_t k = 0; k < er.size(); ++k) {
    const double extrapolated = ef[k] + (ef[k] - ec[k]) / q;
    num += (extrapolated - er[k]) * (extrapolated - er[k]);
    den += er[k] * er[k];
  }
  r.eta_distance = std::sqrt(num / den);
  r.finest_eta_error = a.points[fine].eta_error;
  r.position_distance =
      extrapolated_position_distance(*final_snapshot(rc), *final_snapshot(rf), *final_snapshot(rr), q);
  r.finest_position_error = a.points[fine].position_rms;
  return r;
}

// Errors of every finished run against the reference's series and final positions.
void measure_against_reference(const std::vector<StudyRun>& runs, ConvergenceAnalysis& a) {
  const RunRecord& ref = *runs[0].record;
  const Snapshot& ref_final = *final_snapshot(ref);
  for (std::size_t k = 1; k < runs.size(); ++k) {
    ConvergenceMeasurement& t = a.points[k];
    if (!runs[k].record || t.status != "finished") continue;
    t.eta_error = series_error(*runs[k].record, ref);
    if (const Snapshot* f = final_snapshot(*runs[k].record)) {
      const PositionDistance d = position_distance(*f, ref_final);
      t.position_rms = d.rms;
      t.position_max = d.max;
    }
  }
}

}  // namespace

void check_convergence_study(const ConvergenceStudy& s) {
  if (s.methods.empty()) throw InputError("--methods: no method given");
  for (const auto& m : s.methods) integrator_named(m, "--methods");  // a row, or InputError listing the rows
  parse_decades(s.rtol, "--rtol");
  parse_halvings(s.dt, "--dt");
  if (s.rows < 1) throw InputError("--rows must be >= 1");
}

ConvergencePlan plan_convergence(const ConvergenceStudy& s, const StudyContext& c) {
  check_convergence_study(s);
  const std::vector<double> rtols = parse_decades(s.rtol, "--rtol");
  const std::vector<double> dts = parse_halvings(s.dt, "--dt");
  ConvergencePlan plan;
  plan.window = c.strain;
  plan.methods = s.methods;
  plan.target_errors = s.target_errors;
  const double window = c.strain;
  const double largest_dt = *std::max_element(dts.begin(), dts.end());
  if (largest_dt > window / s.rows * (1 + 1e-9))
    std::fprintf(stderr,
                 "convergence study: dt %g exceeds the row spacing %g (strain %g / %d rows): fixed-step runs land on "
                 "every row, so larger steps are cut to it (use fewer --rows)\n",
                 largest_dt, window / s.rows, window, s.rows);
  const double ratio = plan.atol_ratio =
      s.atol_ratio.value_or(c.parameters.integrator.atol / c.parameters.integrator.rtol);
  const double reference_rtol = plan.reference_rtol =
      s.reference_rtol.value_or(*std::min_element(rtols.begin(), rtols.end()) / 100);
  if (!(reference_rtol > 1e-14))
    throw InputError(fmt::format("the reference rtol {} is below CVODE's floor 1e-14", reference_rtol));
  const std::vector<std::string> window_keys = {fmt::format("run.strain={}", toml_value_text(window)),
                                                fmt::format("run.output_interval={}", toml_value_text(window / s.rows)),
                                                fmt::format("run.snapshot_interval={}", toml_value_text(window)),
                                                fmt::format("run.checkpoint_interval={}", toml_value_text(window))};
  plan.points.push_back(
      point("bdf", "reference", reference_rtol, window_keys,
            {"integrator.rtol=" + toml_value_text(reference_rtol),
             "integrator.atol=" + toml_value_text(reference_rtol * ratio), "integrator.rhs_tolerance=0"}));
  for (const auto& m : s.methods) {
    if (is_adaptive(m))
      for (double r : rtols)
        plan.points.push_back(
            point(m, "rtol", r, window_keys,
                  {"integrator.rtol=" + toml_value_text(r), "integrator.atol=" + toml_value_text(r * ratio)}));
    else
      for (double dt : dts)
        plan.points.push_back(point(m, "dt", dt, window_keys, {"integrator.dt=" + toml_value_text(dt)}));
  }
  return plan;
}

CostAtError cost_at_error(const std::vector<const ConvergenceMeasurement*>& points, double target, double strain) {
  std::vector<const ConvergenceMeasurement*> pts = points;
  std::erase_if(pts, [](const ConvergenceMeasurement* p) { return !(p->eta_error > 0) || !(p->wall > 0); });
  CostAtError c;
  c.target_error = target;
  if (pts.empty()) {
    c.bound = "no data";
    return c;
  }
  std::sort(pts.begin(), pts.end(), [](const auto* a, const auto* b) { return a->wall < b->wall; });
  if (pts.front()->eta_error <= target) {
    c.seconds_per_strain = pts.front()->wall / strain;
    c.rhs_evals_per_strain = pts.front()->rhs / strain;
    c.bound = "upper";  // the cheapest run tested is already this accurate
    return c;
  }
  for (std::size_t k = 0; k + 1 < pts.size(); ++k) {
    const ConvergenceMeasurement& a = *pts[k];
    const ConvergenceMeasurement& b = *pts[k + 1];
    if (a.eta_error >= target && b.eta_error <= target) {
      const double f = std::log(target / a.eta_error) / std::log(b.eta_error / a.eta_error);
      const double la = std::log(a.wall), lb = std::log(b.wall);
      const double ra = std::log(std::max(a.rhs, 1.0)), rb = std::log(std::max(b.rhs, 1.0));
      c.seconds_per_strain = std::exp(la + f * (lb - la)) / strain;
      c.rhs_evals_per_strain = std::exp(ra + f * (rb - ra)) / strain;
      c.bound = "interpolated";
      return c;
    }
  }
  c.bound = "not reached";
  return c;
}

ConvergenceAnalysis analyse_convergence(const ConvergencePlan& plan, const std::vector<StudyRun>& runs) {
  ConvergenceAnalysis a;
  a.points.resize(plan.points.size());
  for (std::size_t k = 0; k < runs.size(); ++k)
    if (runs[k].record) a.points[k] = costs_of(*runs[k].record);
  const StudyRun& ref = runs.front();
  a.n = ref.record ? ref.record->initial.size() : 0;
  a.phi = ref.record ? ref.record->initial.volume_fraction() : nan;
  a.have_reference = ref.record && a.points[0].status == "finished" && final_snapshot(*ref.record);
  if (a.have_reference) measure_against_reference(runs, a);
  for (const auto& m : plan.methods) {
    a.orders.push_back(observed_order(plan, m, a));
    if (is_adaptive(m) || !a.have_reference) continue;
    if (auto r = richardson_check(plan, m, a, runs)) a.richardson.push_back(*r);
  }
  // The reference is confirmed when some extrapolant lands much closer to it than the finest
  // run of its method: a wrong reference would stop every error (and the extrapolant) at its own error.
  for (const RichardsonCheck& r : a.richardson)
    if (std::isfinite(r.eta_ratio()) && !(a.best_ratio <= r.eta_ratio()))
      a.best_ratio = r.eta_ratio(), a.best_method = r.method;
  a.reference_confirmed = std::isfinite(a.best_ratio) && a.best_ratio < 0.3;
  for (const auto& m : plan.methods) {
    std::vector<const ConvergenceMeasurement*> pts;
    for (std::size_t k : points_of(plan, m)) pts.push_back(&a.points[k]);
    std::vector<CostAtError> per;
    for (double target : plan.target_errors) per.push_back(cost_at_error(pts, target, plan.window));
    a.costs.push_back(per);
  }
  for (std::size_t k = 1; k < a.points.size(); ++k) a.failed += a.points[k].status != "finished";
  return a;
}

}  // namespace oobleck
