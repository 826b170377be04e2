// Unstable and wall-stalled runs through the binary: `oobleck run` exits 3 with status "failed",
// a diagnosis and the checkpoint kept, and no blown-up row in the time series.
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "oobleck/io/run_record.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

namespace {

// Issue 9's dense packing (k_n = 1e5), shortened: explicit Euler at dt = 0.005 (180x the stiffest
// contact's relaxation time) is erratic, and where it first goes below η_r = 1 depends on the
// round-off (strain 0.06 on one CPU, never within 0.2 on another when rows came every 4 steps).
// With a row at every step it is caught at the 6th step (η_r −50; measured), before round-off
// has grown. At dt = 0.02 the rows went negative only through held contacts that opened within
// a step and pulled; they no longer pull (docs/numerics.md), and that run stays dissipative.
// Which run blows up at once depends on the model: measured again with LF_DEM's dashpot and the
// cone model (the 6th step); with the previous dashpot the cone model's stayed positive to 0.14.
const char* kDense = R"(name = "unstable"
[system]
n = 64
phi = 0.58
seed = 2
[flow]
shear_rate = 1
[run]
strain = 0.2
output_interval = 0.02
checkpoint_interval = 0.02
)";

std::pair<int, oobleck::RunRecord> run_case(const std::string& name, const char* text,
                                            const std::vector<std::string>& sets) {
  const fs::path dir = oobleck::testing::temp_dir(name);
  std::ofstream(dir / "case.toml") << text;
  std::vector<std::string> args{"run", (dir / "case.toml").string(), "--out", (dir / "out").string()};
  for (const auto& s : sets) args.insert(args.end(), {"--set", s});
  const int code = oobleck::testing::run_binary(args);
  return {code, oobleck::read_run_file(dir / "out" / "run.h5")};
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace

TEST(UnstableRun, negative_dissipation_of_an_explicit_step_exits_3_without_the_blown_up_row) {
  const auto [code, r] =
      run_case("unstable_euler", kDense, {"integrator.method=euler", "integrator.dt=0.005", "run.output_interval=0.005"});
  EXPECT_EQ(code, 3);
  EXPECT_EQ(r.status, "failed");
  EXPECT_TRUE(contains(r.diagnosis, "below the solvent's 1")) << r.diagnosis;
  EXPECT_TRUE(contains(r.diagnosis, "(pair ")) << r.diagnosis;  // the stiffest contact
  ASSERT_TRUE(r.checkpoint.has_value());
  EXPECT_LT(r.checkpoint->strain, 0.06);
  ASSERT_GT(r.series.rows(), 0u);
  for (double eta : r.series.column("viscosity")) EXPECT_GE(eta, 1.0);
}

TEST(UnstableRun, the_stability_cap_leaves_the_disp_max_rule_of_the_same_packing_dissipative) {
  const auto [code, r] = run_case(
      "capped_pc", kDense, {"integrator.method=predictor-corrector", "run.strain=0.004", "run.output_interval=0.002"});
  EXPECT_EQ(code, 0) << r.diagnosis;
  for (double eta : r.series.column("viscosity")) EXPECT_GE(eta, 1.0);
}

TEST(UnstableRun, no_strain_progress_over_a_wall_window_exits_3_with_a_checkpoint) {
  const auto [code, r] = run_case(
      "wall_stall", kDense,
      {"integrator.method=predictor-corrector", "integrator.stall_seconds=1e-9", "integrator.stall_strain=10"});
  EXPECT_EQ(code, 3);
  EXPECT_EQ(r.status, "failed");
  EXPECT_TRUE(contains(r.diagnosis, "integrator.stall_seconds")) << r.diagnosis;
  EXPECT_TRUE(contains(r.diagnosis, "displacement") || contains(r.diagnosis, "stretch")) << r.diagnosis;
  EXPECT_TRUE(r.checkpoint.has_value());
}
