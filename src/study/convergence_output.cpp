// The convergence study's writers (study.csv, study.json, the summary paragraph, the cost
// table) and the driver: check, prepare, plan, run, analyse, write.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "oobleck/study/convergence.hpp"
#include "output.hpp"

namespace oobleck {

using namespace study_detail;

namespace {

CsvTable convergence_table(const ConvergencePlan& plan, const ConvergenceAnalysis& a) {
  CsvTable csv;
  for (std::size_t k = 0; k < plan.points.size(); ++k) {
    const ConvergencePoint& p = plan.points[k];
    const ConvergenceMeasurement& t = a.points[k];
    csv.add_row();
    csv.set("method", p.method);
    csv.set("kind", p.kind);
    csv.set("tolerance_or_dt", p.parameter);
    csv.set("status", t.status);
    csv.set("eta_error", t.eta_error);
    csv.set("position_error_rms", t.position_rms);
    csv.set("position_error_max", t.position_max);
    csv.set("local_order", t.local_order);
    csv.set("in_fit", t.in_fit ? 1.0 : 0.0);
    csv.set("excluded_because", t.excluded_because);
    csv.set("wall_seconds", t.wall);
    csv.set("wall_seconds_per_strain", t.wall / plan.window);
    csv.set("rhs_evals", t.rhs);
    csv.set("steps", t.steps);
    csv.set("newton_iters", t.newton);
    csv.set("error_test_fails", t.error_test_fails);
    csv.set("nonlinear_fails", t.nonlinear_fails);
    csv.set("final_viscosity", t.final_viscosity);
    csv.set("run", p.run.name);
  }
  return csv;
}

nlohmann::json richardson_json(const RichardsonCheck& r) {
  return {{"method", r.method},
          {"order_used", r.order_used},
          {"coarse_dt", r.coarse_dt},
          {"fine_dt", r.fine_dt},
          {"eta_distance", r.eta_distance},
          {"finest_eta_error", r.finest_eta_error},
          {"eta_ratio", r.eta_ratio()},
          {"position_distance", r.position_distance},
          {"finest_position_error", r.finest_position_error},
          {"position_ratio", r.position_ratio()}};
}

nlohmann::json cost_json(const CostAtError& c) {
  return {{"target_error", c.target_error},
          {"seconds_per_strain", c.reached() ? nlohmann::json(c.seconds_per_strain) : nlohmann::json(nullptr)},
          {"rhs_evals_per_strain", c.reached() ? nlohmann::json(c.rhs_evals_per_strain) : nlohmann::json(nullptr)},
          {"bound", c.bound}};
}

// Orders, work-precision points, costs and the Richardson checks.
void add_measurements(const ConvergencePlan& plan, const ConvergenceAnalysis& a, nlohmann::json& result) {
  nlohmann::json orders = nlohmann::json::object(), position_orders = nlohmann::json::object();
  nlohmann::json costs = nlohmann::json::object(), richardson = nlohmann::json::array(), wp = nlohmann::json::array();
  nlohmann::json fits = nlohmann::json::object();
  for (std::size_t m = 0; m < plan.methods.size(); ++m) {
    const ObservedOrder& o = a.orders[m];
    fits[plan.methods[m]] = {{"eta_order", json_number(o.eta)},
                             {"position_order", json_number(o.position)},
                             {"points_fitted", o.fitted},
                             {"points_excluded", o.excluded},
                             {"asymptotic", o.adaptive ? nlohmann::json(nullptr) : nlohmann::json(o.asymptotic)}};
    orders[plan.methods[m]] = json_number(a.orders[m].eta);
    position_orders[plan.methods[m]] = json_number(a.orders[m].position);
    nlohmann::json per = nlohmann::json::array();
    for (const CostAtError& c : a.costs[m]) per.push_back(cost_json(c));
    costs[plan.methods[m]] = per;
  }
  for (const RichardsonCheck& r : a.richardson) richardson.push_back(richardson_json(r));
  for (std::size_t k = 1; k < plan.points.size(); ++k) {
    const ConvergenceMeasurement& t = a.points[k];
    if (plan.points[k].kind == "reference-check") continue;  // in "reference"
    wp.push_back({{"method", plan.points[k].method},
                  {"tolerance_or_dt", plan.points[k].parameter},
                  {"error", json_number(t.eta_error)},
                  {"position_error", json_number(t.position_rms)},
                  {"wall_seconds", json_number(t.wall)},
                  {"rhs_evals", json_number(t.rhs)},
                  {"in_fit", t.in_fit},
                  {"excluded_because", t.excluded_because},
                  {"status", t.status}});
  }
  result["fits"] = fits;
  result["fit_rules"] = {{"asymptotic_error", kAsymptoticError},
                         {"floor_factor", kFloorFactor},
                         {"order_margin", kOrderMargin},
                         {"reference_check_factor", kReferenceCheckFactor}};
  result["orders"] = orders;
  result["position_orders"] = position_orders;
  result["work_precision"] = wp;
  result["cost_at_error"] = costs;
  result["richardson"] = richardson;
  result["reference_confirmed"] = a.reference_confirmed;
}

nlohmann::json convergence_json(const ConvergencePlan& plan, const ConvergenceAnalysis& a, const StudyContext& c) {
  const ConvergenceMeasurement& ref = a.points.front();
  nlohmann::json result;
  result["study"] = "convergence";
  result["case"] = c.parameters.case_file.string();
  result["n"] = a.n;
  result["phi"] = a.phi;
  result["strain_window"] = plan.window;
  result["atol_ratio"] = plan.atol_ratio;
  result["row_spacing"] = plan.row_spacing;
  result["plan_notes"] = plan.notes;
  result["reference"] = {{"method", "bdf"},
                         {"rtol", plan.reference_rtol},
                         {"atol", plan.reference_rtol * plan.atol_ratio},
                         {"rhs_tolerance", 0},
                         {"status", ref.status},
                         {"wall_seconds", ref.wall},
                         {"rhs_evals", ref.rhs},
                         {"eta_error_estimate", json_number(a.reference_eta_error)},
                         {"position_error_estimate", json_number(a.reference_position_error)},
                         {"eta_floor", json_number(a.eta_floor())},
                         {"position_floor", json_number(a.position_floor())}};
  for (std::size_t k = 1; k < plan.points.size(); ++k)
    if (plan.points[k].kind == "reference-check")
      result["reference"]["check"] = {{"rtol", plan.points[k].parameter},
                                      {"status", a.points[k].status},
                                      {"eta_error", json_number(a.points[k].eta_error)},
                                      {"position_error", json_number(a.points[k].position_rms)},
                                      {"wall_seconds", json_number(a.points[k].wall)}};
  add_measurements(plan, a, result);
  return result;
}

// "at 1 % η_r error: bdf 0.12 s, euler ≤ 0.5 s", cheapest first, per target error.
std::string cost_sentence(const ConvergencePlan& plan, const ConvergenceAnalysis& a) {
  std::vector<std::string> cost_text;
  for (std::size_t t = 0; t < plan.target_errors.size(); ++t) {
    std::vector<std::pair<double, std::string>> ranked;
    for (std::size_t m = 0; m < plan.methods.size(); ++m) {
      const CostAtError& c = a.costs[m][t];
      if (c.reached())
        ranked.emplace_back(
            c.seconds_per_strain,
            fmt::format("{} {}{} s", plan.methods[m], c.bound == "upper" ? "≤ " : "", number(c.seconds_per_strain, 3)));
    }
    std::sort(ranked.begin(), ranked.end());
    std::vector<std::string> names;
    for (auto& [v, n] : ranked) names.push_back(n);
    cost_text.push_back(
        fmt::format("at {} η_r error: {}", percent(plan.target_errors[t], 2),
                    names.empty() ? std::string("no method reached it") : fmt::format("{}", fmt::join(names, ", "))));
  }
  return fmt::format("Wall seconds per unit strain {}.", fmt::join(cost_text, "; "));
}

// The reference's own error, from its check run, and the floor it sets.
std::string reference_error_sentence(const ConvergenceAnalysis& a) {
  if (!std::isfinite(a.reference_eta_error)) return "The reference's own error is unknown (its check did not finish). ";
  return fmt::format(
      "The reference's own error (that of BDF at {:g}x its rtol, over {:g}) is {} in η_r and {} a1 in "
      "positions: errors below {}x that are at the reference floor. ",
      kReferenceCheckFactor, kReferenceCheckFactor, number(a.reference_eta_error, 2),
      number(a.reference_position_error, 2), kFloorFactor);
}

// "Left out of the fit: euler dt 2.5e-4 (why); ...", or nothing.
std::string excluded_sentence(const ConvergencePlan& plan, const ConvergenceAnalysis& a) {
  std::vector<std::string> out;
  for (std::size_t k = 1; k < plan.points.size(); ++k)
    if (!a.points[k].excluded_because.empty())
      out.push_back(fmt::format("{} {} {:g} ({})", plan.points[k].method, plan.points[k].kind, plan.points[k].parameter,
                                a.points[k].excluded_because));
  std::string text = out.empty() ? std::string() : fmt::format("Left out of the fits: {}. ", fmt::join(out, "; "));
  for (const std::string& note : plan.notes) text += fmt::format("Plan: {}. ", note);
  return text;
}

std::string convergence_summary(const ConvergencePlan& plan, const ConvergenceAnalysis& a,
                                const std::string& case_name) {
  const ConvergenceMeasurement& ref = a.points.front();
  const std::string which = fmt::format("{} (n = {}, φ = {:.3f})", case_name, a.n, a.phi);
  if (!a.have_reference)
    return fmt::format(
        "Convergence study of {} over strain {}: the reference run (BDF, rtol {}) did not finish ({}), so "
        "no error could be measured.",
        which, number(plan.window), number(plan.reference_rtol), ref.status);
  std::string text = fmt::format(
      "Convergence study of {} over strain {} from one initial state, against BDF at rtol {} (atol {}; {} RHS "
      "evaluations, "
      "{} s). ",
      which, number(plan.window), number(plan.reference_rtol), number(plan.reference_rtol * plan.atol_ratio),
      number(ref.rhs, 6), number(ref.wall, 3));
  if (!a.best_method.empty())
    text += fmt::format(
        "Richardson extrapolation of {} lands {} the reference than its finest run ({}x the distance): "
        "the reference is {}. ",
        a.best_method, a.reference_confirmed ? "much closer to" : "no closer to", number(a.best_ratio, 2),
        a.reference_confirmed ? "confirmed" : "NOT confirmed (tighten --reference-rtol)");
  text += reference_error_sentence(a);
  std::vector<std::string> order_text;
  for (const ObservedOrder& o : a.orders)
    order_text.push_back(fmt::format("{} {} (positions {}; {} of {} runs fitted{}){}", o.method, number(o.eta, 3),
                                     number(o.position, 3), o.fitted, o.fitted + o.excluded,
                                     o.adaptive ? ", error ∝ rtol^slope" : "",
                                     o.fitted < 2 ? " (fewer than two runs to fit: tighten --reference-rtol)"
                                     : o.adaptive || o.asymptotic ? ""
                                                                  : " NOT in the asymptotic range"));
  text += fmt::format("Observed orders (slope of log η_r-series error against log dt or log rtol): {}. ",
                      fmt::join(order_text, ", "));
  text += excluded_sentence(plan, a);
  text += cost_sentence(plan, a);
  if (a.failed)
    text += fmt::format(" {} of {} runs did not finish (unstable or too loose: see study.csv).", a.failed,
                        plan.points.size() - 1);
  return text;
}

// The work-precision table the command prints: per method, the cost per unit strain at each target error.
std::string cost_table(const ConvergencePlan& plan, const ConvergenceAnalysis& a) {
  std::string out = fmt::format("\n{:<20} {:>7} {:>10}", "method", "order", "best err");
  for (double t : plan.target_errors) out += fmt::format(" {:>24}", fmt::format("s/strain at {:g} %", 100 * t));
  out += "\n";
  for (std::size_t m = 0; m < plan.methods.size(); ++m) {
    double best = nan;
    for (std::size_t k = 1; k < plan.points.size(); ++k) {
      const double e = a.points[k].eta_error;
      if (plan.points[k].method == plan.methods[m] && std::isfinite(e) && !(best <= e)) best = e;
    }
    const double order = a.orders[m].eta;
    std::string line = fmt::format("{:<20} {:>7} {:>10}", plan.methods[m], number(order, 3), number(best, 3));
    for (const CostAtError& c : a.costs[m]) {
      std::string cell = "not reached";
      if (c.reached())
        cell = fmt::format("{}{} ({} rhs)", c.bound == "upper" ? "<= " : "", number(c.seconds_per_strain, 3),
                           number(c.rhs_evals_per_strain, 3));
      line += fmt::format(" {:>24}", cell);
    }
    out += line + "\n";
  }
  return out;
}

struct ConvergenceOutcome {
  ConvergencePlan plan;
  ConvergenceAnalysis analysis;
  StudyDocument document;
};

ConvergenceOutcome convergence_outcome(const ConvergenceStudy& s) {
  check_convergence_study(s);
  ConvergenceOutcome out;
  const StudyContext c = prepare_study(s.options, "convergence");
  out.plan = plan_convergence(s, c);
  std::vector<RunPoint> points;
  for (const ConvergencePoint& p : out.plan.points) points.push_back(p.run);
  const StudyRuns runs = run_study_points(c, points);
  out.analysis = analyse_convergence(out.plan, runs.runs);
  StudyDocument& d = out.document;
  d.table = convergence_table(out.plan, out.analysis);
  d.result = convergence_json(out.plan, out.analysis, c);
  d.summary = convergence_summary(out.plan, out.analysis, c.parameters.name);
  d.exit_code = study_exit_code(runs.interrupted, out.analysis.have_reference);
  write_study_files(c, s.options, d);
  return out;
}

}  // namespace

nlohmann::json run_convergence_study(const ConvergenceStudy& s) { return convergence_outcome(s).document.result; }

int command_study_convergence(const ConvergenceStudy& s) {
  const ConvergenceOutcome out = convergence_outcome(s);
  const int code = print_study(s.options, out.document);
  (s.options.json ? std::cerr : std::cout) << cost_table(out.plan, out.analysis);
  return code;
}

}  // namespace oobleck
