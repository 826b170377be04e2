// The crosscheck study's writers (study.csv, statistics.csv, study.json, the summary paragraph)
// and the driver: check, prepare, plan, run, analyse, write.
#include <fmt/format.h>

#include <cmath>

#include "oobleck/study/crosscheck.hpp"
#include "output.hpp"

namespace oobleck {

using namespace study_detail;

namespace {

CsvTable crosscheck_table(const CrosscheckAnalysis& a) {
  CsvTable csv;
  if (!a.compared()) {
    csv.add_row();
    csv.set("strain", nan);
    return csv;
  }
  for (const CrosscheckRow& r : a.rows) {
    csv.add_row();
    csv.set("strain", r.strain);
    csv.set("eta_reference", r.eta_reference);
    csv.set("eta_against", r.eta_against);
    csv.set("eta_relative_difference", r.eta_relative_difference);
    csv.set("position_divergence_rms", r.divergence_rms);
    csv.set("position_divergence_max", r.divergence_max);
  }
  return csv;
}

CsvTable statistics_table(const CrosscheckAnalysis& a) {
  CsvTable csv;
  for (const SteadyComparison& c : a.statistics) {
    csv.add_row();
    csv.set("quantity", c.quantity);
    csv.set("reference_mean", c.reference.mean);
    csv.set("reference_err", c.reference.error);
    csv.set("against_mean", c.against.mean);
    csv.set("against_err", c.against.error);
    csv.set("difference", c.difference);
    csv.set("sigmas", c.sigmas);
    csv.set("agree", std::string(std::isfinite(c.sigmas) ? (c.agree ? "yes" : "no") : "unknown"));
    csv.set("in_verdict", std::string(c.in_verdict ? "yes" : "no"));
  }
  return csv;
}

std::string verdict_text(const CrosscheckPlan& plan, const CrosscheckAnalysis& a) {
  switch (a.verdict) {
    case CrosscheckVerdict::not_compared:
      return "UNDETERMINED";
    case CrosscheckVerdict::no_error_bars:
      return "UNDETERMINED: no error bars for some steady mean (too few rows in the steady part: lengthen --strain)";
    case CrosscheckVerdict::agree:
      return fmt::format(
          "AGREE: mean η_r, N1 and contacts of {} and {} agree within {:g} standard errors (largest {:.2g}σ{})",
          plan.against, plan.reference, plan.agreement_sigmas, a.worst_sigmas,
          a.worst_label.empty() ? "" : ", " + a.worst_label);
    case CrosscheckVerdict::disagree:
      return fmt::format("DISAGREE: {} of {} and {} differ by {:.2g} standard errors (more than {:g})", a.worst_label,
                         plan.against, plan.reference, a.worst_sigmas, plan.agreement_sigmas);
  }
  return {};
}

nlohmann::json role_json(const std::string& method, const RunPoint& run, const std::string& status,
                         const std::optional<IntegratorStats>& stats) {
  nlohmann::json j = {{"method", method}, {"run", run.name}, {"status", status}};
  if (stats) j["wall_seconds"] = stats->wall_seconds, j["rhs_evals"] = stats->rhs_evals, j["steps"] = stats->steps;
  return j;
}

nlohmann::json comparison_json(const SteadyComparison& c) {
  return {{"quantity", c.quantity},          {"reference", json_mean(c.reference)},
          {"against", json_mean(c.against)}, {"difference", json_number(c.difference)},
          {"sigmas", json_number(c.sigmas)}, {"agree", c.agree},
          {"in_verdict", c.in_verdict}};
}

nlohmann::json crosscheck_json(const CrosscheckPlan& plan, const CrosscheckAnalysis& a, const StudyContext& c) {
  nlohmann::json result;
  result["study"] = "crosscheck";
  result["case"] = c.parameters.case_file.string();
  result["strain_window"] = plan.window;
  result["reference"] = role_json(plan.reference, plan.runs[0], a.reference_status, a.reference_stats);
  result["against"] = role_json(plan.against, plan.runs[1], a.against_status, a.against_stats);
  result["verdict"] = verdict_text(plan, a);
  if (!a.compared()) return result;
  const DivergenceFit& d = a.divergence;
  result["divergence"] = {{"growth_rate", json_number(d.growth_rate)},
                          {"intercept", json_number(d.intercept)},
                          {"e_folding_strain", json_number(d.e_folding_strain())},
                          {"fitted_points", d.points},
                          {"fit_from_strain", json_number(d.from_strain)},
                          {"fit_to_strain", json_number(d.to_strain)},
                          {"final_rms", json_number(a.final_divergence)},
                          {"max_eta_relative_difference", a.max_eta_difference}};
  result["statistics"] = nlohmann::json::array();
  for (const SteadyComparison& s : a.statistics) result["statistics"].push_back(comparison_json(s));
  result["agreement_sigmas"] = plan.agreement_sigmas;
  result["agree"] = a.verdict == CrosscheckVerdict::agree;
  return result;
}

// "η_r 12.3 ± 0.4 vs 12.1 ± 0.5" for one steady mean of both runs.
std::string means_text(const CrosscheckAnalysis& a, const char* quantity, const char* label, int digits) {
  const SteadyComparison* c = a.statistic(quantity);
  const SteadyMean r = c ? c->reference : SteadyMean{}, o = c ? c->against : SteadyMean{};
  return fmt::format("{} {} ± {} vs {} ± {}", label, number(r.mean, digits), number(r.error, 2), number(o.mean, digits),
                     number(o.error, 2));
}

std::string crosscheck_summary(const CrosscheckPlan& plan, const CrosscheckAnalysis& a, const std::string& case_name,
                               double skip_fraction) {
  if (!a.compared())
    return fmt::format("Crosscheck of {} on {}: {} run {}, {} run {}: nothing to compare. Verdict: UNDETERMINED.",
                       plan.reference, case_name, plan.reference, a.reference_status, plan.against, a.against_status);
  const DivergenceFit& d = a.divergence;
  const std::string growth = std::isfinite(d.growth_rate) ? fmt::format("as exp({:.3g} γ) (e-folding strain {})",
                                                                        d.growth_rate, number(d.e_folding_strain(), 3))
                                                          : std::string("without a measurable exponential rate");
  return fmt::format(
      "Crosscheck of {} against {} on {} over strain {}. Trajectories: the RMS position difference grows {} (fit over "
      "{} "
      "snapshots below 0.1 a1) and reaches {} a1 at the end; the η_r series differ by up to {}. Steady means (last "
      "{:g} %): "
      "{}, {}, {}. Verdict: {}.",
      plan.against, plan.reference, case_name, number(plan.window), growth, d.points, number(a.final_divergence, 3),
      percent(a.max_eta_difference, 3), 100 * (1 - skip_fraction), means_text(a, "viscosity", "η_r", 4),
      means_text(a, "N1", "N1", 3), means_text(a, "contacts_per_particle", "Z", 3), verdict_text(plan, a));
}

}  // namespace

namespace {

StudyDocument crosscheck_study(const CrosscheckStudy& s) {
  check_crosscheck_study(s);
  const StudyContext c = prepare_study(s.options, "crosscheck");
  const CrosscheckPlan plan = plan_crosscheck(s, c);
  const StudyRuns runs = run_study_points(c, plan.runs);
  const CrosscheckAnalysis a = analyse_crosscheck(plan, runs.runs, s.options.skip_fraction, s.options.blocks);
  StudyDocument d;
  d.table = crosscheck_table(a);
  if (a.compared()) d.extra_tables = {{"statistics.csv", statistics_table(a)}};
  d.result = crosscheck_json(plan, a, c);
  d.summary = crosscheck_summary(plan, a, c.parameters.name, s.options.skip_fraction);
  d.exit_code = study_exit_code(runs.interrupted, a.compared());
  write_study_files(c, s.options, d);
  return d;
}

}  // namespace

nlohmann::json run_crosscheck_study(const CrosscheckStudy& s) { return crosscheck_study(s).result; }

int command_study_crosscheck(const CrosscheckStudy& s) { return print_study(s.options, crosscheck_study(s)); }

}  // namespace oobleck
