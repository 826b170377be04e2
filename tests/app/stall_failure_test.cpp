// A stalled run through the binary: `oobleck run` with integrator.max_steps reached or the
// step floor tripped exits 3 with status "failed", the stall diagnosis and the checkpoint kept.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <string>
#include <vector>

#include "oobleck/io/run_record.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

namespace {

const char* kCase = R"(name = "stall"
[system]
n = 64
phi = 0.5
seed = 3
[flow]
shear_rate = 1
[contact]
kn = 5000
[run]
strain = 0.05
output_interval = 0.01
checkpoint_interval = 0.02
)";

// Runs kCase with --set overrides in a fresh directory: the exit code and the run file.
std::pair<int, oobleck::RunRecord> run_case(const std::string& name, const std::vector<std::string>& sets) {
  const fs::path dir = oobleck::testing::temp_dir(name);
  std::ofstream(dir / "case.toml") << kCase;
  std::vector<std::string> args{"run", (dir / "case.toml").string(), "--out", (dir / "out").string()};
  for (const auto& s : sets) args.insert(args.end(), {"--set", s});
  const int code = oobleck::testing::run_binary(args);
  return {code, oobleck::read_run_file(dir / "out" / "run.h5")};
}

}  // namespace

TEST(StallFailure, max_steps_reached_exits_3_with_a_failed_status_diagnosis_and_checkpoint) {
  for (const std::string method : {"bdf", "predictor-corrector"}) {
    SCOPED_TRACE(method);
    const auto [code, r] = run_case("stall_max_steps_" + method, {"integrator.method=" + method, "integrator.max_steps=5"});
    EXPECT_EQ(code, 3);
    EXPECT_EQ(r.status, "failed");
    EXPECT_NE(r.diagnosis.find("stalled at strain"), std::string::npos) << r.diagnosis;
    EXPECT_NE(r.diagnosis.find("integrator.max_steps = 5"), std::string::npos) << r.diagnosis;
    EXPECT_TRUE(r.checkpoint.has_value());
  }
}

TEST(StallFailure, a_step_floor_exits_3_naming_the_limiting_component) {
  const auto [code, r] =
      run_case("stall_floor", {"integrator.method=predictor-corrector", "integrator.min_step=0.01", "run.strain=1"});
  EXPECT_EQ(code, 3);
  EXPECT_EQ(r.status, "failed");
  EXPECT_NE(r.diagnosis.find("integrator.min_step = 0.01"), std::string::npos) << r.diagnosis;
  EXPECT_TRUE(r.diagnosis.find("displacement") != std::string::npos ||
              r.diagnosis.find("stretch") != std::string::npos)
      << r.diagnosis;
  EXPECT_TRUE(r.checkpoint.has_value());
}
