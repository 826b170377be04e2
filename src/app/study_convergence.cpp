// The convergence study: every integrator from one initial state over one strain window,
// errors against a tight BDF reference, observed orders, work-precision.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <set>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "oobleck/app/study.hpp"
#include "oobleck/integrators/registry.hpp"
#include "oobleck/util/errors.hpp"
#include "study_support.hpp"

namespace oobleck {

namespace fs = std::filesystem;
using namespace study_detail;

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// The integrator table says which methods are swept by rtol and which by dt, and the order
// Richardson extrapolation of a fixed-step method assumes.
bool is_adaptive(const std::string& m) { return integrator_named(m, "--methods").adaptive(); }
int nominal_order(const std::string& m) { return integrator_named(m, "--methods").order; }

struct Point {
  std::string method, kind;  // kind: rtol | dt | reference
  double parameter = nan;    // rtol or dt
  std::string run;
  std::string status = "missing";
  double eta_error = nan, position_rms = nan, position_max = nan;
  double wall = nan, rhs = nan, steps = nan, newton = nan, error_test_fails = nan, nonlinear_fails = nan;
  double final_viscosity = nan;
  double local_order = nan;
  const RunRecord* record = nullptr;
};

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

const Snapshot* final_snapshot(const RunRecord& r) {
  if (r.snapshots.empty()) return nullptr;
  const Snapshot& s = r.snapshots.back();
  return std::abs(s.strain - r.end_strain) <= 1e-9 * std::max(1.0, std::abs(r.end_strain)) ? &s : nullptr;
}

// Cost per unit strain to reach `target` along one method's curve: points in order of cost,
// the first pair that brackets the target, interpolated in log-log. Every point already
// better: the cheapest one is an upper bound. None good enough: not reached.
nlohmann::json cost_at(std::vector<const Point*> pts, double target, double strain) {
  std::erase_if(pts, [](const Point* p) { return !(p->eta_error > 0) || !(p->wall > 0); });
  nlohmann::json j = {{"target_error", target}};
  if (pts.empty()) {
    j["seconds_per_strain"] = nullptr;
    j["rhs_evals_per_strain"] = nullptr;
    j["bound"] = "no data";
    return j;
  }
  std::sort(pts.begin(), pts.end(), [](const Point* a, const Point* b) { return a->wall < b->wall; });
  if (pts.front()->eta_error <= target) {
    j["seconds_per_strain"] = pts.front()->wall / strain;
    j["rhs_evals_per_strain"] = pts.front()->rhs / strain;
    j["bound"] = "upper";  // the cheapest run tested is already this accurate
    return j;
  }
  for (std::size_t k = 0; k + 1 < pts.size(); ++k) {
    const Point& a = *pts[k];
    const Point& b = *pts[k + 1];
    if (a.eta_error >= target && b.eta_error <= target) {
      const double f = std::log(target / a.eta_error) / std::log(b.eta_error / a.eta_error);
      const double la = std::log(a.wall), lb = std::log(b.wall);
      const double ra = std::log(std::max(a.rhs, 1.0)), rb = std::log(std::max(b.rhs, 1.0));
      j["seconds_per_strain"] = std::exp(la + f * (lb - la)) / strain;
      j["rhs_evals_per_strain"] = std::exp(ra + f * (rb - ra)) / strain;
      j["bound"] = "interpolated";
      return j;
    }
  }
  j["seconds_per_strain"] = nullptr;
  j["rhs_evals_per_strain"] = nullptr;
  j["bound"] = "not reached";
  return j;
}

}  // namespace

std::vector<std::string> every_integrator_name() {
  std::vector<std::string> out;
  for (const IntegratorRow& row : integrator_table()) out.emplace_back(row.name);
  return out;
}

nlohmann::json run_convergence_study(const ConvergenceStudy& s) {
  const StudyOptions& o = s.options;
  if (s.methods.empty()) throw InputError("--methods: no method given");
  for (const auto& m : s.methods) integrator_named(m, "--methods");  // a row, or InputError listing the rows
  const std::vector<double> rtols = parse_decades(s.rtol, "--rtol");
  const std::vector<double> dts = parse_halvings(s.dt, "--dt");
  if (s.rows < 1) throw InputError("--rows must be >= 1");
  StudyContext c = prepare(o, "convergence");
  const double window = c.strain;
  const double largest_dt = *std::max_element(dts.begin(), dts.end());
  if (largest_dt > window / s.rows * (1 + 1e-9))
    std::fprintf(stderr, "convergence study: dt %g exceeds the row spacing %g (strain %g / %d rows): fixed-step runs land on "
                 "every row, so larger steps are cut to it (use fewer --rows)\n", largest_dt, window / s.rows, window, s.rows);
  const double ratio = s.atol_ratio.value_or(c.parameters.integrator.atol / c.parameters.integrator.rtol);
  const double reference_rtol = s.reference_rtol.value_or(*std::min_element(rtols.begin(), rtols.end()) / 100);
  if (!(reference_rtol > 1e-14)) throw InputError(fmt::format("the reference rtol {} is below CVODE's floor 1e-14", reference_rtol));
  const std::vector<std::string> window_keys = {
      fmt::format("run.strain={}", toml_value_text(window)),
      fmt::format("run.output_interval={}", toml_value_text(window / s.rows)),
      fmt::format("run.snapshot_interval={}", toml_value_text(window)),
      fmt::format("run.checkpoint_interval={}", toml_value_text(window))};

  std::vector<RunPoint> points;
  std::vector<Point> table;
  auto add = [&](const std::string& method, const std::string& kind, double parameter, std::vector<std::string> keys) {
    RunPoint p;
    p.name = kind == "reference" ? fmt::format("reference-bdf-rtol{:g}", parameter) : fmt::format("{}-{}{:g}", method, kind, parameter);
    p.overrides = window_keys;
    p.overrides.push_back("integrator.method=" + method);
    p.overrides.insert(p.overrides.end(), keys.begin(), keys.end());
    points.push_back(p);
    Point t;
    t.method = kind == "reference" ? "reference" : method;
    t.kind = kind;
    t.parameter = parameter;
    t.run = p.name;
    table.push_back(t);
  };
  add("bdf", "reference", reference_rtol,
      {"integrator.rtol=" + toml_value_text(reference_rtol), "integrator.atol=" + toml_value_text(reference_rtol * ratio),
       "integrator.rhs_tolerance=0"});
  for (const auto& m : s.methods) {
    if (is_adaptive(m))
      for (double r : rtols) add(m, "rtol", r, {"integrator.rtol=" + toml_value_text(r), "integrator.atol=" + toml_value_text(r * ratio)});
    else
      for (double dt : dts) add(m, "dt", dt, {"integrator.dt=" + toml_value_text(dt)});
  }

  bool interrupted = false;
  const std::vector<StudyRun> runs = run_points(c, points, &interrupted);
  for (std::size_t k = 0; k < runs.size(); ++k) {
    Point& t = table[k];
    if (!runs[k].record) continue;
    const RunRecord& r = *runs[k].record;
    t.record = &r;
    t.status = r.status;
    t.wall = r.stats.wall_seconds;
    t.rhs = static_cast<double>(r.stats.rhs_evals);
    t.steps = static_cast<double>(r.stats.steps);
    t.newton = static_cast<double>(r.stats.newton_iters);
    t.error_test_fails = static_cast<double>(r.stats.error_test_fails);
    t.nonlinear_fails = static_cast<double>(r.stats.nonlinear_fails);
    if (r.series.rows()) t.final_viscosity = r.series.column("viscosity").back();
  }
  const Point& ref = table.front();
  const bool have_reference = ref.record && ref.status == "finished" && final_snapshot(*ref.record);
  nlohmann::json result;
  result["study"] = "convergence";
  result["case"] = c.parameters.case_file.string();
  result["n"] = ref.record ? ref.record->initial.size() : 0;
  result["phi"] = ref.record ? ref.record->initial.volume_fraction() : nan;
  result["strain_window"] = window;
  result["atol_ratio"] = ratio;
  result["reference"] = {{"method", "bdf"}, {"rtol", reference_rtol}, {"atol", reference_rtol * ratio},
                         {"status", ref.status}, {"wall_seconds", ref.wall}, {"rhs_evals", ref.rhs}};
  if (have_reference) {
    const Snapshot& ref_final = *final_snapshot(*ref.record);
    for (std::size_t k = 1; k < table.size(); ++k) {
      Point& t = table[k];
      if (!t.record || t.status != "finished") continue;
      t.eta_error = series_error(*t.record, *ref.record);
      if (const Snapshot* f = final_snapshot(*t.record)) {
        const PositionDistance d = position_distance(*f, ref_final);
        t.position_rms = d.rms;
        t.position_max = d.max;
      }
    }
  }

  // Orders, per method, and the local ones between neighbouring points.
  nlohmann::json orders = nlohmann::json::object(), position_orders = nlohmann::json::object();
  nlohmann::json richardson = nlohmann::json::array();
  std::vector<std::string> order_text;
  for (const auto& m : s.methods) {
    std::vector<Point*> pts;
    for (auto& t : table)
      if (t.method == m) pts.push_back(&t);
    // The fit uses the asymptotic range only: a run whose η_r series is off by more than
    // kAsymptoticError (an unstable explicit step, a tolerance too loose to follow the
    // contacts) would fit the stability cliff, not the order.
    constexpr double kAsymptoticError = 0.1;
    std::vector<double> x, e, p;
    int excluded = 0;
    for (const Point* t : pts) {
      if (!(t->eta_error <= kAsymptoticError)) {
        excluded += std::isfinite(t->eta_error) ? 1 : 0;
        continue;
      }
      x.push_back(t->parameter), e.push_back(t->eta_error), p.push_back(t->position_rms);
    }
    const double slope = log_log_slope(x, e), pslope = log_log_slope(x, p);
    orders[m] = std::isfinite(slope) ? nlohmann::json(slope) : nlohmann::json(nullptr);
    position_orders[m] = std::isfinite(pslope) ? nlohmann::json(pslope) : nlohmann::json(nullptr);
    for (std::size_t k = 1; k < pts.size(); ++k)
      pts[k]->local_order = log_log_slope({pts[k - 1]->parameter, pts[k]->parameter}, {pts[k - 1]->eta_error, pts[k]->eta_error});
    order_text.push_back(fmt::format("{} {}{}{}", m, number(slope, 3), is_adaptive(m) ? " (error ∝ rtol^slope)" : "",
                                     excluded ? fmt::format(" ({} run(s) with η_r error > 10 % left out of the fit)", excluded)
                                              : std::string()));

    // Richardson extrapolation from the two finest finished fixed-step runs of the method.
    if (is_adaptive(m) || !have_reference) continue;
    std::vector<Point*> done;
    for (Point* t : pts)
      if (t->record && t->status == "finished" && std::isfinite(t->eta_error) && final_snapshot(*t->record)) done.push_back(t);
    if (done.size() < 2) continue;
    std::sort(done.begin(), done.end(), [](const Point* a, const Point* b) { return a->parameter > b->parameter; });
    const Point& coarse = *done[done.size() - 2];
    const Point& fine = *done.back();
    const double q = std::pow(coarse.parameter / fine.parameter, nominal_order(m)) - 1;
    const auto& ec = coarse.record->series.column("viscosity");
    const auto& ef = fine.record->series.column("viscosity");
    const auto& er = ref.record->series.column("viscosity");
    double num = 0, den = 0;
    for (std::size_t k = 0; k < er.size(); ++k) {
      const double extrapolated = ef[k] + (ef[k] - ec[k]) / q;
      num += (extrapolated - er[k]) * (extrapolated - er[k]);
      den += er[k] * er[k];
    }
    const double eta_distance = std::sqrt(num / den);
    const Snapshot& sc = *final_snapshot(*coarse.record);
    const Snapshot& sf = *final_snapshot(*fine.record);
    const Snapshot& sr = *final_snapshot(*ref.record);
    double psum = 0;
    const auto& box = sr.configuration.box;
    for (std::size_t i = 0; i < sr.configuration.size(); ++i) {
      const Vec3 step = box.minimum_image(sf.configuration.positions[i] - sc.configuration.positions[i], sr.strain);
      const Vec3 extrapolated = sf.configuration.positions[i] + step / q;
      const double d = box.minimum_image(extrapolated - sr.configuration.positions[i], sr.strain).norm();
      psum += d * d;
    }
    const double position_distance_rms = std::sqrt(psum / static_cast<double>(std::max<std::size_t>(1, sr.configuration.size())));
    richardson.push_back({{"method", m},
                          {"order_used", nominal_order(m)},
                          {"coarse_dt", coarse.parameter},
                          {"fine_dt", fine.parameter},
                          {"eta_distance", eta_distance},
                          {"finest_eta_error", fine.eta_error},
                          {"eta_ratio", eta_distance / fine.eta_error},
                          {"position_distance", position_distance_rms},
                          {"finest_position_error", fine.position_rms},
                          {"position_ratio", position_distance_rms / fine.position_rms}});
  }
  // The reference is confirmed when some extrapolant lands much closer to it than the finest
  // run of its method: a wrong reference would stop every error (and the extrapolant) at its own error.
  double best_ratio = nan;
  std::string best_method;
  for (const auto& r : richardson) {
    const double ratio_eta = r["eta_ratio"].get<double>();
    if (std::isfinite(ratio_eta) && !(best_ratio <= ratio_eta)) best_ratio = ratio_eta, best_method = r["method"];
  }
  const bool confirmed = std::isfinite(best_ratio) && best_ratio < 0.3;

  nlohmann::json wp = nlohmann::json::array();
  CsvTable csv;
  for (const Point& t : table) {
    csv.add_row();
    csv.set("method", t.method);
    csv.set("kind", t.kind);
    csv.set("tolerance_or_dt", t.parameter);
    csv.set("status", t.status);
    csv.set("eta_error", t.eta_error);
    csv.set("position_error_rms", t.position_rms);
    csv.set("position_error_max", t.position_max);
    csv.set("local_order", t.local_order);
    csv.set("wall_seconds", t.wall);
    csv.set("wall_seconds_per_strain", t.wall / window);
    csv.set("rhs_evals", t.rhs);
    csv.set("steps", t.steps);
    csv.set("newton_iters", t.newton);
    csv.set("error_test_fails", t.error_test_fails);
    csv.set("nonlinear_fails", t.nonlinear_fails);
    csv.set("final_viscosity", t.final_viscosity);
    csv.set("run", t.run);
    if (t.kind == "reference") continue;
    auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
    wp.push_back({{"method", t.method},
                  {"tolerance_or_dt", t.parameter},
                  {"error", num(t.eta_error)},
                  {"position_error", num(t.position_rms)},
                  {"wall_seconds", num(t.wall)},
                  {"rhs_evals", num(t.rhs)},
                  {"status", t.status}});
  }
  nlohmann::json costs = nlohmann::json::object();
  for (const auto& m : s.methods) {
    std::vector<const Point*> pts;
    for (const auto& t : table)
      if (t.method == m) pts.push_back(&t);
    nlohmann::json per = nlohmann::json::array();
    for (double target : s.target_errors) per.push_back(cost_at(pts, target, window));
    costs[m] = per;
  }
  result["orders"] = orders;
  result["position_orders"] = position_orders;
  result["work_precision"] = wp;
  result["cost_at_error"] = costs;
  result["richardson"] = richardson;
  result["reference_confirmed"] = confirmed;

  // The paragraph.
  std::string text;
  const std::string which = fmt::format("{} (n = {}, φ = {:.3f})", c.parameters.name, result["n"].get<std::size_t>(),
                                        result["phi"].get<double>());
  if (!have_reference) {
    text = fmt::format("Convergence study of {} over strain {}: the reference run (BDF, rtol {}) did not finish ({}), so "
                       "no error could be measured.", which, number(window), number(reference_rtol), ref.status);
    result["exit_code"] = interrupted ? 130 : 3;
  } else {
    int failed = 0;
    for (std::size_t k = 1; k < table.size(); ++k) failed += table[k].status != "finished";
    text = fmt::format("Convergence study of {} over strain {} from one initial state, against BDF at rtol {} (atol {}; "
                       "{} RHS evaluations, {} s). ",
                       which, number(window), number(reference_rtol), number(reference_rtol * ratio), number(ref.rhs, 6),
                       number(ref.wall, 3));
    if (!best_method.empty())
      text += fmt::format("Richardson extrapolation of {} lands {} the reference than its finest run ({}x the distance): "
                          "the reference is {}. ",
                          best_method, confirmed ? "much closer to" : "no closer to", number(best_ratio, 2),
                          confirmed ? "confirmed" : "NOT confirmed (tighten --reference-rtol)");
    text += fmt::format("Observed orders (slope of log η_r-series error against log dt or log rtol): {}. ", fmt::join(order_text, ", "));
    std::vector<std::string> cost_text;
    for (std::size_t t = 0; t < s.target_errors.size(); ++t) {
      std::vector<std::pair<double, std::string>> ranked;
      for (const auto& m : s.methods) {
        const auto& j = costs[m][t];
        if (!j["seconds_per_strain"].is_null())
          ranked.emplace_back(j["seconds_per_strain"].get<double>(),
                              fmt::format("{} {}{} s", m, j["bound"] == "upper" ? "≤ " : "", number(j["seconds_per_strain"].get<double>(), 3)));
      }
      std::sort(ranked.begin(), ranked.end());
      std::vector<std::string> names;
      for (auto& [v, n] : ranked) names.push_back(n);
      cost_text.push_back(fmt::format("at {} η_r error: {}", percent(s.target_errors[t], 2),
                                      names.empty() ? std::string("no method reached it") : fmt::format("{}", fmt::join(names, ", "))));
    }
    text += fmt::format("Wall seconds per unit strain {}.", fmt::join(cost_text, "; "));
    if (failed) text += fmt::format(" {} of {} runs did not finish (unstable or too loose: see study.csv).", failed, table.size() - 1);
    result["exit_code"] = interrupted ? 130 : 0;
  }
  write_outputs(c, o, csv, result, text);
  return result;
}

int command_study_convergence(const ConvergenceStudy& s) {
  const nlohmann::json j = run_convergence_study(s);
  const int code = report(s.options, j);
  // The work-precision table: per method, the cost per unit strain at each target error.
  std::ostream& text = s.options.json ? std::cerr : std::cout;
  if (!j.contains("cost_at_error")) return code;
  std::string header = fmt::format("\n{:<20} {:>7} {:>10}", "method", "order", "best err");
  for (double t : s.target_errors) header += fmt::format(" {:>24}", fmt::format("s/strain at {:g} %", 100 * t));
  text << header << "\n";
  for (const auto& m : s.methods) {
    double best = nan;
    for (const auto& p : j["work_precision"])
      if (p["method"] == m && !p["error"].is_null() && !(best <= p["error"].get<double>())) best = p["error"].get<double>();
    const auto& order = j["orders"][m];
    std::string line = fmt::format("{:<20} {:>7} {:>10}", m, order.is_null() ? "n/a" : number(order.get<double>(), 3),
                                   number(best, 3));
    for (const auto& c : j["cost_at_error"][m]) {
      std::string cell = "not reached";
      if (!c["seconds_per_strain"].is_null())
        cell = fmt::format("{}{} ({} rhs)", c["bound"] == "upper" ? "<= " : "", number(c["seconds_per_strain"].get<double>(), 3),
                           number(c["rhs_evals_per_strain"].get<double>(), 3));
      line += fmt::format(" {:>24}", cell);
    }
    text << line << "\n";
  }
  return code;
}

}  // namespace oobleck
