// run.h5's /summary: every save writes the steady summary of the series it holds, the reader
// gives it back as written, and a file from before it still reads (summary absent).
#include <gtest/gtest.h>

#include <hdf5.h>

#include <cmath>

#include "app/app_test_cases.hpp"
#include "oobleck/io/hdf5.hpp"
#include "oobleck/io/run_record.hpp"
#include "test_support.hpp"

using namespace oobleck;
namespace fs = std::filesystem;

namespace {

void expect_same_number(double a, double b, const std::string& what) {
  if (std::isnan(a)) EXPECT_TRUE(std::isnan(b)) << what;
  else EXPECT_EQ(a, b) << what;  // bit for bit: the number analysis/ prints is sweep.csv's
}

fs::path short_run(const std::string& name) {
  const fs::path dir = oobleck::testing::temp_dir(name);
  const fs::path run = dir / "run";
  EXPECT_EQ(oobleck::testing::run_binary({"run", oobleck::testing::write_smooth_case(dir).string(), "--set",
                                          "run.strain=0.2", "--out", run.string(), "--quiet"}),
            0);
  return run / "run.h5";
}

}  // namespace

TEST(SteadySummaryGroup, reads_back_the_summary_of_the_stored_series_over_its_window) {
  const fs::path file = short_run("summary_group");
  RunRecord r = read_run_file(file);
  ASSERT_TRUE(r.summary);
  const SteadySummary expected = steady_summary(r.series, r.stats);
  EXPECT_EQ(r.summary->window, SteadyWindow{});
  ASSERT_EQ(r.summary->quantities.size(), expected.quantities.size());
  ASSERT_NE(r.summary->find("viscosity"), nullptr);
  for (std::size_t k = 0; k < expected.quantities.size(); ++k) {
    const QuantitySummary &got = r.summary->quantities[k], &want = expected.quantities[k];
    EXPECT_EQ(got.name, want.name);
    expect_same_number(got.steady.mean, want.steady.mean, want.name);
    expect_same_number(got.steady.error, want.steady.error, want.name);
    expect_same_number(got.drift_sigmas, want.drift_sigmas, want.name);
    EXPECT_EQ(got.steady.samples, want.steady.samples) << want.name;
  }
  expect_same_number(r.summary->from_strain, expected.from_strain, "from_strain");
  expect_same_number(r.summary->max_overlap_peak, expected.max_overlap_peak, "max_overlap_peak");
  EXPECT_EQ(r.summary->flags, expected.flags);

  // Another window is kept by the file (what `oobleck summarize` sets, and a resumed run keeps).
  r.summary_window = {0.25, 4};
  write_run_file(file, r);
  const RunRecord again = read_run_file(file);
  ASSERT_TRUE(again.summary);
  EXPECT_EQ(again.summary_window, (SteadyWindow{0.25, 4}));
  expect_same_number(again.summary->find("viscosity")->steady.mean,
                     steady_mean(r.series.column("viscosity"), r.series.column("strain"), 0.25, 4).mean, "viscosity");
}

TEST(SteadySummaryGroup, a_file_from_before_the_summary_still_reads) {
  const fs::path file = short_run("summary_group_old");
  {
    hdf5::File f = hdf5::File::open_read_write(file);
    ASSERT_GE(H5Ldelete(f.id(), "summary", H5P_DEFAULT), 0);  // as a file from before /summary
  }
  const RunRecord r = read_run_file(file);
  EXPECT_FALSE(r.summary);
  EXPECT_EQ(r.summary_window, SteadyWindow{});
  EXPECT_GT(r.series.rows(), 0u);
}
