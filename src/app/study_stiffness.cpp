// The stiffness study: one case at several k_n (k_t scaled with it); does the steady state
// depend on the particle stiffness?
#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "oobleck/app/study.hpp"
#include "oobleck/util/errors.hpp"
#include "study_support.hpp"

namespace oobleck {

using namespace study_detail;

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

struct Level {
  double scale = nan, kn = nan, kt = nan;
  std::string run, status = "missing";
  SteadyMean viscosity, viscosity_contact, n1, pressure, contacts, frictional, sliding, max_overlap;
  double frictional_fraction = nan, frictional_fraction_err = nan;
  double contact_overlap_mean = nan, max_overlap_peak = nan;
  std::size_t contact_samples = 0;
  double wall = nan;
};

// Weighted least squares of y = a + b x; returns (b, standard error of b). Weights 1/σ²
// where σ is finite and positive, else unweighted; the error is scaled by √(χ²/dof) when
// that exceeds 1 (errors that underestimate the scatter).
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
    if (!weighted) err *= std::sqrt(reduced);
    else if (reduced > 1) err *= std::sqrt(reduced);
  } else if (!weighted) {
    err = nan;
  }
  return {b, err};
}

nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
nlohmann::json mean_json(const SteadyMean& m) { return {{"mean", num(m.mean)}, {"error", num(m.error)}}; }

}  // namespace

nlohmann::json run_stiffness_study(const StiffnessStudy& s) {
  const StudyOptions& o = s.options;
  const std::vector<double> scales = parse_number_list(s.kn_scale, "--kn-scale");
  if (s.snapshots < 1) throw InputError("--snapshots must be >= 1");
  StudyContext c = prepare(o, "stiffness");
  const double window = c.strain;
  const double kn = c.parameters.contact.kn, kt = c.parameters.contact.tangential_stiffness();
  std::vector<RunPoint> points;
  std::vector<Level> levels;
  for (double f : scales) {
    RunPoint p;
    p.name = fmt::format("kn-scale{:g}", f);
    p.overrides = {fmt::format("run.strain={}", toml_value_text(window)),
                   fmt::format("run.snapshot_interval={}", toml_value_text(window / s.snapshots)),
                   fmt::format("contact.kn={}", toml_value_text(f * kn)), fmt::format("contact.kt={}", toml_value_text(f * kt))};
    points.push_back(p);
    Level l;
    l.scale = f, l.kn = f * kn, l.kt = f * kt, l.run = p.name;
    levels.push_back(l);
  }
  bool interrupted = false;
  const std::vector<StudyRun> runs = run_points(c, points, &interrupted);
  int finished = 0;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    Level& l = levels[k];
    if (!runs[k].record) continue;
    const RunRecord& r = *runs[k].record;
    l.status = r.status;
    l.wall = r.stats.wall_seconds;
    const RunStatistics st = run_statistics(r, o.skip_fraction, o.blocks);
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
      // Per row (rows without contacts have no fraction), then the steady mean of that series.
      const auto& z = r.series.column("contacts_per_particle");
      const auto& zf = r.series.column("frictional_contacts_per_particle");
      std::vector<double> fraction(z.size(), nan);
      for (std::size_t k = 0; k < z.size(); ++k)
        if (z[k] > 0) fraction[k] = zf[k] / z[k];
      const SteadyMean f = steady_mean(fraction, r.series.column("strain"), o.skip_fraction, o.blocks);
      l.frictional_fraction = f.mean;
      l.frictional_fraction_err = f.error;
    }
    double sum = 0;
    std::size_t count = 0;
    for (const Snapshot& snap : r.snapshots) {
      if (snap.strain - r.start_strain < st.from_strain - 1e-9) continue;
      double part = 0;
      count += contact_overlaps(snap, &part).second;
      sum += part;
    }
    l.contact_overlap_mean = count ? sum / static_cast<double>(count) : nan;
    l.contact_samples = count;
    if (l.status == "finished") ++finished;
  }

  // Against the level nearest scale 1: deviations in combined standard errors; the slope d ln η/d ln k_n.
  std::size_t ref = 0;
  for (std::size_t k = 0; k < levels.size(); ++k)
    if (levels[k].status == "finished" &&
        (levels[ref].status != "finished" || std::abs(std::log(levels[k].scale)) < std::abs(std::log(levels[ref].scale))))
      ref = k;
  std::vector<double> lx, ly, ls;
  double worst = 0;
  std::size_t worst_at = ref;
  bool errors_known = true;
  nlohmann::json pts = nlohmann::json::array();
  CsvTable csv;
  for (std::size_t k = 0; k < levels.size(); ++k) {
    const Level& l = levels[k];
    double sigmas = nan;
    if (std::isfinite(l.viscosity.mean) && l.status == "finished") {
      lx.push_back(std::log(l.kn));
      ly.push_back(std::log(l.viscosity.mean));
      ls.push_back(l.viscosity.error / l.viscosity.mean);
      const Level& r = levels[ref];
      const double combined = std::hypot(l.viscosity.error, r.viscosity.error);
      if (k != ref) {
        if (combined > 0 && std::isfinite(combined)) {
          sigmas = std::abs(l.viscosity.mean - r.viscosity.mean) / combined;
          if (sigmas > worst) worst = sigmas, worst_at = k;
        } else {
          errors_known = false;
        }
      } else {
        sigmas = 0;
      }
    }
    csv.add_row();
    csv.set("kn_scale", l.scale);
    csv.set("kn", l.kn);
    csv.set("kt", l.kt);
    csv.set("status", l.status);
    csv.set("viscosity", l.viscosity);
    csv.set("viscosity_contact", l.viscosity_contact);
    csv.set("N1", l.n1);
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
    csv.set("deviation_sigmas", sigmas);
    csv.set("wall_seconds", l.wall);
    csv.set("run", l.run);
    pts.push_back({{"kn_scale", l.scale},
                   {"kn", l.kn},
                   {"kt", l.kt},
                   {"status", l.status},
                   {"viscosity", mean_json(l.viscosity)},
                   {"N1", mean_json(l.n1)},
                   {"contacts_per_particle", mean_json(l.contacts)},
                   {"frictional_fraction", {{"mean", num(l.frictional_fraction)}, {"error", num(l.frictional_fraction_err)}}},
                   {"contact_overlap_mean", num(l.contact_overlap_mean)},
                   {"max_overlap", mean_json(l.max_overlap)},
                   {"max_overlap_peak", num(l.max_overlap_peak)},
                   {"deviation_sigmas", num(sigmas)}});
  }
  const auto [slope, slope_err] = weighted_slope(lx, ly, ls);
  std::vector<double> ox, oy;
  for (const Level& l : levels)
    if (l.contact_overlap_mean > 0) ox.push_back(l.kn), oy.push_back(l.contact_overlap_mean);
  const double overlap_slope = log_log_slope(ox, oy);

  nlohmann::json result;
  result["study"] = "stiffness";
  result["case"] = c.parameters.case_file.string();
  result["strain_window"] = window;
  result["kn"] = kn;
  result["kt"] = kt;
  result["levels"] = pts;
  result["reference_scale"] = levels[ref].scale;
  result["slope"] = {{"value", num(slope)}, {"error", num(slope_err)}};
  result["overlap_slope"] = num(overlap_slope);
  result["largest_deviation_sigmas"] = num(finished >= 2 ? worst : nan);
  std::string verdict;
  bool independent = false;
  if (finished < 2) {
    verdict = "UNDETERMINED: fewer than two runs finished";
  } else if (!errors_known) {
    verdict = "UNDETERMINED: no error bars (too few steady rows: lengthen --strain)";
  } else {
    // The test: is the slope d ln η_r/d ln k_n significant (beyond 2 standard errors)?
    const Level& w = levels[worst_at];
    const Level& r = levels[ref];
    independent = std::isfinite(slope) && std::isfinite(slope_err) && std::abs(slope) <= 2 * slope_err;
    const std::string deviation =
        worst_at == ref ? std::string("all levels equal")
                        : fmt::format("largest deviation from k_n ×{:g}: {:+.3g} % at ×{:g} ({:.2g}σ)", r.scale,
                                      100 * (w.viscosity.mean / r.viscosity.mean - 1), w.scale, worst);
    if (!std::isfinite(slope_err))
      verdict = fmt::format("UNDETERMINED: d ln η_r/d ln k_n = {} without an error (need 3 or more levels, or error bars)",
                            number(slope, 2));
    else if (independent)
      verdict = fmt::format("stiffness-INDEPENDENT within error bars: d ln η_r/d ln k_n = {} ± {} (not 2σ from 0); {}",
                            number(slope, 2), number(slope_err, 2), deviation);
    else
      verdict = fmt::format("stiffness-DEPENDENT: d ln η_r/d ln k_n = {} ± {} ({:.2g}σ from 0); {}", number(slope, 2),
                            number(slope_err, 2), std::abs(slope) / slope_err, deviation);
  }
  result["stiffness_independent"] = independent;
  result["verdict"] = verdict;
  std::vector<std::string> rows;
  for (const Level& l : levels)
    rows.push_back(fmt::format("×{:g}: η_r = {} ± {}, Z = {}, mean contact overlap {}", l.scale, number(l.viscosity.mean, 4),
                               number(l.viscosity.error, 2), number(l.contacts.mean, 3), percent(l.contact_overlap_mean, 2)));
  std::string text = fmt::format(
      "Stiffness study of {} (k_n = {}, k_t = {}, scaled together) over strain {}, steady means over the last {:g} % of "
      "each run: {}. Overlaps scale as k_n^{}. Verdict: {}.",
      c.parameters.name, number(kn, 4), number(kt, 4), number(window), 100 * (1 - o.skip_fraction), fmt::join(rows, "; "),
      number(overlap_slope, 2), verdict);
  result["exit_code"] = interrupted ? 130 : finished == 0 ? 3 : 0;
  write_outputs(c, o, csv, result, text);
  return result;
}

int command_study_stiffness(const StiffnessStudy& s) { return report(s.options, run_stiffness_study(s)); }

}  // namespace oobleck
