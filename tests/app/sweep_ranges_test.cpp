// Sweep values whose ranges did not mean anything: --skip-fraction and --blocks (NaN, negative or 0
// gave empty or transient-contaminated means), a grid generator's count (1e9 allocated gigabytes
// before failing) and [slurm] time (a long one overflowed: "error: stol", exit 3, no file:line).
// Each is now exit 2 naming the option or file:line and the accepted range.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>

#include "app/app_test_cases.hpp"
#include "bounded_outcome.hpp"
#include "oobleck/study/runs.hpp"
#include "oobleck/sweep/sweep.hpp"
#include "oobleck/util/errors.hpp"
#include "test_support.hpp"

using namespace oobleck;
namespace fs = std::filesystem;

namespace {

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

fs::path write_grid(const fs::path& dir, const std::string& grid, const std::string& extra = "") {
  oobleck::testing::write_smooth_case(dir);
  std::ofstream(dir / "grid.toml") << "base = \"smooth.toml\"\n[grid]\n" << grid << extra;
  return dir / "grid.toml";
}

std::string sweep_error(const fs::path& grid, double skip_fraction, int blocks) {
  SweepCommand c;
  c.grid_file = grid;
  c.out_root = grid.parent_path() / "out";
  c.dry_run = true;
  c.progress = false;
  c.skip_fraction = skip_fraction;
  c.blocks = blocks;
  return oobleck::testing::bounded_outcome([&] { command_sweep(c); });
}

}  // namespace

TEST(SweepRanges, skip_fraction_outside_0_to_1_and_fewer_than_2_blocks_are_exit_2_with_the_range) {
  const fs::path dir = oobleck::testing::temp_dir("sweep_ranges_statistics");
  const fs::path grid = write_grid(dir, "\"flow.shear_rate\" = [1]\n");
  for (const double bad : {std::numeric_limits<double>::quiet_NaN(), -0.1, 1.0, 2.5}) {
    const std::string e = sweep_error(grid, bad, 8);
    EXPECT_TRUE(contains(e, "input error: --skip-fraction = ") && contains(e, "(accepted: 0 <= fraction < 1")) << e;
  }
  for (const int bad : {-3, 0, 1}) {
    const std::string e = sweep_error(grid, 0.5, bad);
    EXPECT_TRUE(contains(e, "input error: --blocks = " + std::to_string(bad) +
                                " is out of range (accepted: a whole "
                                "number 2 to 1000000"))
        << e;
  }
  EXPECT_EQ(sweep_error(grid, 0, 2), "read");  // the edges that mean something
  EXPECT_EQ(sweep_error(grid, 0.99, 1000000), "read");
  EXPECT_EQ(oobleck::testing::run_binary({"sweep", grid.string(), "--dry-run", "--skip-fraction", "nan"}), 2);
  // Every study takes the same options and checks them first.
  StudyOptions o;
  o.case_file = dir / "smooth.toml";
  o.out_dir = dir / "study";
  o.blocks = 1;
  const std::string study = oobleck::testing::bounded_outcome([&] { prepare_study(o, "convergence"); });
  EXPECT_TRUE(contains(study, "input error: --blocks = 1 is out of range")) << study;
  EXPECT_FALSE(fs::exists(dir / "study"));
}

TEST(SweepRanges, a_generator_count_is_bounded_before_anything_is_allocated) {
  const fs::path dir = oobleck::testing::temp_dir("sweep_ranges_count");
  const auto load = [&](const std::string& axis) {
    return oobleck::testing::bounded_outcome([&] { load_grid(write_grid(dir, axis)); });
  };
  const std::string count = load("\"flow.shear_rate\" = { from = 1, to = 2, count = 1e9 }\n");
  EXPECT_TRUE(contains(count,
                       "grid.toml:3: flow.shear_rate.count = 1000000000 is out of range (accepted: a whole "
                       "number 1 to 10000)"))
      << count;
  const std::string decades = load("\"flow.shear_rate\" = { from = 1e-100, to = 1e100, per_decade = 1e7 }\n");
  EXPECT_TRUE(
      contains(decades,
               "grid.toml:3: flow.shear_rate: per_decade = 10000000 from 1e-100 to 1e+100 gives 2000000001 values") &&
      contains(decades, "(accepted: at most 10000 per axis)"))
      << decades;
  EXPECT_EQ(load("\"flow.shear_rate\" = { from = 1, to = 2, count = 10000, digits = 17 }\n"), "read");
}

TEST(SweepRanges, a_slurm_time_too_long_for_its_fields_or_a_year_is_exit_2_at_file_line) {
  const fs::path dir = oobleck::testing::temp_dir("sweep_ranges_time");
  for (const std::string time : {"99999999999999999999", "1000000000:0:0", "366-0", "525601"}) {
    const std::string e = oobleck::testing::bounded_outcome(
        [&] { load_grid(write_grid(dir, "\"flow.shear_rate\" = [1]\n", "[slurm]\ntime = \"" + time + "\"\n")); });
    EXPECT_TRUE(contains(e, "grid.toml:5: [slurm] time = \"" + time +
                                "\" is out of range (accepted: an sbatch time "
                                "limit") &&
                contains(e, "of at most 365 days)"))
        << time << ": " << e;
  }
  EXPECT_EQ(oobleck::testing::bounded_outcome(
                [&] { load_grid(write_grid(dir, "\"flow.shear_rate\" = [1]\n", "[slurm]\ntime = \"365-0\"\n")); }),
            "read");
  // The option the same way, before the signal check did its arithmetic on it.
  SweepCommand c;
  c.grid_file = write_grid(dir, "\"flow.shear_rate\" = [1]\n");
  c.out_root = dir / "out";
  c.slurm = true;
  c.progress = false;
  c.slurm_settings = {{"time", "99999999999999999999"}};
  const std::string option = oobleck::testing::bounded_outcome([&] { command_sweep(c); });
  EXPECT_TRUE(contains(option, "input error: --time = \"99999999999999999999\" is out of range")) << option;
}
