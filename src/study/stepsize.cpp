// The stepsize study's plan and analysis: BDF and a fixed-step method at several disp_max from one
// state; where each leaves the converged trajectory, where it settles, and whether it thickens.
#include "oobleck/study/stepsize.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "oobleck/integrators/registry.hpp"
#include "oobleck/util/errors.hpp"

namespace oobleck {

namespace {

// Run names and labels carry the step parameter as the user would type it.
std::string short_number(double v) { return fmt::format("{:g}", v); }

StepsizeMethod bdf_method(double rtol, const StudyContext& c, const std::vector<std::string>& window_keys,
                          const std::string& prefix) {
  StepsizeMethod m;
  m.method = "bdf";
  m.step_parameter = rtol;
  m.label = fmt::format("bdf rtol {}", short_number(rtol));
  m.run.name = fmt::format("{}bdf-rtol{}", prefix, short_number(rtol));
  m.run.overrides = window_keys;
  m.run.overrides.push_back("integrator.method=bdf");
  m.run.overrides.push_back("integrator.rtol=" + toml_value_text(rtol));
  m.run.overrides.push_back("integrator.atol=" +
                            toml_value_text(rtol * c.parameters.integrator.atol / c.parameters.integrator.rtol));
  return m;
}

StepsizeMethod fixed_step_method(const std::string& method, const std::string& scheme, double disp_max,
                                 bool stability_cap, const std::vector<std::string>& window_keys) {
  StepsizeMethod m;
  m.method = method;
  m.scheme = scheme;
  m.step_parameter = disp_max;
  m.label = fmt::format("{} {} disp_max {}", scheme, method, short_number(disp_max));
  m.run.name = fmt::format("{}-{}-dispmax{}", scheme, method, short_number(disp_max));
  m.run.overrides = window_keys;
  m.run.overrides.push_back("integrator.method=" + method);
  m.run.overrides.push_back("integrator.scheme=" + scheme);
  m.run.overrides.push_back("integrator.disp_max=" + toml_value_text(disp_max));
  // The cap shrinks the step below disp_max / max speed once contacts are stiff (measured on
  // cases/crosscheck: 19,609 steps at disp_max 1e-3 over strain 0.3): not the rule under study.
  // (The lfdem scheme has no cap, as LF_DEM.)
  if (!stability_cap) m.run.overrides.push_back("integrator.stability_cap=false");
  return m;
}

std::vector<double> decreasing_unique(std::vector<double> v) {
  std::sort(v.rbegin(), v.rend());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

// integrator.scheme's values (src/io/case_schema.cpp).
const std::vector<std::string> kFixedSchemes = {"lfdem", "oobleck"};
constexpr const char* kFixedSchemesAccepted =
    "accepted: a comma list of lfdem or oobleck, each alone (at every --disp-max) or as SCHEME:D[/D...]";

double relative_difference(double value, double reference) { return std::abs(value - reference) / std::abs(reference); }

}  // namespace

std::vector<FixedScheme> parse_fixed_schemes(const std::string& text, const std::vector<double>& disp_max) {
  std::vector<FixedScheme> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    item.erase(std::remove_if(item.begin(), item.end(), [](unsigned char ch) { return std::isspace(ch); }), item.end());
    if (item.empty()) continue;
    const std::size_t colon = item.find(':');
    FixedScheme f;
    f.scheme = item.substr(0, colon);
    if (std::find(kFixedSchemes.begin(), kFixedSchemes.end(), f.scheme) == kFixedSchemes.end())
      throw InputError(
          fmt::format("--fixed-schemes {}: '{}' is not a scheme ({})", text, f.scheme, kFixedSchemesAccepted));
    for (const FixedScheme& g : out)
      if (g.scheme == f.scheme)
        throw InputError(
            fmt::format("--fixed-schemes {}: '{}' is listed twice ({})", text, f.scheme, kFixedSchemesAccepted));
    if (colon == std::string::npos) {
      f.disp_max = disp_max;
    } else {
      std::string list = item.substr(colon + 1);
      std::replace(list.begin(), list.end(), '/', ',');
      f.disp_max = parse_number_list(list, "--fixed-schemes " + f.scheme + ":");
    }
    f.disp_max = decreasing_unique(f.disp_max);
    out.push_back(std::move(f));
  }
  if (out.empty())
    throw InputError(fmt::format("--fixed-schemes '{}': no scheme given ({})", text, kFixedSchemesAccepted));
  return out;
}

void check_stepsize_study(const StepsizeStudy& s) {
  if (integrator_named(s.fixed_method, "--fixed-method").step_control != StepControl::dt_or_disp_max)
    throw InputError(fmt::format("--fixed-method {}: not a method with the disp_max step rule (one of {})", s.fixed_method,
                                 integrator_names_where([](const IntegratorRow& r) {
                                   return r.step_control == StepControl::dt_or_disp_max;
                                 })));
  for (const FixedScheme& f : parse_fixed_schemes(s.fixed_schemes, parse_number_list(s.disp_max, "--disp-max")))
    if (f.scheme != "oobleck" && s.fixed_method != "predictor-corrector")
      throw InputError(
          fmt::format("--fixed-schemes {}: the {} scheme is a predictor-corrector (--fixed-method "
                      "predictor-corrector; with --fixed-method {} use --fixed-schemes oobleck)",
                      s.fixed_schemes, f.scheme, s.fixed_method));
  if (!(s.rtol > 0 && s.rtol <= 0.1)) throw InputError("--rtol must be in (0, 0.1]");
  if (s.reference_rtol && !(*s.reference_rtol > 0 && *s.reference_rtol <= 0.1))
    throw InputError("--reference-rtol must be in (0, 0.1]");
  if (s.reference_rtol && s.reference_finest) throw InputError("--reference-rtol and --reference-finest exclude each other");
  if (!(s.departure_threshold > 0)) throw InputError("--threshold must be > 0");
  if (!(s.departure_sustain >= 0)) throw InputError("--sustain must be >= 0");
  check_steady_options(s.options.skip_fraction, s.options.blocks);
}

StepsizePlan plan_stepsize(const StepsizeStudy& s, const StudyContext& c) {
  check_stepsize_study(s);
  StepsizePlan plan;
  plan.window = c.strain;
  // One final snapshot and checkpoint: the analysis reads the time series only.
  const std::vector<std::string> window_keys = {fmt::format("run.strain={}", toml_value_text(c.strain)),
                                                fmt::format("run.snapshot_interval={}", toml_value_text(c.strain)),
                                                fmt::format("run.checkpoint_interval={}", toml_value_text(c.strain))};
  plan.methods.push_back(bdf_method(s.rtol, c, window_keys, ""));
  const std::vector<FixedScheme> schemes =
      parse_fixed_schemes(s.fixed_schemes, parse_number_list(s.disp_max, "--disp-max"));
  std::size_t finest = 0;  // the fixed-step run at the smallest disp_max (the first scheme's on a tie)
  for (const FixedScheme& f : schemes)
    for (double d : f.disp_max) {
      plan.methods.push_back(fixed_step_method(s.fixed_method, f.scheme, d, s.stability_cap, window_keys));
      if (finest == 0 || d < plan.methods[finest].step_parameter) finest = plan.methods.size() - 1;
    }
  // An error-controlled reference, ten times tighter than the BDF under test and independent of
  // the fixed-step runs it judges (and, measured on cases/crosscheck, cheaper than disp_max 1e-4).
  if (s.reference_finest) {
    plan.reference = finest;
  } else {
    plan.methods.push_back(bdf_method(s.reference_rtol.value_or(s.rtol / 10), c, window_keys, "reference-"));
    plan.methods.back().label += " (reference)";
    plan.reference = plan.methods.size() - 1;
  }
  plan.methods[plan.reference].reference = true;
  if (c.parameters.integrator.dt)
    std::fprintf(stderr,
                 "stepsize study: the case sets integrator.dt = %g, so --disp-max has no effect (remove dt from the "
                 "case)\n",
                 *c.parameters.integrator.dt);
  return plan;
}

double interpolate(const StrainSeries& s, double g) {
  const std::vector<double>& x = s.strain;
  if (x.empty() || g < x.front() - 1e-12 || g > x.back() + 1e-12) return kNoStrain;
  const auto hi = std::lower_bound(x.begin(), x.end(), g - 1e-12);
  const std::size_t k = static_cast<std::size_t>(hi - x.begin());
  if (k == 0 || std::abs(x[k] - g) <= 1e-12) return s.value[k];
  const double w = (g - x[k - 1]) / (x[k] - x[k - 1]);
  return (1 - w) * s.value[k - 1] + w * s.value[k];
}

double departure_strain(const StrainSeries& eta, const StrainSeries& reference, double threshold, double sustain) {
  const std::size_t n = eta.strain.size();
  std::vector<char> above(n, 0), known(n, 0);
  for (std::size_t k = 0; k < n; ++k) {
    const double r = interpolate(reference, eta.strain[k]);
    if (!std::isfinite(r) || !std::isfinite(eta.value[k])) continue;
    known[k] = 1;
    above[k] = relative_difference(eta.value[k], r) > threshold;
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (!above[k]) continue;
    const double until = eta.strain[k] + sustain;
    bool sustained = true, reached = false;
    for (std::size_t j = k; j < n && eta.strain[j] <= until + 1e-12; ++j) {
      if (known[j] && !above[j]) sustained = false;
      if (known[j] && eta.strain[j] >= until - 1e-12) reached = true;
    }
    if (sustained && reached) return eta.strain[k];
  }
  return kNoStrain;
}

WindowMean window_mean(const StrainSeries& s, double from) {
  WindowMean w;
  double sum = 0;
  for (std::size_t k = 0; k < s.strain.size(); ++k) {
    if (s.strain[k] < from - 1e-12 || !std::isfinite(s.value[k])) continue;
    sum += s.value[k];
    w.min = w.rows ? std::min(w.min, s.value[k]) : s.value[k];
    w.max = w.rows ? std::max(w.max, s.value[k]) : s.value[k];
    ++w.rows;
  }
  if (w.rows) w.mean = sum / static_cast<double>(w.rows);
  return w;
}

bool thickened(const WindowMean& eta, const WindowMean& contacts, double eta_threshold, double contacts_threshold) {
  return (std::isfinite(eta.mean) && eta.mean > eta_threshold) ||
         (std::isfinite(contacts.mean) && contacts.mean > contacts_threshold);
}

StepsizeAnalysis analyse_stepsize(const StepsizeStudy& s, const StepsizePlan& plan, const std::vector<StudyRun>& runs) {
  StepsizeAnalysis a;
  a.late_from = s.options.skip_fraction * plan.window;
  for (std::size_t m = 0; m < plan.methods.size(); ++m) {
    StepsizeResult r;
    if (runs[m].record) r.status = runs[m].record->status, r.stats = runs[m].record->stats;
    if (runs[m].finished()) {
      const RunRecord& rec = *runs[m].record;
      const std::vector<double>& strain = rec.series.column("strain");
      for (double g : strain) r.eta.strain.push_back(g - rec.start_strain);
      r.contacts.strain = r.eta.strain;
      r.eta.value = rec.series.column("viscosity");
      r.contacts.value = rec.series.column("contacts_per_particle");
      r.late_eta = window_mean(r.eta, a.late_from);
      r.late_contacts = window_mean(r.contacts, a.late_from);
      r.thickened = thickened(r.late_eta, r.late_contacts, s.thickened_eta, s.thickened_contacts);
    }
    a.results.push_back(std::move(r));
  }
  const StepsizeResult& ref = a.results[plan.reference];
  a.compared = ref.finished();
  if (!a.compared) return a;
  for (StepsizeResult& r : a.results) {
    if (!r.finished()) continue;
    r.departure = departure_strain(r.eta, ref.eta, s.departure_threshold, s.departure_sustain);
    double sum = 0, largest = 0;
    std::size_t count = 0;
    for (std::size_t k = 0; k < r.eta.strain.size(); ++k) {
      const double v = interpolate(ref.eta, r.eta.strain[k]);
      if (!std::isfinite(v) || !std::isfinite(r.eta.value[k])) continue;
      const double d = relative_difference(r.eta.value[k], v);
      sum += d, largest = std::max(largest, d), ++count;
    }
    if (count) r.mean_difference = sum / static_cast<double>(count), r.max_difference = largest;
  }
  return a;
}

}  // namespace oobleck
