// Failures that escaped as an uncaught exception (issue 11): a RecoverableFailure thrown where no
// smaller step can cure it (an observer's evaluation, the first state of a run) ended in
// std::terminate (SIGABRT, exit 134). Now a solver failure (exit 3, status `failed`, a
// diagnosis) or bad input (exit 2).
#include <gtest/gtest.h>

#include <exception>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "app_test_cases.hpp"
#include "oobleck/io/run_record.hpp"
#include "oobleck/problem/ode_problem.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using oobleck::testing::run_binary;

static_assert(std::is_base_of_v<std::runtime_error, oobleck::RecoverableFailure>,
              "a RecoverableFailure that escapes is reported like every other error");

TEST(UncaughtFailures, a_recoverable_failure_is_caught_as_a_std_exception_with_its_message) {
  try {
    throw oobleck::RecoverableFailure{"non-finite velocities"};
  } catch (const std::exception& e) {
    EXPECT_STREQ(e.what(), "non-finite velocities");
  }
}

// Found on main: shear_rate = 5e-324 gave non-finite velocities in the first evaluation, which
// escaped every catch (SIGABRT) under each integrator.
TEST(UncaughtFailures, a_vanishing_shear_rate_is_an_exit_code_not_an_abort_under_every_integrator) {
  const fs::path dir = oobleck::testing::temp_dir("uncaught_rate");
  const fs::path file = oobleck::testing::write_smooth_case(dir);
  for (const std::string method : {"bdf", "bdf-dae", "euler", "predictor-corrector", "backward-euler"}) {
    SCOPED_TRACE(method);
    const fs::path out = dir / ("out-" + method);
    std::vector<std::string> args = {"run", file.string(), "--quiet", "--force", "--out", out.string(), "--set",
                                     "flow.shear_rate=5e-324", "--set", "integrator.method=" + method};
    if (!method.starts_with("bdf")) args.insert(args.end(), {"--set", "integrator.dt=1e-3"});
    const int code = run_binary(args);
    // 2 if the case file bounds the rate from below (the case-file keys' domain), else a solver
    // failure recorded in the run file; never a signal (-1).
    ASSERT_TRUE(code == 2 || code == 3) << "exit " << code;
    // The DAE forms fail at their consistent initial velocities, before anything is written.
    if (code == 3 && fs::exists(out / "run.h5")) {
      const oobleck::RunRecord record = oobleck::read_run_file(out / "run.h5");
      EXPECT_EQ(record.status, "failed");
      EXPECT_FALSE(record.diagnosis.empty());
    }
    const int evaluated = run_binary({"evaluate", file.string(), "--set", "flow.shear_rate=5e-324"});
    EXPECT_TRUE(evaluated == 2 || evaluated == 3) << "evaluate: exit " << evaluated;
  }
}

// Found on main: coincident particles and a radius of 1e-300 in a .dat died of SIGABRT.
TEST(UncaughtFailures, coincident_particles_or_a_vanishing_radius_in_a_configuration_are_exit_2) {
  const fs::path dir = oobleck::testing::temp_dir("uncaught_configuration");
  const fs::path file = oobleck::testing::write_smooth_case(dir);
  using oobleck::testing::write_lfdem_configuration;
  write_lfdem_configuration(dir / "same.dat", {{2, 4, 3, 1}, {2, 4, 3, 1}, {6, 6, 6, 1}}, 8.0);
  write_lfdem_configuration(dir / "tiny.dat", {{2, 4, 3, 1}, {4, 4, 4, 1e-300}, {6, 6, 6, 1}}, 8.0);
  for (const char* dat : {"same.dat", "tiny.dat"}) {
    SCOPED_TRACE(dat);
    const std::string set = "system.configuration=" + (dir / dat).string();
    EXPECT_EQ(run_binary({"run", file.string(), "--quiet", "--force", "--out", (dir / "out").string(), "--set", set}), 2);
    EXPECT_EQ(run_binary({"evaluate", file.string(), "--set", set}), 2);
  }
}
