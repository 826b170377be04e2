// The stiffness study's writers (study.csv, study.json, the summary paragraph) and the driver:
// check, prepare, plan, run, analyse, write.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>

#include "oobleck/study/stiffness.hpp"
#include "output.hpp"

namespace oobleck {

using namespace study_detail;

namespace {

CsvTable stiffness_table(const StiffnessPlan& plan, const StiffnessAnalysis& a) {
  CsvTable csv;
  for (std::size_t k = 0; k < plan.levels.size(); ++k) {
    const StiffnessLevelPlan& p = plan.levels[k];
    const StiffnessLevel& l = a.levels[k];
    csv.add_row();
    csv.set("kn_scale", p.scale);
    csv.set("kn", p.kn);
    csv.set("kt", p.kt);
    csv.set("status", l.status);
    csv.set("viscosity", l.viscosity);
    csv.set("viscosity_contact", l.viscosity_contact);
    csv.set("N1", l.n1);
    csv.set("N2", l.n2);
    csv.set("pressure", l.pressure);
    csv.set("contacts_per_particle", l.contacts);
    csv.set("frictional_contacts_per_particle", l.frictional);
    csv.set("sliding_contacts_per_particle", l.sliding);
    csv.set("frictional_fraction", l.frictional_fraction);
    csv.set("frictional_fraction_err", l.frictional_fraction_err);
    csv.set("contact_overlap_mean", l.contact_overlap_mean);
    csv.set("contact_samples", static_cast<double>(l.contact_samples));
    csv.set("max_overlap", l.max_overlap);
    csv.set("max_overlap_peak", l.max_overlap_peak);
    csv.set("deviation_sigmas", l.deviation_sigmas);
    csv.set("wall_seconds", l.wall);
    csv.set("run", p.run.name);
  }
  return csv;
}

nlohmann::json level_json(const StiffnessLevelPlan& p, const StiffnessLevel& l) {
  return {{"kn_scale", p.scale},
          {"kn", p.kn},
          {"kt", p.kt},
          {"status", l.status},
          {"viscosity", json_mean(l.viscosity)},
          {"N1", json_mean(l.n1)},
          {"N2", json_mean(l.n2)},
          {"contacts_per_particle", json_mean(l.contacts)},
          {"frictional_fraction",
           {{"mean", json_number(l.frictional_fraction)}, {"error", json_number(l.frictional_fraction_err)}}},
          {"contact_overlap_mean", json_number(l.contact_overlap_mean)},
          {"max_overlap", json_mean(l.max_overlap)},
          {"max_overlap_peak", json_number(l.max_overlap_peak)},
          {"deviation_sigmas", json_number(l.deviation_sigmas)}};
}

std::string verdict_text(const StiffnessPlan& plan, const StiffnessAnalysis& a) {
  const std::string slope = number(a.slope, 2), error = number(a.slope_error, 2);
  const StiffnessLevel& w = a.levels[a.largest_deviation_at];  // --kn-scale gives at least one level
  const StiffnessLevel& r = a.levels[a.reference];
  const std::string deviation =
      a.largest_deviation_at == a.reference
          ? std::string("all levels equal")
          : fmt::format("largest deviation from k_n ×{:g}: {:+.3g} % at ×{:g} ({:.2g}σ)",
                        plan.levels[a.reference].scale, 100 * (w.viscosity.mean / r.viscosity.mean - 1),
                        plan.levels[a.largest_deviation_at].scale, a.largest_deviation);
  switch (a.verdict) {
    case StiffnessVerdict::too_few_runs:
      return "UNDETERMINED: fewer than two runs finished";
    case StiffnessVerdict::no_error_bars:
      return "UNDETERMINED: no error bars (too few steady rows: lengthen --strain)";
    case StiffnessVerdict::no_slope_error:
      return fmt::format("UNDETERMINED: d ln η_r/d ln k_n = {} without an error (need 3 or more levels, or error bars)",
                         slope);
    case StiffnessVerdict::independent:
      return fmt::format("stiffness-INDEPENDENT within error bars: d ln η_r/d ln k_n = {} ± {} (not 2σ from 0); {}",
                         slope, error, deviation);
    case StiffnessVerdict::dependent:
      return fmt::format("stiffness-DEPENDENT: d ln η_r/d ln k_n = {} ± {} ({:.2g}σ from 0); {}", slope, error,
                         std::abs(a.slope) / a.slope_error, deviation);
  }
  return {};
}

std::string_view asymptotic_name(AsymptoticVerdict v) {
  switch (v) {
    case AsymptoticVerdict::asymptotic:
      return "asymptotic";
    case AsymptoticVerdict::not_asymptotic:
      return "not_asymptotic";
    case AsymptoticVerdict::undetermined:
      break;
  }
  return "undetermined";
}

// The hard-sphere limits (intercepts at 1/k_n = 0) with their fits, and the regime check.
nlohmann::json hard_sphere_json(const StiffnessAnalysis& a) {
  nlohmann::json limits = nlohmann::json::object();
  for (const HardSphereLimit& l : a.limits)
    limits[l.quantity] = {{"value", json_number(l.fit.intercept)},
                          {"error", json_number(l.fit.intercept_error)},
                          {"slope_in_inverse_kn", json_number(l.fit.slope)},
                          {"slope_error", json_number(l.fit.slope_error)},
                          {"reduced_chi2", json_number(l.fit.reduced_chi2)},
                          {"levels", l.fit.points}};
  return {{"limits", limits},
          {"asymptotic", asymptotic_name(a.asymptotic.verdict)},
          {"asymptotic_reason", a.asymptotic.reason}};
}

// "η_r → 12.3 ± 0.4, N1 → ..." over the limits that have an error.
std::string hard_sphere_text(const StiffnessAnalysis& a) {
  std::vector<std::string> parts;
  for (const HardSphereLimit& l : a.limits)
    parts.push_back(fmt::format("{} → {} ± {}", l.quantity, number(l.fit.intercept, 4), number(l.fit.intercept_error, 2)));
  if (parts.empty()) return "no hard-sphere limit (fewer than two finished levels)";
  return fmt::format("hard-sphere limit (1/k_n → 0, linear fit): {}; regime: {} ({})", fmt::join(parts, ", "),
                     asymptotic_name(a.asymptotic.verdict), a.asymptotic.reason);
}

nlohmann::json stiffness_json(const StiffnessPlan& plan, const StiffnessAnalysis& a, const StudyContext& c) {
  nlohmann::json result;
  result["study"] = "stiffness";
  result["case"] = c.parameters.case_file.string();
  result["strain_window"] = plan.window;
  result["kn"] = plan.kn;
  result["kt"] = plan.kt;
  result["levels"] = nlohmann::json::array();
  for (std::size_t k = 0; k < plan.levels.size(); ++k)
    result["levels"].push_back(level_json(plan.levels[k], a.levels[k]));
  result["reference_scale"] = plan.levels[a.reference].scale;
  result["slope"] = {{"value", json_number(a.slope)}, {"error", json_number(a.slope_error)}};
  result["overlap_slope"] = json_number(a.overlap_slope);
  result["largest_deviation_sigmas"] = json_number(a.finished >= 2 ? a.largest_deviation : nan);
  result["stiffness_independent"] = a.independent();
  result["verdict"] = verdict_text(plan, a);
  result["hard_sphere"] = hard_sphere_json(a);
  return result;
}

std::string stiffness_summary(const StiffnessPlan& plan, const StiffnessAnalysis& a, const std::string& case_name,
                              double skip_fraction) {
  std::vector<std::string> rows;
  for (std::size_t k = 0; k < plan.levels.size(); ++k) {
    const StiffnessLevel& l = a.levels[k];
    rows.push_back(fmt::format("×{:g}: η_r = {} ± {}, Z = {}, mean contact overlap {}", plan.levels[k].scale,
                               number(l.viscosity.mean, 4), number(l.viscosity.error, 2), number(l.contacts.mean, 3),
                               percent(l.contact_overlap_mean, 2)));
  }
  return fmt::format(
      "Stiffness study of {} (k_n = {}, k_t = {}, scaled together) over strain {}, steady means over the last {:g} % "
      "of "
      "each run: {}. Overlaps scale as k_n^{}. Verdict: {}. The {}.",
      case_name, number(plan.kn, 4), number(plan.kt, 4), number(plan.window), 100 * (1 - skip_fraction),
      fmt::join(rows, "; "), number(a.overlap_slope, 2), verdict_text(plan, a), hard_sphere_text(a));
}

StudyDocument stiffness_study(const StiffnessStudy& s) {
  check_stiffness_study(s);
  const StudyContext c = prepare_study(s.options, "stiffness");
  const StiffnessPlan plan = plan_stiffness(s, c);
  std::vector<RunPoint> points;
  for (const StiffnessLevelPlan& l : plan.levels) points.push_back(l.run);
  const StudyRuns runs = run_study_points(c, points);
  const StiffnessAnalysis a = analyse_stiffness(plan, runs.runs, s.options.skip_fraction, s.options.blocks);
  StudyDocument d;
  d.table = stiffness_table(plan, a);
  d.result = stiffness_json(plan, a, c);
  d.summary = stiffness_summary(plan, a, c.parameters.name, s.options.skip_fraction);
  d.exit_code = study_exit_code(runs.interrupted, a.finished > 0);
  write_study_files(c, s.options, d);
  return d;
}

}  // namespace

nlohmann::json run_stiffness_study(const StiffnessStudy& s) { return stiffness_study(s).result; }

int command_study_stiffness(const StiffnessStudy& s) { return print_study(s.options, stiffness_study(s)); }

}  // namespace oobleck
