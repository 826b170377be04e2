// The crosscheck study: one case with two integrators; how fast their trajectories part, and
// whether their steady statistics agree within error bars.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "oobleck/app/study.hpp"
#include "oobleck/integrators/registry.hpp"
#include "oobleck/util/errors.hpp"
#include "study_support.hpp"

namespace oobleck {

using namespace study_detail;

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

// Adaptive rows (integrators/registry.hpp) take --rtol, fixed-step rows --dt and --disp-max.
bool is_adaptive(const std::string& m) { return integrator_named(m).adaptive(); }

void check_method(const std::string& m, const char* option) { integrator_named(m, option); }

}  // namespace

nlohmann::json run_crosscheck_study(const CrosscheckStudy& s) {
  const StudyOptions& o = s.options;
  check_method(s.reference, "--reference");
  check_method(s.against, "--against");
  if (s.snapshots < 2) throw InputError("--snapshots must be >= 2");
  StudyContext c = prepare(o, "crosscheck");
  const double window = c.strain;
  const double snapshot_interval = window / s.snapshots;
  const long per_snapshot = std::max(1L, std::lround(snapshot_interval / c.parameters.run.output_interval));
  const std::vector<std::string> window_keys = {
      fmt::format("run.strain={}", toml_value_text(window)),
      fmt::format("run.snapshot_interval={}", toml_value_text(snapshot_interval)),
      fmt::format("run.output_interval={}", toml_value_text(snapshot_interval / static_cast<double>(per_snapshot)))};
  auto point = [&](const std::string& role, const std::string& method) {
    RunPoint p;
    p.name = fmt::format("{}-{}", role, method);
    p.overrides = window_keys;
    p.overrides.push_back("integrator.method=" + method);
    if (is_adaptive(method) && s.rtol) {
      p.overrides.push_back("integrator.rtol=" + toml_value_text(*s.rtol));
      p.overrides.push_back("integrator.atol=" +
                            toml_value_text(*s.rtol * c.parameters.integrator.atol / c.parameters.integrator.rtol));
    }
    if (!is_adaptive(method) && s.dt) p.overrides.push_back("integrator.dt=" + toml_value_text(*s.dt));
    if (!is_adaptive(method) && s.disp_max) p.overrides.push_back("integrator.disp_max=" + toml_value_text(*s.disp_max));
    return p;
  };
  const std::vector<RunPoint> points = {point("reference", s.reference), point("against", s.against)};
  if (!is_adaptive(s.against) && s.disp_max && c.parameters.integrator.dt)
    std::fprintf(stderr, "crosscheck study: the case sets integrator.dt = %g, so --disp-max has no effect (give --dt, or a case "
                 "without dt)\n", *c.parameters.integrator.dt);
  bool interrupted = false;
  const std::vector<StudyRun> runs = run_points(c, points, &interrupted);

  nlohmann::json result;
  result["study"] = "crosscheck";
  result["case"] = c.parameters.case_file.string();
  result["strain_window"] = window;
  result["reference"] = {{"method", s.reference}, {"run", points[0].name}};
  result["against"] = {{"method", s.against}, {"run", points[1].name}};
  for (int k = 0; k < 2; ++k) {
    const char* role = k == 0 ? "reference" : "against";
    result[role]["status"] = runs[k].record ? runs[k].record->status : "missing";
    if (runs[k].record) {
      result[role]["wall_seconds"] = runs[k].record->stats.wall_seconds;
      result[role]["rhs_evals"] = runs[k].record->stats.rhs_evals;
      result[role]["steps"] = runs[k].record->stats.steps;
    }
  }
  CsvTable csv, stats_csv;
  if (!runs[0].finished() || !runs[1].finished()) {
    const std::string text = fmt::format(
        "Crosscheck of {} on {}: {} run {}, {} run {}: nothing to compare. Verdict: UNDETERMINED.", s.reference, c.parameters.name,
        s.reference, result["reference"]["status"].get<std::string>(), s.against, result["against"]["status"].get<std::string>());
    result["verdict"] = "UNDETERMINED";
    result["exit_code"] = interrupted ? 130 : 3;
    csv.add_row();
    csv.set("strain", nan);
    write_outputs(c, o, csv, result, text);
    return result;
  }
  const RunRecord& a = *runs[0].record;
  const RunRecord& b = *runs[1].record;

  // Divergence at every common snapshot.
  std::map<long, std::pair<double, PositionDistance>> divergence;  // row index of the strain → (strain, distance)
  const auto& strain_a = a.series.column("strain");
  auto row_of = [&](double strain) -> long {
    for (std::size_t k = 0; k < strain_a.size(); ++k)
      if (std::abs(strain_a[k] - strain) <= 1e-9 * std::max(1.0, std::abs(strain))) return static_cast<long>(k);
    return -1;
  };
  std::vector<std::pair<double, double>> samples;  // (strain, RMS distance)
  for (std::size_t k = 0; k < std::min(a.snapshots.size(), b.snapshots.size()); ++k) {
    const Snapshot& sa = a.snapshots[k];
    const Snapshot& sb = b.snapshots[k];
    if (std::abs(sa.strain - sb.strain) > 1e-9 * std::max(1.0, std::abs(sa.strain))) continue;
    const PositionDistance d = position_distance(sa, sb);
    divergence[row_of(sa.strain)] = {sa.strain - a.start_strain, d};
    samples.emplace_back(sa.strain - a.start_strain, d.rms);
  }
  // The growth phase: from the first distance above round-off until the distance first passes
  // 1 % of its largest value (or 0.1 a1): past that, the trajectories are no longer close and
  // the distance saturates. Fewer than three points there: every point below 0.1 a1.
  double largest = 0;
  for (const auto& [g, d] : samples) largest = std::max(largest, d);
  std::vector<double> fit_x, fit_y;
  const double ceiling = std::min(0.1, 0.01 * largest);
  for (const auto& [g, d] : samples) {
    if (d > ceiling) break;
    if (d > 1e-13) fit_x.push_back(g), fit_y.push_back(std::log(d));
  }
  if (fit_x.size() < 3) {
    fit_x.clear(), fit_y.clear();
    for (const auto& [g, d] : samples)
      if (d > 1e-13 && d < 0.1) fit_x.push_back(g), fit_y.push_back(std::log(d));
  }
  double rate = nan, intercept = nan;
  if (fit_x.size() >= 3) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    const double n = static_cast<double>(fit_x.size());
    for (std::size_t k = 0; k < fit_x.size(); ++k)
      sx += fit_x[k], sy += fit_y[k], sxx += fit_x[k] * fit_x[k], sxy += fit_x[k] * fit_y[k];
    const double d = n * sxx - sx * sx;
    if (d > 0) rate = (n * sxy - sx * sy) / d, intercept = (sy - rate * sx) / n;
  }
  const auto& eta_a = a.series.column("viscosity");
  const auto& eta_b = b.series.column("viscosity");
  const auto& strain_b = b.series.column("strain");
  double max_eta_difference = 0;
  for (std::size_t k = 0; k < strain_a.size(); ++k) {
    csv.add_row();
    csv.set("strain", strain_a[k] - a.start_strain);
    csv.set("eta_reference", eta_a[k]);
    const bool aligned = k < strain_b.size() && std::abs(strain_b[k] - strain_a[k]) <= 1e-9 * std::max(1.0, std::abs(strain_a[k]));
    csv.set("eta_against", aligned ? eta_b[k] : nan);
    const double rel = aligned ? std::abs(eta_b[k] - eta_a[k]) / std::abs(eta_a[k]) : nan;
    if (std::isfinite(rel)) max_eta_difference = std::max(max_eta_difference, rel);
    csv.set("eta_relative_difference", rel);
    const auto it = divergence.find(static_cast<long>(k));
    csv.set("position_divergence_rms", it == divergence.end() ? nan : it->second.second.rms);
    csv.set("position_divergence_max", it == divergence.end() ? nan : it->second.second.max);
  }
  const double final_divergence = divergence.empty() ? nan : divergence.rbegin()->second.second.rms;

  // Steady statistics.
  const RunStatistics sa = run_statistics(a, o.skip_fraction, o.blocks);
  const RunStatistics sb = run_statistics(b, o.skip_fraction, o.blocks);
  const std::vector<std::pair<std::string, std::string>> compared = {
      {"viscosity", "η_r"}, {"N1", "N1"}, {"contacts_per_particle", "Z"}, {"pressure", "pressure"},
      {"frictional_contacts_per_particle", "frictional Z"}};
  nlohmann::json statistics = nlohmann::json::array();
  double worst = 0;
  std::string worst_name;
  bool known = true;
  for (std::size_t q = 0; q < compared.size(); ++q) {
    const auto& [col, label] = compared[q];
    const SteadyMean ma = sa.means.count(col) ? sa.means.at(col) : SteadyMean{};
    const SteadyMean mb = sb.means.count(col) ? sb.means.at(col) : SteadyMean{};
    const double combined = std::hypot(ma.error, mb.error);
    const double diff = mb.mean - ma.mean;
    double sigmas = nan;
    if (combined > 0 && std::isfinite(combined)) sigmas = std::abs(diff) / combined;
    else if (diff == 0) sigmas = 0;  // identical (e.g. no contacts in either)
    const bool in_verdict = q < 3;
    if (in_verdict) {
      if (!std::isfinite(sigmas)) known = false;
      else if (sigmas > worst) worst = sigmas, worst_name = label;
    }
    const bool agree = std::isfinite(sigmas) && sigmas <= s.agreement_sigmas;
    stats_csv.add_row();
    stats_csv.set("quantity", col);
    stats_csv.set("reference_mean", ma.mean);
    stats_csv.set("reference_err", ma.error);
    stats_csv.set("against_mean", mb.mean);
    stats_csv.set("against_err", mb.error);
    stats_csv.set("difference", diff);
    stats_csv.set("sigmas", sigmas);
    stats_csv.set("agree", std::string(std::isfinite(sigmas) ? (agree ? "yes" : "no") : "unknown"));
    stats_csv.set("in_verdict", std::string(in_verdict ? "yes" : "no"));
    statistics.push_back({{"quantity", col},
                          {"reference", {{"mean", num(ma.mean)}, {"error", num(ma.error)}}},
                          {"against", {{"mean", num(mb.mean)}, {"error", num(mb.error)}}},
                          {"difference", num(diff)},
                          {"sigmas", num(sigmas)},
                          {"agree", agree},
                          {"in_verdict", in_verdict}});
  }
  std::string verdict;
  if (!known) verdict = "UNDETERMINED: no error bars for some steady mean (too few rows in the steady part: lengthen --strain)";
  else if (worst <= s.agreement_sigmas)
    verdict = fmt::format("AGREE: mean η_r, N1 and contacts of {} and {} agree within {:g} standard errors (largest {:.2g}σ{})",
                          s.against, s.reference, s.agreement_sigmas, worst, worst_name.empty() ? "" : ", " + worst_name);
  else
    verdict = fmt::format("DISAGREE: {} of {} and {} differ by {:.2g} standard errors (more than {:g})", worst_name, s.against,
                          s.reference, worst, s.agreement_sigmas);
  result["divergence"] = {{"growth_rate", num(rate)},
                          {"intercept", num(intercept)},
                          {"e_folding_strain", num(rate > 0 ? 1 / rate : nan)},
                          {"fitted_points", fit_x.size()},
                          {"fit_from_strain", num(fit_x.empty() ? nan : fit_x.front())},
                          {"fit_to_strain", num(fit_x.empty() ? nan : fit_x.back())},
                          {"final_rms", num(final_divergence)},
                          {"max_eta_relative_difference", max_eta_difference}};
  result["statistics"] = statistics;
  result["agreement_sigmas"] = s.agreement_sigmas;
  result["verdict"] = verdict;
  result["agree"] = known && worst <= s.agreement_sigmas;
  auto find = [&](const std::string& col, const RunStatistics& st) { return st.means.count(col) ? st.means.at(col) : SteadyMean{}; };
  std::string text = fmt::format(
      "Crosscheck of {} against {} on {} over strain {}. Trajectories: the RMS position difference grows {} (fit over {} "
      "snapshots below 0.1 a1) and reaches {} a1 at the end; the η_r series differ by up to {}. Steady means (last {:g} %): "
      "η_r {} ± {} vs {} ± {}, N1 {} ± {} vs {} ± {}, Z {} ± {} vs {} ± {}. Verdict: {}.",
      s.against, s.reference, c.parameters.name, number(window),
      std::isfinite(rate) ? fmt::format("as exp({:.3g} γ) (e-folding strain {})", rate, number(rate > 0 ? 1 / rate : nan, 3))
                          : std::string("without a measurable exponential rate"),
      fit_x.size(), number(final_divergence, 3), percent(max_eta_difference, 3), 100 * (1 - o.skip_fraction),
      number(find("viscosity", sa).mean, 4), number(find("viscosity", sa).error, 2), number(find("viscosity", sb).mean, 4),
      number(find("viscosity", sb).error, 2), number(find("N1", sa).mean, 3), number(find("N1", sa).error, 2),
      number(find("N1", sb).mean, 3), number(find("N1", sb).error, 2), number(find("contacts_per_particle", sa).mean, 3),
      number(find("contacts_per_particle", sa).error, 2), number(find("contacts_per_particle", sb).mean, 3),
      number(find("contacts_per_particle", sb).error, 2), verdict);
  result["exit_code"] = interrupted ? 130 : 0;
  write_outputs(c, o, csv, result, text, {{"statistics.csv", stats_csv}});
  return result;
}

int command_study_crosscheck(const CrosscheckStudy& s) { return report(s.options, run_crosscheck_study(s)); }

}  // namespace oobleck
