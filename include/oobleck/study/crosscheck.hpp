// The crosscheck study in typed steps: the plan (one case, two integrators) and the analysis of
// the two records (trajectory divergence and its exponential growth, steady means compared in
// combined standard errors, the verdict). Not the run step (study/runs.hpp) nor the files
// and prose (src/study/crosscheck_output.cpp).
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "oobleck/study/runs.hpp"
#include "oobleck/study/study.hpp"
#include "oobleck/sweep/sweep.hpp"

namespace oobleck {

struct CrosscheckPlan {
  std::string reference, against;  // the methods
  double window = 0;               // strain window
  double agreement_sigmas = 2;
  std::vector<RunPoint> runs;  // [0] the reference method's, [1] the other's
};

// Throws InputError for an unknown method or too few snapshots (before any folder is made).
void check_crosscheck_study(const CrosscheckStudy& s);
// Both runs over the window with s.snapshots snapshots and output rows that land on them.
CrosscheckPlan plan_crosscheck(const CrosscheckStudy& s, const StudyContext& c);

// One row of the reference's series, with the other run's value and the divergence at snapshots.
struct CrosscheckRow {
  static constexpr double unknown = std::numeric_limits<double>::quiet_NaN();
  double strain = unknown;  // since the run's start
  double eta_reference = unknown, eta_against = unknown, eta_relative_difference = unknown;
  double divergence_rms = unknown, divergence_max = unknown;  // at snapshots only (a1)
};

// log(RMS distance) = intercept + growth_rate γ over the growth phase.
struct DivergenceFit {
  double growth_rate = CrosscheckRow::unknown, intercept = CrosscheckRow::unknown;
  std::size_t points = 0;
  double from_strain = CrosscheckRow::unknown, to_strain = CrosscheckRow::unknown;
  double e_folding_strain() const { return growth_rate > 0 ? 1 / growth_rate : CrosscheckRow::unknown; }
};

// The growth phase of (strain, RMS distance) samples: from the first distance above round-off
// until the distance first passes 1 % of its largest value (or 0.1 a1); fewer than three points
// there: every point below 0.1 a1. No rate from fewer than three points.
DivergenceFit fit_divergence(const std::vector<std::pair<double, double>>& samples);

// One steady mean of both runs.
struct SteadyComparison {
  std::string quantity, label;  // time-series column, name in prose
  SteadyMean reference, against;
  double difference = CrosscheckRow::unknown,
         sigmas = CrosscheckRow::unknown;  // against − reference; |difference| / combined error
  bool agree = false;                      // sigmas ≤ the plan's threshold
  bool in_verdict = false;                 // η_r, N1 and Z decide the verdict
};

enum class CrosscheckVerdict { not_compared, no_error_bars, agree, disagree };

struct CrosscheckAnalysis {
  std::string reference_status = "missing", against_status = "missing";
  std::optional<IntegratorStats> reference_stats, against_stats;
  std::vector<CrosscheckRow> rows;  // empty unless both runs finished
  DivergenceFit divergence;
  double final_divergence = CrosscheckRow::unknown, max_eta_difference = 0;
  std::vector<SteadyComparison> statistics;
  CrosscheckVerdict verdict = CrosscheckVerdict::not_compared;
  double worst_sigmas = 0;  // the largest deviation among the quantities in the verdict
  std::string worst_label;
  bool compared() const { return verdict != CrosscheckVerdict::not_compared; }
  const SteadyComparison* statistic(const std::string& quantity) const;
};

// The numbers from the two runs (runs[0] the reference's).
CrosscheckAnalysis analyse_crosscheck(const CrosscheckPlan& plan, const std::vector<StudyRun>& runs,
                                      double skip_fraction, int blocks);

}  // namespace oobleck
