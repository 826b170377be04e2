// The stiffness study's plan and analysis: one case at several k_n (k_t scaled with it); does
// the steady state depend on the particle stiffness?
#include "oobleck/study/stiffness.hpp"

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

// Each steady quantity against x = 1/k_n over the finished levels, weighted by its error bars.
void fit_hard_sphere_limits(const StiffnessPlan& plan, StiffnessAnalysis& a) {
  const std::pair<const char*, SteadyMean StiffnessLevel::*> quantities[] = {
      {"viscosity", &StiffnessLevel::viscosity},
      {"viscosity_contact", &StiffnessLevel::viscosity_contact},
      {"N1", &StiffnessLevel::n1},
      {"N2", &StiffnessLevel::n2},
      {"contacts_per_particle", &StiffnessLevel::contacts},
      {"frictional_contacts_per_particle", &StiffnessLevel::frictional}};
  for (const auto& [name, member] : quantities) {
    std::vector<double> x, y, sigma;
    for (std::size_t k = 0; k < a.levels.size(); ++k) {
      const SteadyMean& m = a.levels[k].*member;
      if (a.levels[k].status != "finished" || !std::isfinite(m.mean)) continue;
      x.push_back(1 / plan.levels[k].kn), y.push_back(m.mean), sigma.push_back(m.error);
    }
    if (x.size() >= 2) a.limits.push_back({name, weighted_line(x, y, sigma)});
  }
}

// Linear in the overlap: overlaps ∝ 1/k_n, and η_r on a straight line in 1/k_n within its errors.
AsymptoticCheck asymptotic_check(const StiffnessAnalysis& a) {
  AsymptoticCheck c;
  const HardSphereLimit* eta = a.limit("viscosity");
  if (!std::isfinite(a.overlap_slope)) {
    c.reason = "no contact overlaps measured (no contacts in the snapshots)";
  } else if (std::abs(a.overlap_slope + 1) > AsymptoticCheck::overlap_slope_tolerance) {
    c.verdict = AsymptoticVerdict::not_asymptotic;
    c.reason = fmt::format("overlaps scale as k_n^{:.2f}, not k_n^-1 (within {:g})", a.overlap_slope,
                           AsymptoticCheck::overlap_slope_tolerance);
  } else if (!eta || !std::isfinite(eta->fit.reduced_chi2)) {
    c.reason = fmt::format("overlaps scale as k_n^{:.2f}, but a straight line in 1/k_n needs 3 or more finished "
                           "levels with error bars to be tested",
                           a.overlap_slope);
  } else if (eta->fit.reduced_chi2 > AsymptoticCheck::max_reduced_chi2) {
    c.verdict = AsymptoticVerdict::not_asymptotic;
    c.reason = fmt::format("η_r is not linear in 1/k_n: reduced χ² {:.3g} > {:g}", eta->fit.reduced_chi2,
                           AsymptoticCheck::max_reduced_chi2);
  } else {
    c.verdict = AsymptoticVerdict::asymptotic;
    c.reason = fmt::format("overlaps scale as k_n^{:.2f} and η_r is linear in 1/k_n (reduced χ² {:.3g})",
                           a.overlap_slope, eta->fit.reduced_chi2);
  }
  return c;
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
  l.n2 = get("N2");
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
  fit_hard_sphere_limits(plan, a);
  a.asymptotic = asymptotic_check(a);
  return a;
}

LineFit weighted_line(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& sigma) {
  bool weighted = true;
  for (double s : sigma) weighted = weighted && s > 0 && std::isfinite(s);
  auto weight = [&](std::size_t k) { return weighted ? 1 / (sigma[k] * sigma[k]) : 1.0; };
  auto usable = [&](std::size_t k) { return std::isfinite(x[k]) && std::isfinite(y[k]); };
  double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  LineFit fit;
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (!usable(k)) continue;
    const double w = weight(k);
    sw += w, sx += w * x[k], sy += w * y[k], sxx += w * x[k] * x[k], sxy += w * x[k] * y[k], ++fit.points;
  }
  const double d = sw * sxx - sx * sx;
  if (fit.points < 2 || !(d > 0)) return fit;
  fit.slope = (sw * sxy - sx * sy) / d;
  fit.intercept = (sy - fit.slope * sx) / sw;
  double chi2 = 0;
  for (std::size_t k = 0; k < x.size(); ++k)
    if (usable(k)) chi2 += weight(k) * std::pow(y[k] - fit.intercept - fit.slope * x[k], 2);
  // Covariance (Σw)^-1 structure of the normal equations: var b = Σw/d, var a = Σwx²/d.
  double scale = 1;
  if (fit.points > 2) {
    fit.reduced_chi2 = chi2 / static_cast<double>(fit.points - 2);
    if (!weighted || fit.reduced_chi2 > 1) scale = std::sqrt(fit.reduced_chi2);
  } else if (!weighted) {
    scale = nan;  // unweighted through two points: no error
  }
  fit.slope_error = std::sqrt(sw / d) * scale;
  fit.intercept_error = std::sqrt(sxx / d) * scale;
  return fit;
}

std::pair<double, double> weighted_slope(const std::vector<double>& x, const std::vector<double>& y,
                                         const std::vector<double>& sigma) {
  const LineFit fit = weighted_line(x, y, sigma);
  return {fit.slope, fit.slope_error};
}

const HardSphereLimit* StiffnessAnalysis::limit(std::string_view quantity) const {
  for (const HardSphereLimit& l : limits)
    if (l.quantity == quantity) return &l;
  return nullptr;
}

}  // namespace oobleck
