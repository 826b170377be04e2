// The stepsize study: one case run by BDF and by a fixed-step method at several disp_max, each
// compared with a converged reference (departure strain, late-window η_r and Z, thickened or not).
// Not the run step (study/runs.hpp) nor the files and prose (src/study/stepsize_output.cpp).
#pragma once

#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "oobleck/study/runs.hpp"
#include "oobleck/study/study.hpp"
#include "oobleck/sweep/sweep.hpp"

namespace oobleck {

// Does a method's trajectory depart from the converged one, and does it thicken?
struct StepsizeStudy {
  StudyOptions options;
  std::string fixed_method = "predictor-corrector";  // the fixed-step method run at every disp_max
  std::string disp_max = "1e-3,3e-4,1e-4";           // a comma list
  // integrator.scheme of the fixed-step runs: SCHEME (at every --disp-max) or SCHEME:D[/D...] (at
  // those): LF_DEM's own step at every disp_max, oobleck's at LF_DEM's default step.
  std::string fixed_schemes = "lfdem,oobleck:1e-3";
  bool stability_cap = false;  // false: LF_DEM's plain step rule dt = disp_max / max speed (see docs/crosscheck.md)
  double rtol = 1e-3;          // the BDF run's tolerance (atol scaled with the case's)
  std::optional<double> reference_rtol;  // the reference: BDF at this rtol (default: rtol / 10) ...
  bool reference_finest = false;         // ... or the fixed-step run at the smallest disp_max
  double departure_threshold = 0.1;      // |η_r − η_ref| / η_ref above this ...
  double departure_sustain = 0.02;       // ... at every row over this much strain
  double thickened_eta = 80;             // thickened: late-window mean η_r above this ...
  double thickened_contacts = 2;         // ... or late-window mean contacts per particle above this
  std::vector<std::string> lfdem_files;  // LF_DEM data_*.dat series drawn with the runs
};

// One entry of --fixed-schemes: an integrator.scheme and the disp_max it runs at.
struct FixedScheme {
  std::string scheme;            // "lfdem" or "oobleck"
  std::vector<double> disp_max;  // by decreasing value
};

// Throws InputError naming --fixed-schemes and the accepted values; disp_max given as the default list.
std::vector<FixedScheme> parse_fixed_schemes(const std::string& text, const std::vector<double>& disp_max);

// One method's run in the study.
struct StepsizeMethod {
  std::string label;       // "bdf rtol 1e-3", "lfdem predictor-corrector disp_max 0.0001"
  std::string method;      // integrator.method
  std::string scheme;      // integrator.scheme of a fixed-step run; empty for BDF
  double step_parameter;   // rtol or disp_max
  bool reference = false;  // the converged trajectory the others are compared with
  RunPoint run;
};

struct StepsizePlan {
  double window = 0;
  std::vector<StepsizeMethod> methods;  // BDF, each scheme's runs by decreasing disp_max, then a BDF reference
  std::size_t reference = 0;            // index into methods
};

// Throws InputError for a bad option (before any folder is made).
void check_stepsize_study(const StepsizeStudy& s);
StepsizePlan plan_stepsize(const StepsizeStudy& s, const StudyContext& c);

// ---- the analysis, on plain series (unit-tested on hand-made ones) ---------------------------

constexpr double kNoStrain = std::numeric_limits<double>::quiet_NaN();

// A (strain, value) series; strains increasing.
struct StrainSeries {
  std::vector<double> strain, value;
};

// value of s at strain g by linear interpolation; NaN outside s's strain range.
double interpolate(const StrainSeries& s, double g);

// The first strain at which |eta − reference| / reference exceeds `threshold` at this row and
// at every later row up to `sustain` strain beyond it (a row that far must exist: a departure
// in the last `sustain` of the series is not confirmed). NaN: no sustained departure.
double departure_strain(const StrainSeries& eta, const StrainSeries& reference, double threshold, double sustain);

// Mean and extremes of a series over strain ≥ from.
struct WindowMean {
  double mean = kNoStrain, min = kNoStrain, max = kNoStrain;
  std::size_t rows = 0;
};
WindowMean window_mean(const StrainSeries& s, double from);

// Thickened: late mean η_r > eta_threshold or late mean contacts per particle > contacts_threshold.
bool thickened(const WindowMean& eta, const WindowMean& contacts, double eta_threshold, double contacts_threshold);

// What the study concludes about one method.
struct StepsizeResult {
  std::string status = "missing";
  std::optional<IntegratorStats> stats;
  StrainSeries eta, contacts;  // η_r and contacts per particle against strain since the start
  double departure = kNoStrain;
  double max_difference = kNoStrain, mean_difference = kNoStrain;  // |Δη_r|/η_ref over the shared strains
  WindowMean late_eta, late_contacts;
  bool thickened = false;
  bool finished() const { return status == "finished"; }
};

struct StepsizeAnalysis {
  double late_from = 0;  // the late window: strain ≥ this
  std::vector<StepsizeResult> results;  // as the plan's methods
  bool compared = false;                // the reference finished
};

StepsizeAnalysis analyse_stepsize(const StepsizeStudy& s, const StepsizePlan& plan, const std::vector<StudyRun>& runs);

// Each runs the study, writes its files and returns the result object (what --json prints);
// the command prints the summary; exit code as the other studies'.
nlohmann::json run_stepsize_study(const StepsizeStudy& s);
int command_study_stepsize(const StepsizeStudy& s);

}  // namespace oobleck
