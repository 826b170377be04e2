// Exact events re-check the sliding contacts against the new velocities after each switch, for
// at most integrator.slip_passes passes (each re-solves the force balance). A re-check still
// switching at its last pass leaves a contact held against the sign of its root: it must be
// counted (stats unsettled_slips) and flag the run (`unsettled`), never pass silently.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <string>

#include "app/app_test_cases.hpp"
#include "oobleck/io/case_file.hpp"
#include "oobleck/run/simulation.hpp"
#include "oobleck/sweep/sweep.hpp"
#include "test_support.hpp"

using namespace oobleck;

namespace {

RunStatistics exact_window(int slip_passes) {
  const auto window = oobleck::testing::source_dir() / "tests" / "regression" / "data" / "n256_thickened_window.toml";
  Simulation run(load_case(window, {"integrator.events=\"exact\"",
                                    fmt::format("integrator.slip_passes={}", slip_passes), "run.strain=0.001"}),
                 oobleck::testing::in_memory());
  EXPECT_EQ(run.run(), 0);
  EXPECT_EQ(run.suspension().unsettled_slips(), run.record().stats.unsettled_slips);
  return run_statistics(run.record());
}

}  // namespace

TEST(PhysicsSlipSettle, a_recheck_cut_short_is_counted_and_flagged_and_the_default_passes_settle) {
  // One pass cannot confirm its own switches: every re-check that switched is unsettled.
  const RunStatistics one = exact_window(1);
  EXPECT_GT(one.stats.unsettled_slips, 0);
  EXPECT_NE(one.flags.find("unsettled"), std::string::npos) << one.flags;
  // Measured on this thickened n = 256 state: the default 8 passes always settle.
  const RunStatistics eight = exact_window(8);
  EXPECT_EQ(eight.stats.unsettled_slips, 0);
  EXPECT_EQ(eight.flags.find("unsettled"), std::string::npos) << eight.flags;
}
