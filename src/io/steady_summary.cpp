// Steady statistics (io/steady_summary.hpp) and run.h5's /summary group (summary_group.hpp).
#include "oobleck/io/steady_summary.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "oobleck/io/output_quantities.hpp"
#include "oobleck/io/run_record.hpp"
#include "summary_group.hpp"

namespace oobleck {

namespace {
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// The rows steady_mean averages: finite values at finite strains past the first skip_fraction
// of the strain range (first row to last), with their strains.
struct AveragedWindow {
  std::vector<double> values, strains;
  double from = nan;  // the window's first strain (absolute)
};
// Where the window starts: skip_fraction of the way from the first finite strain of the first
// `rows` to the last; NaN (and hi NaN) when there is none.
double window_from(const std::vector<double>& strain, std::size_t rows, double skip_fraction, double& hi) {
  double lo = INFINITY;
  hi = -INFINITY;
  for (std::size_t k = 0; k < rows; ++k)
    if (std::isfinite(strain[k])) lo = std::min(lo, strain[k]), hi = std::max(hi, strain[k]);
  return lo <= hi ? lo + skip_fraction * (hi - lo) : nan;
}

AveragedWindow averaged_window(const std::vector<double>& values, const std::vector<double>& strain,
                               double skip_fraction) {
  AveragedWindow w;
  const std::size_t m = std::min(values.size(), strain.size());
  double hi = nan;
  w.from = window_from(strain, m, skip_fraction, hi);
  if (std::isnan(w.from)) return w;
  const double slack = 1e-12 * std::max(1.0, std::abs(hi));
  for (std::size_t k = 0; k < m; ++k)
    if (std::isfinite(strain[k]) && strain[k] >= w.from - slack && std::isfinite(values[k]))
      w.values.push_back(values[k]), w.strains.push_back(strain[k]);
  return w;
}

double mean_of(std::vector<double>::const_iterator from, std::size_t count) {
  return std::accumulate(from, from + static_cast<std::ptrdiff_t>(count), 0.0) / static_cast<double>(count);
}
}  // namespace

SteadyMean steady_mean(const std::vector<double>& values, const std::vector<double>& strain, double skip_fraction,
                       int blocks) {
  SteadyMean out;
  const std::vector<double> v = averaged_window(values, strain, skip_fraction).values;
  out.samples = v.size();
  if (v.empty()) return out;
  out.mean = mean_of(v.begin(), v.size());
  if (v.size() == 1) return out;
  const std::size_t nb = std::max<std::size_t>(2, std::min<std::size_t>(static_cast<std::size_t>(std::max(blocks, 1)), v.size()));
  // The first (size % nb) blocks get one more row: every row counts, block lengths differ by one at most.
  const std::size_t base = v.size() / nb, extra = v.size() % nb;
  std::vector<double> means;
  for (std::size_t b = 0, at = 0; b < nb; ++b) {
    const std::size_t len = base + (b < extra ? 1 : 0);
    means.push_back(mean_of(v.begin() + static_cast<std::ptrdiff_t>(at), len));
    at += len;
  }
  const double mm = mean_of(means.begin(), nb);
  double ss = 0;
  for (double x : means) ss += (x - mm) * (x - mm);
  out.error = std::sqrt(ss / static_cast<double>(nb - 1)) / std::sqrt(static_cast<double>(nb));
  return out;
}

double drift_sigmas(const std::vector<double>& values, const std::vector<double>& strain, double skip_fraction,
                    int blocks) {
  const AveragedWindow w = averaged_window(values, strain, skip_fraction);  // the window steady_mean averages
  const std::vector<double>&v = w.values, &s = w.strains;
  if (v.size() < 4) return nan;
  const auto half = static_cast<std::ptrdiff_t>(v.size() / 2);
  const std::vector<double> v1(v.begin(), v.begin() + half), s1(s.begin(), s.begin() + half);
  const std::vector<double> v2(v.begin() + half, v.end()), s2(s.begin() + half, s.end());
  const SteadyMean a = steady_mean(v1, s1, 0.0, blocks), b = steady_mean(v2, s2, 0.0, blocks);
  const double combined = std::sqrt(a.error * a.error + b.error * b.error);
  return combined > 0 ? std::abs(b.mean - a.mean) / combined : nan;
}

const QuantitySummary* SteadySummary::find(const std::string& name) const {
  for (const QuantitySummary& q : quantities)
    if (q.name == name) return &q;
  return nullptr;
}

namespace {
std::string steady_flags(const SteadySummary& s, const IntegratorStats& stats) {
  std::vector<std::string> flags;
  const QuantitySummary* eta = s.find(QuantityName("viscosity").str());
  if (eta && eta->drift_sigmas > kDriftFlagSigmas) flags.emplace_back("drift");
  if (s.max_overlap_peak > kOverlapFlagFraction) flags.emplace_back("overlap");
  if (stats.unsettled_slips > 0) flags.emplace_back("unsettled");
  std::string joined;
  for (const auto& f : flags) joined += (joined.empty() ? "" : ";") + f;
  return joined;
}
}  // namespace

SteadySummary steady_summary(const TimeSeries& series, const IntegratorStats& stats, SteadyWindow window) {
  SteadySummary s;
  s.window = window;
  if (series.rows() == 0 || !series.has("strain")) return s;
  const auto& strain = series.column("strain");
  for (const std::string& name : series.names()) {
    const OutputQuantity* q = find_quantity(name);
    if (!q || !q->reported_in(QuantityReport::observable)) continue;
    const auto& v = series.stored_column(name);
    s.quantities.push_back({name, steady_mean(v, strain, window.skip_fraction, window.blocks),
                            drift_sigmas(v, strain, window.skip_fraction, window.blocks)});
  }
  double hi = nan;
  s.from_strain = window_from(strain, strain.size(), window.skip_fraction, hi);
  if (series.has("max_overlap")) {
    const auto overlaps = averaged_window(series.column("max_overlap"), strain, window.skip_fraction).values;
    if (!overlaps.empty()) s.max_overlap_peak = *std::max_element(overlaps.begin(), overlaps.end());
  }
  s.flags = steady_flags(s, stats);
  return s;
}

// --- run.h5 /summary ----------------------------------------------------------------------------

void write_summary(hdf5::Group& g, const SteadySummary& s) {
  g.write_attribute("skip_fraction", s.window.skip_fraction);
  g.write_attribute("blocks", static_cast<std::int64_t>(s.window.blocks));
  g.write_attribute("from_strain", s.from_strain);
  g.write_attribute("max_overlap_peak", s.max_overlap_peak);
  g.write_attribute("flags", s.flags);
  std::string names;
  std::vector<double> mean, error, drift;
  std::vector<std::int64_t> samples;
  for (const QuantitySummary& q : s.quantities) {
    names += (names.empty() ? "" : ",") + q.name;
    mean.push_back(q.steady.mean), error.push_back(q.steady.error), drift.push_back(q.drift_sigmas);
    samples.push_back(static_cast<std::int64_t>(q.steady.samples));
  }
  g.write_attribute("columns", names);
  g.write("mean", mean);
  g.write("error", error);
  g.write("samples", samples);
  g.write("drift_sigmas", drift);
}

namespace {
[[noreturn]] void corrupt_summary(const hdf5::Group& g, const std::string& what) {
  throw hdf5::Error(g.file_path(), g.path(), what);
}

std::vector<double> summary_column(const hdf5::Group& g, const char* name, std::size_t count) {
  std::vector<double> v = g.read_doubles(name);
  if (v.size() != count)
    corrupt_summary(g, fmt::format("'{}' has {} entries, the 'columns' attribute lists {}", name, v.size(), count));
  return v;
}
}  // namespace

SteadySummary read_summary(const hdf5::Group& g) {
  SteadySummary s;
  s.window.skip_fraction = g.read_attribute_double("skip_fraction");
  const std::int64_t blocks = g.read_attribute_int64("blocks");
  if (!(s.window.skip_fraction >= 0 && s.window.skip_fraction < 1) || blocks < 2 || blocks > (1 << 30))
    corrupt_summary(g, fmt::format("window skip_fraction {} with {} blocks is not one oobleck writes",
                                   s.window.skip_fraction, blocks));
  s.window.blocks = static_cast<int>(blocks);
  s.from_strain = g.read_attribute_double("from_strain");
  s.max_overlap_peak = g.read_attribute_double("max_overlap_peak");
  s.flags = g.read_attribute_string("flags");
  std::vector<std::string> names;
  std::stringstream listed(g.read_attribute_string("columns"));
  for (std::string name; std::getline(listed, name, ',');) names.push_back(name);
  const auto mean = summary_column(g, "mean", names.size()), error = summary_column(g, "error", names.size());
  const auto samples = summary_column(g, "samples", names.size());
  const auto drift = summary_column(g, "drift_sigmas", names.size());
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (!(samples[k] >= 0 && samples[k] <= 9e15))  // a count of rows: a cast of 1e300 is undefined
      corrupt_summary(g, fmt::format("'samples' entry {} is {} (accepted: a row count, 0 to 9e15)", k, samples[k]));
    s.quantities.push_back({names[k], {mean[k], error[k], static_cast<std::size_t>(samples[k])}, drift[k]});
  }
  return s;
}

}  // namespace oobleck
