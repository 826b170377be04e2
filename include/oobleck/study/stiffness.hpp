// The stiffness study in typed steps: the plan (one case at several k_n, k_t scaled with it) and
// the analysis of the runs' records (steady means, contact overlaps, d ln η_r/d ln k_n, the
// verdict, the hard-sphere limit 1/k_n → 0 and whether the levels are asymptotic). Not the run step (study/runs.hpp) nor the files and prose (src/study/stiffness_output.cpp).
#pragma once

#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "oobleck/study/runs.hpp"
#include "oobleck/study/study.hpp"
#include "oobleck/sweep/sweep.hpp"

namespace oobleck {

struct StiffnessLevelPlan {
  double scale = 0, kn = 0, kt = 0;  // the factor and the stiffnesses it gives
  RunPoint run;
};

struct StiffnessPlan {
  double window = 0;      // strain window
  double kn = 0, kt = 0;  // the case's
  std::vector<StiffnessLevelPlan> levels;
};

// Throws InputError for a bad --kn-scale or snapshot count (before any folder is made).
void check_stiffness_study(const StiffnessStudy& s);
StiffnessPlan plan_stiffness(const StiffnessStudy& s, const StudyContext& c);

// The steady state of one level (NaN where unknown).
struct StiffnessLevel {
  static constexpr double unknown = std::numeric_limits<double>::quiet_NaN();
  std::string status = "missing";
  SteadyMean viscosity, viscosity_contact, n1, n2, pressure, contacts, frictional, sliding, max_overlap;
  double frictional_fraction = unknown, frictional_fraction_err = unknown;  // steady mean of Z_f/Z per row
  double contact_overlap_mean = unknown;  // over the contacts of the steady snapshots, in ā
  std::size_t contact_samples = 0;        // contacts averaged
  double max_overlap_peak = unknown;
  double deviation_sigmas = unknown;  // |η_r − η_r at the reference level| in combined standard errors
  double wall = unknown;
};

enum class StiffnessVerdict { too_few_runs, no_error_bars, no_slope_error, independent, dependent };

// A weighted straight line y = a + b x: coefficients, standard errors, reduced χ² (NaN with no
// degrees of freedom) and the points used.
struct LineFit {
  double intercept = StiffnessLevel::unknown, intercept_error = StiffnessLevel::unknown;
  double slope = StiffnessLevel::unknown, slope_error = StiffnessLevel::unknown;
  double reduced_chi2 = StiffnessLevel::unknown;
  std::size_t points = 0;
};

// One steady quantity against 1/k_n over the finished levels, Q = Q_0 + c/k_n: in the
// asymptotic regime (overlaps ∝ 1/k_n) the intercept Q_0 is the hard-sphere limit.
struct HardSphereLimit {
  std::string quantity;  // the output quantity's name (viscosity, N1, N2, ...)
  LineFit fit;           // x = 1/k_n; intercept = Q_0
};

// Are the levels in the regime where the steady state is linear in the overlap?
enum class AsymptoticVerdict { undetermined, asymptotic, not_asymptotic };
struct AsymptoticCheck {
  AsymptoticVerdict verdict = AsymptoticVerdict::undetermined;
  std::string reason;
  // Overlaps must scale as 1/k_n: |d ln overlap/d ln k_n + 1| at most this.
  static constexpr double overlap_slope_tolerance = 0.2;
  // The viscosity's line in 1/k_n must fit its error bars: reduced χ² at most this.
  static constexpr double max_reduced_chi2 = 4;
};

struct StiffnessAnalysis {
  std::vector<StiffnessLevel> levels;  // as plan.levels
  int finished = 0;
  std::size_t reference = 0;  // the finished level nearest scale 1
  std::size_t largest_deviation_at = 0;
  double largest_deviation = 0;  // in standard errors
  bool errors_known = true;      // every finished level has an error bar
  double slope = StiffnessLevel::unknown, slope_error = StiffnessLevel::unknown;  // d ln η_r/d ln k_n, weighted
  double overlap_slope = StiffnessLevel::unknown;                                 // d ln overlap/d ln k_n
  StiffnessVerdict verdict = StiffnessVerdict::too_few_runs;
  std::vector<HardSphereLimit> limits;  // viscosity, viscosity_contact, N1, N2, contact numbers
  AsymptoticCheck asymptotic;
  const HardSphereLimit* limit(std::string_view quantity) const;
  bool independent() const { return verdict == StiffnessVerdict::independent; }
};

// The steady state of one run (skip_fraction dropped, block errors).
StiffnessLevel measure_stiffness_level(const RunRecord& r, double skip_fraction, int blocks);
// The numbers from the runs (runs[k] is plan.levels[k]).
StiffnessAnalysis analyse_stiffness(const StiffnessPlan& plan, const std::vector<StudyRun>& runs, double skip_fraction,
                                    int blocks);

// Weighted least squares of y = a + b x over the finite points. Weights 1/σ² where every σ is
// finite and positive, else unweighted (errors from the scatter, none through two points); the
// errors are scaled by √(χ²/dof) when that exceeds 1 (error bars that underestimate the scatter).
LineFit weighted_line(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& sigma);
// The slope of weighted_line: (b, standard error of b).
std::pair<double, double> weighted_slope(const std::vector<double>& x, const std::vector<double>& y,
                                         const std::vector<double>& sigma);

}  // namespace oobleck
