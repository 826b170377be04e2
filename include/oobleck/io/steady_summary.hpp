// Steady statistics of a run's time series: the mean past a transient, its block-average error
// and the drift between the window's halves, per quantity; the one implementation of them.
// Not their readers: sweep.csv (app/sweep.hpp), `info`, and analysis/ (from run.h5's /summary).
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "oobleck/integrators/integrator_stats.hpp"

namespace oobleck {

class TimeSeries;

struct SteadyMean {
  double mean = std::numeric_limits<double>::quiet_NaN();
  double error = std::numeric_limits<double>::quiet_NaN();  // standard error from block means
  std::size_t samples = 0;                                  // rows averaged
};

// The first skip_fraction of the strain range (first row to last) is dropped, non-finite values
// are removed, the rest is cut into min(blocks, rows) (at least 2) contiguous blocks, the first
// (rows % blocks) one row longer, and the error is std(block means, ddof = 1)/sqrt(blocks).
// One value: error NaN; none: both NaN.
SteadyMean steady_mean(const std::vector<double>& values, const std::vector<double>& strain,
                       double skip_fraction = 0.5, int blocks = 8);

// Drift over the averaged window (the rows steady_mean keeps): the difference of the means of
// its first and second halves (by rows) in their combined standard errors,
// |m2 - m1| / sqrt(e1² + e2²), each half's error from `blocks` block means as in steady_mean.
// NaN with fewer than 4 rows in the window or a zero combined error.
double drift_sigmas(const std::vector<double>& values, const std::vector<double>& strain, double skip_fraction = 0.5,
                    int blocks = 8);
constexpr double kDriftFlagSigmas = 3;         // above: the window is not steady ("drift")
constexpr double kOverlapFlagFraction = 0.05;  // max overlap above this fraction of the mean radius ("overlap")

// How a summary is taken: what `run` writes unless `oobleck summarize` chose another.
struct SteadyWindow {
  double skip_fraction = 0.5;
  int blocks = 8;
  bool operator==(const SteadyWindow&) const = default;
};

struct QuantitySummary {
  std::string name;  // the time-series column
  SteadyMean steady;
  double drift_sigmas = std::numeric_limits<double>::quiet_NaN();
};

// Every averaged quantity (report observable or summary) of a series, in its column order, with
// the checks `info` and sweep.csv print: written to run.h5 /summary, read there by analysis/.
struct SteadySummary {
  SteadyWindow window;
  double from_strain = std::numeric_limits<double>::quiet_NaN();  // where the window starts (absolute)
  double max_overlap_peak = std::numeric_limits<double>::quiet_NaN();  // over the window
  // "drift" (of η_r), "overlap" (both over the window), "unsettled" (exact events:
  // stats.unsettled_slips > 0 over the whole run), joined by ';', or ""
  std::string flags;
  std::vector<QuantitySummary> quantities;
  const QuantitySummary* find(const std::string& name) const;
};
SteadySummary steady_summary(const TimeSeries& series, const IntegratorStats& stats, SteadyWindow window = {});

}  // namespace oobleck
