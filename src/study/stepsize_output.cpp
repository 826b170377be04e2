// The stepsize study's writers (study.csv: every method's η_r and Z series; methods.csv: one row
// per method; study.json; the summary with its verdict) and the driver: check, prepare, plan,
// run, analyse, write.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "oobleck/integrators/registry.hpp"
#include "oobleck/study/stepsize.hpp"
#include "oobleck/util/errors.hpp"
#include "output.hpp"

namespace oobleck {

using namespace study_detail;

namespace {

// Long format: one row per (method, strain), with the reference's η_r at that strain.
CsvTable series_table(const StepsizePlan& plan, const StepsizeAnalysis& a) {
  CsvTable csv;
  const StepsizeResult& ref = a.results[plan.reference];
  for (std::size_t m = 0; m < plan.methods.size(); ++m) {
    const StepsizeResult& r = a.results[m];
    for (std::size_t k = 0; k < r.eta.strain.size(); ++k) {
      const double g = r.eta.strain[k];
      const double eta_ref = a.compared ? interpolate(ref.eta, g) : nan;
      csv.add_row();
      csv.set("method", plan.methods[m].label);
      csv.set("strain", g);
      csv.set("eta", r.eta.value[k]);
      csv.set("contacts_per_particle", r.contacts.value[k]);
      csv.set("eta_reference", eta_ref);
      csv.set("eta_relative_difference", std::abs(r.eta.value[k] - eta_ref) / std::abs(eta_ref));
    }
  }
  if (csv.rows() == 0) csv.add_row(), csv.set("method", std::string()), csv.set("strain", nan);
  return csv;
}

CsvTable methods_table(const StepsizePlan& plan, const StepsizeAnalysis& a) {
  CsvTable csv;
  for (std::size_t m = 0; m < plan.methods.size(); ++m) {
    const StepsizeMethod& p = plan.methods[m];
    const StepsizeResult& r = a.results[m];
    csv.add_row();
    csv.set("method", p.label);
    csv.set("integrator", p.method);
    csv.set("scheme", p.scheme);
    csv.set("step_parameter", p.step_parameter);
    csv.set("reference", std::string(p.reference ? "yes" : "no"));
    csv.set("status", r.status);
    csv.set("departure_strain", r.departure);
    csv.set("mean_eta_difference", r.mean_difference);
    csv.set("max_eta_difference", r.max_difference);
    csv.set("late_eta_mean", r.late_eta.mean);
    csv.set("late_eta_min", r.late_eta.min);
    csv.set("late_eta_max", r.late_eta.max);
    csv.set("late_contacts_mean", r.late_contacts.mean);
    csv.set("thickened", std::string(r.finished() ? (r.thickened ? "yes" : "no") : "unknown"));
    csv.set("wall_seconds", r.stats ? r.stats->wall_seconds : nan);
    csv.set("steps", r.stats ? static_cast<double>(r.stats->steps) : nan);
  }
  return csv;
}

// "departs at strain 0.12" / "stays within 10 %" / "is the reference".
std::string departure_text(const StepsizeStudy& s, const StepsizeMethod& p, const StepsizeResult& r) {
  if (p.reference) return "is the reference";
  if (!r.finished()) return "did not finish (" + r.status + ")";
  if (std::isfinite(r.departure)) return fmt::format("departs at strain {}", number(r.departure, 3));
  return fmt::format("stays within {}", percent(s.departure_threshold, 3));
}

// The verdict: which methods reproduce the reference's thickening, and which misplace it.
std::string verdict_text(const StepsizePlan& plan, const StepsizeAnalysis& a) {
  if (!a.compared) return "UNDETERMINED: the reference run did not finish";
  const bool ref_thick = a.results[plan.reference].thickened;
  std::vector<std::string> same, other;
  for (std::size_t m = 0; m < plan.methods.size(); ++m) {
    if (m == plan.reference || !a.results[m].finished()) continue;
    (a.results[m].thickened == ref_thick ? same : other).push_back(plan.methods[m].label);
  }
  auto list = [](const std::vector<std::string>& v) {
    std::string t;
    for (std::size_t k = 0; k < v.size(); ++k) t += (k ? (k + 1 == v.size() ? " and " : ", ") : "") + v[k];
    return t;
  };
  std::string text = fmt::format("the converged trajectory ({}) {}", plan.methods[plan.reference].label,
                                 ref_thick ? "thickens" : "does not thicken");
  // "thickens" / "thicken", "does not thicken" / "do not thicken" by the number of methods.
  auto verb = [](bool thick, std::size_t count) {
    return std::string(thick ? (count == 1 ? "thickens" : "thicken") : (count == 1 ? "does not thicken" : "do not thicken"));
  };
  if (!same.empty()) text += fmt::format("; {} {} too", list(same), verb(ref_thick, same.size()));
  if (!other.empty())
    text += fmt::format("; {} {}: {} the DST onset", list(other), verb(!ref_thick, other.size()),
                        other.size() == 1 ? "its step misplaces" : "their steps misplace");
  return text;
}

nlohmann::json method_json(const StepsizeMethod& p, const StepsizeResult& r) {
  nlohmann::json j = {{"label", p.label},
                      {"method", p.method},
                      {"scheme", p.scheme.empty() ? nlohmann::json(nullptr) : nlohmann::json(p.scheme)},
                      {"step_parameter", p.step_parameter},
                      {"reference", p.reference},
                      {"run", p.run.name},
                      {"status", r.status},
                      {"departure_strain", json_number(r.departure)},
                      {"mean_eta_difference", json_number(r.mean_difference)},
                      {"max_eta_difference", json_number(r.max_difference)},
                      {"late_eta",
                       {{"mean", json_number(r.late_eta.mean)},
                        {"min", json_number(r.late_eta.min)},
                        {"max", json_number(r.late_eta.max)},
                        {"rows", r.late_eta.rows}}},
                      {"late_contacts_per_particle", json_number(r.late_contacts.mean)},
                      {"thickened", r.finished() ? nlohmann::json(r.thickened) : nlohmann::json(nullptr)}};
  if (r.stats) j["wall_seconds"] = r.stats->wall_seconds, j["steps"] = r.stats->steps, j["rhs_evals"] = r.stats->rhs_evals;
  return j;
}

nlohmann::json stepsize_json(const StepsizeStudy& s, const StepsizePlan& plan, const StepsizeAnalysis& a,
                             const StudyContext& c) {
  nlohmann::json result;
  result["study"] = "stepsize";
  result["case"] = c.parameters.case_file.string();
  result["strain_window"] = plan.window;
  result["late_window_from"] = a.late_from;
  result["departure_threshold"] = s.departure_threshold;
  result["departure_sustain"] = s.departure_sustain;
  result["thickened_eta"] = s.thickened_eta;
  result["thickened_contacts"] = s.thickened_contacts;
  result["reference"] = plan.methods[plan.reference].label;
  result["methods"] = nlohmann::json::array();
  for (std::size_t m = 0; m < plan.methods.size(); ++m) result["methods"].push_back(method_json(plan.methods[m], a.results[m]));
  result["lfdem_files"] = nlohmann::json::array();
  for (const std::string& f : s.lfdem_files) result["lfdem_files"].push_back(std::filesystem::absolute(f).string());
  result["verdict"] = verdict_text(plan, a);
  return result;
}

std::string stepsize_summary(const StepsizeStudy& s, const StepsizePlan& plan, const StepsizeAnalysis& a,
                             const std::string& case_name) {
  std::string text = fmt::format(
      "Stepsize study on {} over strain {} (reference {}; departure: |Δη_r|/η_r above {} at every row over {} "
      "strain; late window: strain ≥ {}; thickened: late mean η_r above {:g} or contacts per particle above {:g}).",
      case_name, number(plan.window), plan.methods[plan.reference].label, percent(s.departure_threshold, 3),
      number(s.departure_sustain), number(a.late_from), s.thickened_eta, s.thickened_contacts);
  for (std::size_t m = 0; m < plan.methods.size(); ++m) {
    const StepsizeMethod& p = plan.methods[m];
    const StepsizeResult& r = a.results[m];
    text += fmt::format("\n  {}: {}", p.label, departure_text(s, p, r));
    if (!r.finished()) continue;
    if (!p.reference && a.compared)
      text += fmt::format(" (η_r difference mean {}, max {})", percent(r.mean_difference, 2), percent(r.max_difference, 2));
    text += fmt::format("; late η_r {} ({}-{}), Z {}; {}", number(r.late_eta.mean, 4), number(r.late_eta.min, 3),
                        number(r.late_eta.max, 3), number(r.late_contacts.mean, 3),
                        r.thickened ? "thickened" : "not thickened");
    if (r.stats) text += fmt::format("; {} steps, {} s", r.stats->steps, number(r.stats->wall_seconds, 3));
  }
  text += fmt::format("\nVerdict: {}.", verdict_text(plan, a));
  return text;
}

StudyDocument stepsize_study(const StepsizeStudy& s) {
  check_stepsize_study(s);
  for (const std::string& f : s.lfdem_files)
    if (!std::filesystem::is_regular_file(f)) throw InputError(fmt::format("--lfdem {}: no such file", f));
  const StudyContext c = prepare_study(s.options, "stepsize");
  const StepsizePlan plan = plan_stepsize(s, c);
  // The costliest first (the reference, then the fixed-step runs by increasing disp_max, then BDF):
  // with --jobs the slow run does not start last.
  std::vector<std::size_t> order(plan.methods.size());
  for (std::size_t m = 0; m < order.size(); ++m) order[m] = m;
  auto cost_rank = [&](std::size_t m) {
    const StepsizeMethod& p = plan.methods[m];
    return p.reference ? 0.0 : p.method == "bdf" ? std::numeric_limits<double>::infinity() : p.step_parameter;
  };
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return cost_rank(a) < cost_rank(b); });
  std::vector<RunPoint> points;
  for (std::size_t m : order) points.push_back(plan.methods[m].run);
  StudyRuns ran = run_study_points(c, points);
  StudyRuns runs{std::vector<StudyRun>(plan.methods.size()), ran.interrupted};
  for (std::size_t k = 0; k < order.size(); ++k) runs.runs[order[k]] = std::move(ran.runs[k]);
  const StepsizeAnalysis a = analyse_stepsize(s, plan, runs.runs);
  StudyDocument d;
  d.table = series_table(plan, a);
  d.extra_tables = {{"methods.csv", methods_table(plan, a)}};
  d.result = stepsize_json(s, plan, a, c);
  d.summary = stepsize_summary(s, plan, a, c.parameters.name);
  d.exit_code = study_exit_code(runs.interrupted, a.compared);
  write_study_files(c, s.options, d);
  return d;
}

}  // namespace

nlohmann::json run_stepsize_study(const StepsizeStudy& s) { return stepsize_study(s).result; }

int command_study_stepsize(const StepsizeStudy& s) { return print_study(s.options, stepsize_study(s)); }

}  // namespace oobleck
