// The stiffness study's plan and analysis: one case at several k_n (k_t scaled with it); does
// the steady state depend on the particle stiffness?
#include "oobleck/app/study_stiffness.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <tuple>

#include "oobleck/util/errors.hpp"

namespace oobleck {

namespace {

constexpr double nan = StiffnessLevel::unknown;

// Per row (rows without contacts have no fraction), then the steady mean of that series.
SteadyMean frictional_fraction(const RunRecord& r, double skip_fraction, int blocks) {
  const auto& z = r.series.column("contacts_per_particle");
  const auto& zf = r.series.column("frictional_contacts_per_particle");
  std::vector<double> fraction(z.size(), nan);
  for (std::size_t k = 0; k < z.size(); ++k)
    if (z[k] > 0) fraction[k] = zf[k] / z[k];
  return steady_mean(fraction, r.series.column("strain"), skip_fraction, blocks);
}

// The finished level nearest scale 1 (level 0 if none finished).
std::size_t reference_level(const StiffnessPlan& plan, const std::vector<StiffnessLevel>& levels) {
  std::size_t ref = 0;
  for (std::size_t k = 0; k < levels.size(); ++k)
    if (levels[k].status == "finished" &&
        (levels[ref].status != "finished" ||
         std::abs(std::log(plan.levels[k].scale)) < std::abs(std::log(plan.levels[ref].scale))))
      ref = k;
  return ref;
}

// Deviations from the reference level in combined standard errors, and the weighted slope d ln η_r/d ln k_n.
void compare_levels(const StiffnessPlan& plan, StiffnessAnalysis& a) {
  std::vector<double> lx, ly, ls;
  a.largest_deviation_at = a.reference;
  for (std::size_t k = 0; k < a.levels.size(); ++k) {
    StiffnessLevel& l = a.levels[k];
    if (!std::isfinite(l.viscosity.mean) || l.status != "finished") continue;
    lx.push_back(std::log(plan.levels[k].kn));
    ly.push_back(std::log(l.viscosity.mean));
    ls.push_back(l.viscosity.error / l.viscosity.mean);
    const StiffnessLevel& r = a.levels[a.reference];
    const double combined = std::hypot(l.viscosity.error, r.viscosity.error);
    if (k == a.reference) {
      l.deviation_sigmas = 0;
    } else if (combined > 0 && std::isfinite(combined)) {
      l.deviation_sigmas = std::abs(l.viscosity.mean - r.viscosity.mean) / combined;
      if (l.deviation_sigmas > a.largest_deviation)
        a.largest_deviation = l.deviation_sigmas, a.largest_deviation_at = k;
    } else {
      a.errors_known = false;
    }
  }
  std::tie(a.slope, a.slope_error) = weighted_slope(lx, ly, ls);
}

StiffnessVerdict verdict_of(const StiffnessAnalysis& a) {
  if (a.finished < 2) return StiffnessVerdict::too_few_runs;
  if (!a.errors_known) return StiffnessVerdict::no_error_bars;
  if (!std::isfinite(a.slope_error)) return StiffnessVerdict::no_slope_error;
  // The test: is the slope d ln η_r/d ln k_n significant (beyond 2 standard errors)?
  const bool independent = std::isfinite(a.slope) && std::abs(a.slope) <= 2 * a.slope_error;
  return independent ? StiffnessVerdict::independent : StiffnessVerdict::dependent;
}

}  // namespace

void check_stiffness_study(const StiffnessStudy& s) {
  parse_number_list(s.kn_scale, "--kn-scale");
  if (s.snapshots < 1) throw InputError("--snapshots must be >= 1");
}

StiffnessPlan plan_stiffness(const StiffnessStudy& s, const StudyContext& c) {
  check_stiffness_study(s);
  StiffnessPlan plan;
  plan.window = c.strain;
  plan.kn = c.parameters.contact.kn;
  plan.kt = c.parameters.contact.tangential_stiffness();
  for (double f : parse_number_list(s.kn_scale, "--kn-scale")) {
    StiffnessLevelPlan l;
    l.scale = f, l.kn = f * plan.kn, l.kt = f * plan.kt;
    l.run.name = fmt::format("kn-scale{:g}", f);
    l.run.overrides = {fmt::format("run.strain={}", toml_value_text(plan.window)),
                       fmt::format("run.snapshot_interval={}", toml_value_text(plan.window / s.snapshots)),
                       fmt::format("contact.kn={}", toml_value_text(l.kn)),
                       fmt::format("contact.kt={}", toml_value_text(l.kt))};
    plan.levels.push_back(l);
  }
  return plan;
}

StiffnessLevel measure_stiffness_level(const RunRecord& r, double skip_fraction, int blocks) {
  StiffnessLevel l;
  l.status = r.status;
  l.wall = r.stats.wall_seconds;
  const RunStatistics st = run_statistics(r, skip_fraction, blocks);
  auto get = [&](const char* col) { return st.means.count(col) ? st.means.at(col) : SteadyMean{}; };
  l.viscosity = get("viscosity");
  l.viscosity_contact = get("viscosity_contact");
  l.n1 = get("N1");
  l.pressure = get("pressure");
  l.contacts = get("contacts_per_particle");
  l.frictional = get("frictional_contacts_per_particle");
  l.sliding = get("sliding_contacts_per_particle");
  l.max_overlap = get("max_overlap");
  l.max_overlap_peak = st.max_overlap_peak;
  if (r.series.has("contacts_per_particle") && r.series.has("frictional_contacts_per_particle")) {
    const SteadyMean f = frictional_fraction(r, skip_fraction, blocks);
    l.frictional_fraction = f.mean;
    l.frictional_fraction_err = f.error;
  }
  double sum = 0;
  std::size_t count = 0;
  for (const Snapshot& snap : r.snapshots) {
    if (snap.strain - r.start_strain < st.from_strain - 1e-9) continue;
    const ContactOverlaps o = contact_overlaps(snap);
    count += o.count;
    sum += o.sum;
  }
  l.contact_overlap_mean = count ? sum / static_cast<double>(count) : nan;
  l.contact_samples = count;
  return l;
}

StiffnessAnalysis analyse_stiffness(const StiffnessPlan& plan, const std::vector<StudyRun>& runs, double skip_fraction,
                                    int blocks) {
  StiffnessAnalysis a;
  a.levels.resize(plan.levels.size());
  for (std::size_t k = 0; k < runs.size(); ++k) {
    if (!runs[k].record) continue;
    a.levels[k] = measure_stiffness_level(*runs[k].record, skip_fraction, blocks);
    if (a.levels[k].status == "finished") ++a.finished;
  }
  a.reference = reference_level(plan, a.levels);
  compare_levels(plan, a);
  std::vector<double> ox, oy;
  for (std::size_t k = 0; k < a.levels.size(); ++k)
    if (a.levels[k].contact_overlap_mean > 0)
      ox.push_back(plan.levels[k].kn), oy.push_back(a.levels[k].contact_overlap_mean);
  a.overlap_slope = log_log_slope(ox, oy);
  a.verdict = verdict_of(a);
  return a;
}

std::pair<double, double> weighted_slope(const std::vector<double>& x, const std::vector<double>& y,
                                         const std::vector<double>& sigma) {
  bool weighted = true;
  for (double s : sigma) weighted = weighted && s > 0 && std::isfinite(s);
  double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (!std::isfinite(x[k]) || !std::isfinite(y[k])) continue;
    const double w = weighted ? 1 / (sigma[k] * sigma[k]) : 1.0;
    sw += w, sx += w * x[k], sy += w * y[k], sxx += w * x[k] * x[k], sxy += w * x[k] * y[k], ++n;
  }
  if (n < 2) return {nan, nan};
  const double d = sw * sxx - sx * sx;
  if (!(d > 0)) return {nan, nan};
  const double b = (sw * sxy - sx * sy) / d, a = (sy - b * sx) / sw;
  double chi2 = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (!std::isfinite(x[k]) || !std::isfinite(y[k])) continue;
    const double w = weighted ? 1 / (sigma[k] * sigma[k]) : 1.0;
    chi2 += w * (y[k] - a - b * x[k]) * (y[k] - a - b * x[k]);
  }
  double err = std::sqrt(sw / d);
  if (n > 2) {
    const double reduced = chi2 / static_cast<double>(n - 2);
    if (!weighted)
      err *= std::sqrt(reduced);
    else if (reduced > 1)
      err *= std::sqrt(reduced);
  } else if (!weighted) {
    err = nan;
  }
  return {b, err};
}

}  // namespace oobleck
