// The crosscheck study's plan and analysis: one case with two integrators; how fast their
// trajectories part, and whether their steady statistics agree within error bars.
#include "oobleck/study/crosscheck.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "oobleck/integrators/registry.hpp"
#include "oobleck/util/errors.hpp"

namespace oobleck {

namespace {

constexpr double nan = CrosscheckRow::unknown;

// Adaptive rows (integrators/registry.hpp) take --rtol, fixed-step rows --dt and --disp-max.
bool is_adaptive(const std::string& m) { return integrator_named(m).adaptive(); }

bool same_strain(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(a)); }

// Snapshot distances keyed by the reference's series row at their strain (-1: no such row).
std::map<long, PositionDistance> snapshot_divergence(const RunRecord& a, const RunRecord& b,
                                                     std::vector<std::pair<double, double>>& samples) {
  const auto& strain_a = a.series.column("strain");
  auto row_of = [&](double strain) -> long {
    for (std::size_t k = 0; k < strain_a.size(); ++k)
      if (std::abs(strain_a[k] - strain) <= 1e-9 * std::max(1.0, std::abs(strain))) return static_cast<long>(k);
    return -1;
  };
  std::map<long, PositionDistance> divergence;
  for (std::size_t k = 0; k < std::min(a.snapshots.size(), b.snapshots.size()); ++k) {
    const Snapshot& sa = a.snapshots[k];
    const Snapshot& sb = b.snapshots[k];
    if (!same_strain(sa.strain, sb.strain)) continue;
    const PositionDistance d = position_distance(sa, sb);
    divergence[row_of(sa.strain)] = d;
    samples.emplace_back(sa.strain - a.start_strain, d.rms);
  }
  return divergence;
}

// The reference's rows with the other series where the strains align, and the divergence at snapshots.
void compare_series(const RunRecord& a, const RunRecord& b, CrosscheckAnalysis& out) {
  std::vector<std::pair<double, double>> samples;  // (strain, RMS distance)
  const std::map<long, PositionDistance> divergence = snapshot_divergence(a, b, samples);
  out.divergence = fit_divergence(samples);
  const auto& strain_a = a.series.column("strain");
  const auto& eta_a = a.series.column("viscosity");
  const auto& eta_b = b.series.column("viscosity");
  const auto& strain_b = b.series.column("strain");
  for (std::size_t k = 0; k < strain_a.size(); ++k) {
    CrosscheckRow row;
    row.strain = strain_a[k] - a.start_strain;
    row.eta_reference = eta_a[k];
    const bool aligned = k < strain_b.size() && same_strain(strain_a[k], strain_b[k]);
    row.eta_against = aligned ? eta_b[k] : nan;
    row.eta_relative_difference = aligned ? std::abs(eta_b[k] - eta_a[k]) / std::abs(eta_a[k]) : nan;
    if (std::isfinite(row.eta_relative_difference))
      out.max_eta_difference = std::max(out.max_eta_difference, row.eta_relative_difference);
    if (const auto it = divergence.find(static_cast<long>(k)); it != divergence.end())
      row.divergence_rms = it->second.rms, row.divergence_max = it->second.max;
    out.rows.push_back(row);
  }
  out.final_divergence = divergence.empty() ? nan : divergence.rbegin()->second.rms;
}

// The steady means of both runs, in combined standard errors; the first three decide the verdict.
void compare_statistics(const RunRecord& a, const RunRecord& b, double skip_fraction, int blocks, double threshold,
                        CrosscheckAnalysis& out) {
  const RunStatistics sa = run_statistics(a, skip_fraction, blocks);
  const RunStatistics sb = run_statistics(b, skip_fraction, blocks);
  const std::vector<std::pair<std::string, std::string>> compared = {
      {"viscosity", "η_r"},
      {"N1", "N1"},
      {"contacts_per_particle", "Z"},
      {"pressure", "pressure"},
      {"frictional_contacts_per_particle", "frictional Z"}};
  bool known = true;
  for (std::size_t q = 0; q < compared.size(); ++q) {
    SteadyComparison c;
    c.quantity = compared[q].first;
    c.label = compared[q].second;
    c.reference = sa.means.count(c.quantity) ? sa.means.at(c.quantity) : SteadyMean{};
    c.against = sb.means.count(c.quantity) ? sb.means.at(c.quantity) : SteadyMean{};
    const double combined = std::hypot(c.reference.error, c.against.error);
    c.difference = c.against.mean - c.reference.mean;
    if (combined > 0 && std::isfinite(combined))
      c.sigmas = std::abs(c.difference) / combined;
    else if (c.difference == 0)
      c.sigmas = 0;  // identical (e.g. no contacts in either)
    c.in_verdict = q < 3;
    if (c.in_verdict) {
      if (!std::isfinite(c.sigmas))
        known = false;
      else if (c.sigmas > out.worst_sigmas)
        out.worst_sigmas = c.sigmas, out.worst_label = c.label;
    }
    c.agree = std::isfinite(c.sigmas) && c.sigmas <= threshold;
    out.statistics.push_back(c);
  }
  out.verdict = !known                          ? CrosscheckVerdict::no_error_bars
                : out.worst_sigmas <= threshold ? CrosscheckVerdict::agree
                                                : CrosscheckVerdict::disagree;
}

}  // namespace

void check_crosscheck_study(const CrosscheckStudy& s) {
  integrator_named(s.reference, "--reference");
  integrator_named(s.against, "--against");
  if (s.snapshots < 2) throw InputError("--snapshots must be >= 2");
}

CrosscheckPlan plan_crosscheck(const CrosscheckStudy& s, const StudyContext& c) {
  check_crosscheck_study(s);
  CrosscheckPlan plan;
  plan.reference = s.reference;
  plan.against = s.against;
  plan.window = c.strain;
  plan.agreement_sigmas = s.agreement_sigmas;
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
    if (!is_adaptive(method) && s.disp_max)
      p.overrides.push_back("integrator.disp_max=" + toml_value_text(*s.disp_max));
    return p;
  };
  plan.runs = {point("reference", s.reference), point("against", s.against)};
  if (!is_adaptive(s.against) && s.disp_max && c.parameters.integrator.dt)
    std::fprintf(
        stderr,
        "crosscheck study: the case sets integrator.dt = %g, so --disp-max has no effect (give --dt, or a case "
        "without dt)\n",
        *c.parameters.integrator.dt);
  return plan;
}

DivergenceFit fit_divergence(const std::vector<std::pair<double, double>>& samples) {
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
  DivergenceFit fit;
  fit.points = fit_x.size();
  if (!fit_x.empty()) fit.from_strain = fit_x.front(), fit.to_strain = fit_x.back();
  if (fit_x.size() >= 3) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    const double n = static_cast<double>(fit_x.size());
    for (std::size_t k = 0; k < fit_x.size(); ++k)
      sx += fit_x[k], sy += fit_y[k], sxx += fit_x[k] * fit_x[k], sxy += fit_x[k] * fit_y[k];
    const double d = n * sxx - sx * sx;
    if (d > 0) fit.growth_rate = (n * sxy - sx * sy) / d, fit.intercept = (sy - fit.growth_rate * sx) / n;
  }
  return fit;
}

const SteadyComparison* CrosscheckAnalysis::statistic(const std::string& quantity) const {
  for (const SteadyComparison& c : statistics)
    if (c.quantity == quantity) return &c;
  return nullptr;
}

CrosscheckAnalysis analyse_crosscheck(const CrosscheckPlan& plan, const std::vector<StudyRun>& runs,
                                      double skip_fraction, int blocks) {
  CrosscheckAnalysis out;
  if (runs[0].record) out.reference_status = runs[0].record->status, out.reference_stats = runs[0].record->stats;
  if (runs[1].record) out.against_status = runs[1].record->status, out.against_stats = runs[1].record->stats;
  if (!runs[0].finished() || !runs[1].finished()) return out;
  compare_series(*runs[0].record, *runs[1].record, out);
  compare_statistics(*runs[0].record, *runs[1].record, skip_fraction, blocks, plan.agreement_sigmas, out);
  return out;
}

}  // namespace oobleck
