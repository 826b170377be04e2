// The convergence study's plan and analysis: every integrator from one initial state over one
// strain window, errors against a tight BDF reference, observed orders, work-precision.
#include "oobleck/study/convergence.hpp"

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
  const bool reference = kind == "reference" || kind == "reference-check";
  p.method = reference ? kind : method;
  p.kind = kind;
  p.parameter = parameter;
  p.run.name =
      reference ? fmt::format("{}-bdf-rtol{:g}", kind, parameter) : fmt::format("{}-{}{:g}", method, kind, parameter);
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

// Local order between two points of one method.
double local_order_between(const ConvergencePlan& plan, const ConvergenceAnalysis& a, std::size_t k0, std::size_t k1) {
  return log_log_slope({plan.points[k0].parameter, plan.points[k1].parameter},
                       {a.points[k0].eta_error, a.points[k1].eta_error});
}

// Why a point with an error cannot enter the fit on its own ("" if it can): off the asymptotic
// range at the coarse end (> kAsymptoticError) or at the reference floor at the fine end.
std::string pointwise_exclusion(const ConvergenceMeasurement& t, const ConvergenceAnalysis& a) {
  if (t.eta_error > kAsymptoticError)
    return fmt::format("η_r error {:.3g} above {:g} % (unstable or far from asymptotic)", t.eta_error,
                       100 * kAsymptoticError);
  if (t.eta_error < a.eta_floor())
    return fmt::format("reference floor: η_r error {:.3g} within {:g}x the reference's own error {:.3g}", t.eta_error,
                       kFloorFactor, a.reference_eta_error);
  if (t.position_rms < a.position_floor())
    return fmt::format("reference floor: position error {:.3g} within {:g}x the reference's own error {:.3g}",
                       t.position_rms, kFloorFactor, a.reference_position_error);
  return "";
}

// Trims the ends of a fixed-step method's range (coarse to fine) while a local order differs
// from the nominal one by more than kOrderMargin, the worse end first, keeping two points.
void trim_to_asymptotic_range(const ConvergencePlan& plan, int nominal, std::vector<std::size_t>& kept,
                              ConvergenceAnalysis& a) {
  const auto drift = [&](std::size_t i, std::size_t j) {
    return std::abs(local_order_between(plan, a, kept[i], kept[j]) - nominal);
  };
  while (kept.size() > 2) {
    const double coarse = drift(0, 1), fine = drift(kept.size() - 2, kept.size() - 1);
    if (!(std::max(coarse, fine) > kOrderMargin)) break;
    const bool at_coarse = coarse >= fine;
    const std::size_t k = at_coarse ? kept.front() : kept.back();
    const double q = at_coarse ? local_order_between(plan, a, kept[0], kept[1])
                               : local_order_between(plan, a, kept[kept.size() - 2], kept.back());
    a.points[k].excluded_because =
        fmt::format("outside the asymptotic range: local order {:.3f} to its {} neighbour, nominal {} (margin {:g})", q,
                    at_coarse ? "finer" : "coarser", nominal, kOrderMargin);
    if (at_coarse)
      kept.erase(kept.begin());
    else
      kept.pop_back();
  }
}

// The fit uses the asymptotic range only: points above kAsymptoticError or at the reference
// floor are left out, then (fixed step) the ends whose local order drifts from the nominal
// one. Every point left out says why. Also sets the local orders of the points (plan order).
ObservedOrder observed_order(const ConvergencePlan& plan, const std::string& m, ConvergenceAnalysis& a) {
  ObservedOrder order;
  order.method = m;
  order.adaptive = is_adaptive(m);
  std::vector<std::size_t> pts = points_of(plan, m);
  for (std::size_t k = 1; k < pts.size(); ++k)
    a.points[pts[k]].local_order = local_order_between(plan, a, pts[k - 1], pts[k]);
  std::vector<std::size_t> kept;
  for (std::size_t k : pts) {
    ConvergenceMeasurement& t = a.points[k];
    if (!(t.eta_error > 0)) continue;  // unfinished, or no error measured
    t.excluded_because = pointwise_exclusion(t, a);
    if (t.excluded_because.empty()) kept.push_back(k);
  }
  std::sort(kept.begin(), kept.end(),
            [&](std::size_t x, std::size_t y) { return plan.points[x].parameter > plan.points[y].parameter; });
  if (!order.adaptive) trim_to_asymptotic_range(plan, nominal_order(m), kept, a);
  std::vector<double> x, e, p;
  for (std::size_t k : kept) {
    a.points[k].in_fit = true;
    x.push_back(plan.points[k].parameter), e.push_back(a.points[k].eta_error), p.push_back(a.points[k].position_rms);
  }
  for (std::size_t k : pts) order.excluded += !a.points[k].excluded_because.empty();
  order.fitted = static_cast<int>(kept.size());
  order.eta = log_log_slope(x, e);
  order.position = log_log_slope(x, p);
  order.asymptotic = !order.adaptive && kept.size() >= 2;
  for (std::size_t k = 1; order.asymptotic && k < kept.size(); ++k)
    order.asymptotic = std::abs(local_order_between(plan, a, kept[k - 1], kept[k]) - nominal_order(m)) <= kOrderMargin;
  return order;
}

// The reference's own error from the check run (BDF at kReferenceCheckFactor × its rtol).
void estimate_reference_error(const ConvergencePlan& plan, ConvergenceAnalysis& a) {
  for (std::size_t k = 1; k < plan.points.size(); ++k)
    if (plan.points[k].kind == "reference-check" && a.points[k].eta_error > 0) {
      a.reference_eta_error = a.points[k].eta_error / kReferenceCheckFactor;
      a.reference_position_error = a.points[k].position_rms / kReferenceCheckFactor;
    }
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

std::vector<double> fixed_steps(const std::string& text, double row_spacing, std::vector<std::string>& notes) {
  constexpr int kHalvings = 4;
  std::vector<double> steps;
  if (text.empty()) {
    for (int k = 0; k <= kHalvings; ++k) steps.push_back(std::ldexp(row_spacing, -k));
    return steps;
  }
  for (double dt : parse_halvings(text, "--dt")) {
    const double per_row = row_spacing / dt;
    const double whole = std::round(per_row);
    double step = dt;
    if (!(whole >= 1 && std::abs(per_row - whole) <= 1e-9 * per_row)) {
      step = row_spacing / std::ceil(per_row * (1 - 1e-9));
      notes.push_back(
          fmt::format("--dt {:g} does not divide the row spacing {:g} (each row would cut a step): {:g} used", dt,
                      row_spacing, step));
    }
    if (std::none_of(steps.begin(), steps.end(), [&](double s) { return std::abs(s - step) <= 1e-9 * step; }))
      steps.push_back(step);
  }
  return steps;
}

void check_convergence_study(const ConvergenceStudy& s) {
  if (s.methods.empty()) throw InputError("--methods: no method given");
  for (const auto& m : s.methods) integrator_named(m, "--methods");  // a row, or InputError listing the rows
  parse_decades(s.rtol, "--rtol");
  if (!s.dt.empty()) parse_halvings(s.dt, "--dt");
  if (s.rows < 1) throw InputError("--rows must be >= 1");
}

ConvergencePlan plan_convergence(const ConvergenceStudy& s, const StudyContext& c) {
  check_convergence_study(s);
  ConvergencePlan plan;
  plan.window = c.strain;
  plan.row_spacing = c.strain / s.rows;
  plan.methods = s.methods;
  plan.target_errors = s.target_errors;
  const std::vector<double> rtols = parse_decades(s.rtol, "--rtol");
  const std::vector<double> dts = fixed_steps(s.dt, plan.row_spacing, plan.notes);
  for (const std::string& note : plan.notes) std::fprintf(stderr, "convergence study: %s\n", note.c_str());
  const double ratio = plan.atol_ratio =
      s.atol_ratio.value_or(c.parameters.integrator.atol / c.parameters.integrator.rtol);
  // Fixed-step errors fall to ~1e-11 within the step range (n = 200 LF_DEM case, predictor-corrector):
  // a reference at rtol/100 of the adaptive runs would floor them.
  const bool any_fixed = std::any_of(s.methods.begin(), s.methods.end(), [](const auto& m) { return !is_adaptive(m); });
  const double smallest_rtol = *std::min_element(rtols.begin(), rtols.end());
  const double reference_rtol = plan.reference_rtol =
      s.reference_rtol.value_or(any_fixed ? std::min(smallest_rtol / 100, 1e-12) : smallest_rtol / 100);
  if (!(reference_rtol > 1e-14))
    throw InputError(fmt::format("the reference rtol {} is below CVODE's floor 1e-14", reference_rtol));
  const std::vector<std::string> window_keys = {
      fmt::format("run.strain={}", toml_value_text(plan.window)),
      fmt::format("run.output_interval={}", toml_value_text(plan.row_spacing)),
      fmt::format("run.snapshot_interval={}", toml_value_text(plan.window)),
      fmt::format("run.checkpoint_interval={}", toml_value_text(plan.window))};
  // Exact force-balance solves (rhs_tolerance = 0: factor every RHS) in the reference, its check
  // and the fixed-step runs: the PCG residual (1e-8 by default) floored their errors at ~3e-10.
  const std::string exact_solves = "integrator.rhs_tolerance=0";
  const double check_rtol = std::stod(fmt::format("{:.12g}", kReferenceCheckFactor * reference_rtol));
  for (const double r : {reference_rtol, check_rtol})
    plan.points.push_back(point(
        "bdf", plan.points.empty() ? "reference" : "reference-check", r, window_keys,
        {"integrator.rtol=" + toml_value_text(r), "integrator.atol=" + toml_value_text(r * ratio), exact_solves}));
  for (const auto& m : s.methods) {
    if (is_adaptive(m))
      for (double r : rtols)
        plan.points.push_back(
            point(m, "rtol", r, window_keys,
                  {"integrator.rtol=" + toml_value_text(r), "integrator.atol=" + toml_value_text(r * ratio)}));
    else
      for (double dt : dts)
        plan.points.push_back(point(m, "dt", dt, window_keys, {"integrator.dt=" + toml_value_text(dt), exact_solves}));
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
  estimate_reference_error(plan, a);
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
  for (std::size_t k = 1; k < a.points.size(); ++k) a.failed += a.points[k].status != "finished";  // check included
  return a;
}

}  // namespace oobleck
