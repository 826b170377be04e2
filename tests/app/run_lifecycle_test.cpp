// A run's life: interrupted by SIGINT (exit 130, readable file with a checkpoint at the step
// reached, restart finishes it with the rows an uninterrupted run gives, to a tolerance), and a solver failure (exit 3, rows kept, diagnosis).
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <thread>

#include "oobleck/io/run_record.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

namespace {

const char* kCase = R"(name = "lifecycle"
[system]
n = 64
phi = 0.5
seed = 4
[flow]
shear_rate = 0.5
[contact]
kn = 5000
[integrator]
method = "predictor-corrector"
dt = 2e-4
[run]
strain = 0.2
output_interval = 0.005
snapshot_interval = 0.05
checkpoint_interval = 0.02
)";

}  // namespace

TEST(RunLifecycle, sigint_exits_130_and_restart_repeats_the_uninterrupted_rows) {
  const fs::path dir = oobleck::testing::temp_dir("lifecycle_sigint");
  const fs::path case_file = dir / "case.toml";
  std::ofstream(case_file) << kCase;
  ASSERT_EQ(oobleck::testing::run_binary({"run", case_file.string(), "--out", (dir / "whole").string()}), 0);
  pid_t pid = 0;
  oobleck::testing::run_binary({"run", case_file.string(), "--out", (dir / "cut").string()}, false, &pid);
  // Wait until the first checkpoints are on disk, then interrupt.
  const fs::path cut = dir / "cut" / "run.h5";
  for (int k = 0; k < 400; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
    if (fs::exists(cut) && oobleck::read_run_file(cut).series.rows() > 8) break;
  }
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  const int code = WEXITSTATUS(status);
  if (code == 0) GTEST_SKIP() << "the run finished before the signal arrived";
  EXPECT_EQ(code, 130);
  const oobleck::RunRecord partial = oobleck::read_run_file(cut);
  EXPECT_EQ(partial.status, "interrupted");
  ASSERT_TRUE(partial.checkpoint.has_value());
  ASSERT_EQ(oobleck::testing::run_binary({"restart", cut.string()}), 0);
  const oobleck::RunRecord a = oobleck::read_run_file(dir / "whole" / "run.h5");
  const oobleck::RunRecord b = oobleck::read_run_file(cut);
  EXPECT_EQ(b.status, "finished");
  ASSERT_EQ(a.series.rows(), b.series.rows());
  EXPECT_EQ(a.series.column("strain"), b.series.column("strain"));
  // The checkpoint is at the step the signal reached (the uninterrupted run did not re-initialize
  // there): the rows after it agree to a tolerance, not bit for bit (docs/reliability.md).
  EXPECT_GE(partial.checkpoint->strain, partial.series.column("strain").back());
  // η_r to 1e-2 (the stick/slip transient of a step-through restart; tests/app/preemption_test.cpp).
  for (std::size_t k = 0; k < a.series.rows(); ++k)
    EXPECT_NEAR(a.series.column("viscosity")[k], b.series.column("viscosity")[k],
                1e-2 * std::abs(a.series.column("viscosity")[k]))
        << "row " << k;
}

TEST(RunLifecycle, solver_failure_exits_3_keeping_rows_checkpoint_and_a_diagnosis) {
  const fs::path dir = oobleck::testing::temp_dir("lifecycle_failure");
  const fs::path case_file = dir / "case.toml";
  // Springs far too soft for the rate: overlaps pass the limit (half the mean radius).
  std::string text = kCase;
  text.replace(text.find("kn = 5000"), 9, "kn = 0.5");
  text.replace(text.find("shear_rate = 0.5"), 16, "shear_rate = 50");
  text.replace(text.find("strain = 0.2"), 12, "strain = 3.0");
  std::ofstream(case_file) << text;
  EXPECT_EQ(oobleck::testing::run_binary({"run", case_file.string(), "--out", (dir / "out").string()}), 3);
  const oobleck::RunRecord r = oobleck::read_run_file(dir / "out" / "run.h5");
  EXPECT_EQ(r.status, "failed");
  EXPECT_NE(r.diagnosis.find("overlap"), std::string::npos) << r.diagnosis;
  EXPECT_NE(r.diagnosis.find("strain"), std::string::npos) << r.diagnosis;
  EXPECT_GT(r.series.rows(), 1u);
  EXPECT_TRUE(r.checkpoint.has_value());
}
