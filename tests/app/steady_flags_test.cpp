// The steadiness and overlap checks of a run: η_r's drift between the halves of the averaged
// window in combined standard errors (flagged above 3σ) and a max overlap above 5 % of the mean
// radius, in run_statistics, sweep.csv and `oobleck info`; and exact events' unsettled re-checks
// (stats unsettled_slips > 0), there and in analysis/oobleck_analysis.py.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "app/app_test_cases.hpp"
#include "oobleck/sweep/sweep.hpp"
#include "test_support.hpp"

using namespace oobleck;
namespace fs = std::filesystem;

namespace {

// The run file's series with η_r and the max overlap replaced (row k: eta(k), overlap).
void rewrite_series(const fs::path& file, double (*eta)(std::size_t), double overlap) {
  RunRecord r = read_run_file(file);
  TimeSeries series;
  for (const std::string& name : r.series.names())
    series.add_column(name, r.series.units(name), r.series.description(name));
  for (std::size_t k = 0; k < r.series.rows(); ++k) {
    std::map<std::string, double> row;
    for (const std::string& name : r.series.names()) row[name] = r.series.stored_column(name)[k];
    row["viscosity"] = eta(k);
    row["max_overlap"] = overlap;
    series.append(row);
  }
  r.series = series;
  write_run_file(file, r);
}

std::vector<double> strains(std::size_t n) {
  std::vector<double> s;
  for (std::size_t k = 0; k < n; ++k) s.push_back(0.01 * static_cast<double>(k));
  return s;
}

}  // namespace

TEST(SteadyFlags, drift_in_combined_standard_errors_separates_a_ramp_from_a_fluctuation) {
  std::vector<double> steady, ramp;
  for (std::size_t k = 0; k < 200; ++k) {
    const double wiggle = std::sin(1.7 * static_cast<double>(k)) + 0.5 * std::cos(0.9 * static_cast<double>(k));
    steady.push_back(10 + wiggle);
    ramp.push_back(10 + wiggle + 0.05 * static_cast<double>(k));
  }
  EXPECT_LT(drift_sigmas(steady, strains(200)), kDriftFlagSigmas);
  EXPECT_GT(drift_sigmas(ramp, strains(200)), kDriftFlagSigmas);  // 6.3σ: the ramp widens each half's errors too
  EXPECT_TRUE(std::isnan(drift_sigmas({1, 2, 3}, strains(3))));   // too few rows in the window
  // Only the window counts: a ramp in the skipped first half does not.
  std::vector<double> settled = steady;
  for (std::size_t k = 0; k < 100; ++k) settled[k] += 0.1 * static_cast<double>(100 - k);
  EXPECT_DOUBLE_EQ(drift_sigmas(settled, strains(200)), drift_sigmas(steady, strains(200)));
}

TEST(SteadyFlags, a_drifting_overlapping_run_is_flagged_in_sweep_csv_and_info) {
  const fs::path dir = oobleck::testing::temp_dir("steady_flags");
  const fs::path run = dir / "out" / "run";
  ASSERT_EQ(oobleck::testing::run_binary({"run", oobleck::testing::write_smooth_case(dir).string(), "--set",
                                          "run.strain=0.2", "--out", run.string(), "--quiet"}),
            0);
  rewrite_series(
      run / "run.h5", [](std::size_t k) { return 10 + static_cast<double>(k); }, 0.08);
  const CsvTable t = sweep_table({RunPoint{"run", {}, {}}}, dir / "out");
  EXPECT_EQ(t.cell(0, "flags"), "drift;overlap");
  EXPECT_GT(std::stod(t.cell(0, "viscosity_drift_sigmas")), kDriftFlagSigmas);

  const std::string out = (dir / "info.txt").string();
  ASSERT_EQ(std::system((std::string(OOBLECK_BINARY) + " info " + (run / "run.h5").string() + " > " + out).c_str()), 0);
  const std::string said = oobleck::testing::read_text(out);
  EXPECT_NE(said.find("DRIFTING: above 3 sigma"), std::string::npos) << said;
  EXPECT_NE(said.find("max overlap 8.00% of the mean radius (FLAGGED: above 5%)"), std::string::npos) << said;
  ASSERT_EQ(
      std::system((std::string(OOBLECK_BINARY) + " info --json " + (run / "run.h5").string() + " > " + out).c_str()),
      0);
  EXPECT_EQ(nlohmann::json::parse(oobleck::testing::read_text(out)).at("checks").at("flags"), "drift;overlap");

  // Steady and small: no flags.
  rewrite_series(
      run / "run.h5", [](std::size_t k) { return 10 + std::sin(1.7 * static_cast<double>(k)); }, 0.01);
  const CsvTable calm = sweep_table({RunPoint{"run", {}, {}}}, dir / "out");
  EXPECT_EQ(calm.cell(0, "flags"), "");
  EXPECT_LT(std::stod(calm.cell(0, "viscosity_drift_sigmas")), kDriftFlagSigmas);

  // Steady, but exact events left sliding re-checks unsettled: flagged everywhere, Python too.
  RunRecord r = read_run_file(run / "run.h5");
  r.stats.unsettled_slips = 3;
  write_run_file(run / "run.h5", r);
  EXPECT_EQ(sweep_table({RunPoint{"run", {}, {}}}, dir / "out").cell(0, "flags"), "unsettled");
  ASSERT_EQ(std::system((std::string(OOBLECK_BINARY) + " info " + (run / "run.h5").string() + " > " + out).c_str()), 0);
  EXPECT_NE(oobleck::testing::read_text(out).find("UNSETTLED: 3 sliding-contact re-checks"), std::string::npos)
      << oobleck::testing::read_text(out);
  ASSERT_EQ(
      std::system((std::string(OOBLECK_BINARY) + " info --json " + (run / "run.h5").string() + " > " + out).c_str()),
      0);
  EXPECT_EQ(nlohmann::json::parse(oobleck::testing::read_text(out)).at("checks").at("flags"), "unsettled");
  const std::string python = "cd " + (oobleck::testing::source_dir() / "analysis").string() +
                             " && /usr/bin/python3 -c 'import sys, oobleck_analysis as oa; "
                             "sys.exit(oa.run_row(oa.open_run(sys.argv[1]))[\"flags\"] != \"unsettled\")' " +
                             (run / "run.h5").string();
  EXPECT_EQ(std::system(python.c_str()), 0) << python;
}
