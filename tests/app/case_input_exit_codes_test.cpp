// Bad case input through the command line (issue 11): `run` and `evaluate` refuse the same
// cases with exit 2 (not exit 3, bad_alloc or a crash), and `restart --strain inf` is refused.
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace fs = std::filesystem;
using oobleck::testing::run_binary;

namespace {

fs::path write(const fs::path& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

const char* kCase =
    "[system]\nn = 64\nphi = 0.4\n[flow]\nshear_rate = 1\n[run]\nstrain = 0.002\noutput_interval = 0.001\n"
    "checkpoint_interval = 0.001\n[integrator]\nmethod = \"euler\"\ndt = 5e-4\n";

}  // namespace

TEST(CaseInputExitCodes, run_and_evaluate_refuse_the_same_meaningless_cases_with_exit_2) {
  const fs::path dir = oobleck::testing::temp_dir("case_input_exit_codes");
  const std::string file = write(dir / "case.toml", kCase).string();
  const std::vector<std::vector<std::string>> refused = {
      {"integrator.method=backward-euler", "integrator.dt=0.0"},  // dt out of range
      {"integrator.method=backward-euler"},                       // no dt: the case gives one; see the next
      {"integrator.events=exact"},                                // euler does not locate events
      {"flow.stress=1"},                                          // would switch to stress control
      {"system.n=16"},                                            // box too small for the pair range
      {"integrator.skin=100"},                                    // skin too large for the box
      {"system.size_ratio=3", "system.n=40"},                     // a large sphere that does not fit
      {"system.n=123456789"},                                     // beyond memory: was bad_alloc
      {"flow.shear_rate=1e308"},                                  // the stress overflows
      {"hydrodynamics.cutoff_width=1"},                           // a taper wider than the range
  };
  for (const auto& sets : refused) {
    std::vector<std::string> run = {"run", file, "--quiet", "--force", "--out", (dir / "out").string()};
    std::vector<std::string> evaluate = {"evaluate", file};
    for (const std::string& s : sets) {
      run.insert(run.end(), {"--set", s});
      evaluate.insert(evaluate.end(), {"--set", s});
    }
    SCOPED_TRACE(sets.front());
    if (sets.size() == 1 && sets.front() == "integrator.method=backward-euler") {
      EXPECT_EQ(run_binary(run), 0);  // the case's dt = 5e-4 serves it
      continue;
    }
    EXPECT_EQ(run_binary(evaluate), 2);
    EXPECT_EQ(run_binary(run), 2);
  }
  // The DAE form under stress control (the stress case derived with base =, as --set cannot switch).
  const std::string stress = write(dir / "stress.toml", "base = \"case.toml\"\n[flow]\nstress = 1\n").string();
  EXPECT_EQ(run_binary({"evaluate", stress, "--set", "integrator.method=bdf-dae"}), 2);
  EXPECT_EQ(run_binary({"evaluate", stress}), 0);
}

// Found on main at 2da53fb: a dilute box (side 1e5, 100 spheres) asked the cell list for 3e13 cells.
TEST(CaseInputExitCodes, a_dilute_configuration_evaluates) {
  const fs::path dir = oobleck::testing::temp_dir("case_input_dilute");
  std::string dat = "# np1 np2 vf lx ly lz vf1 vf2 disp\n# 100 0 0.1 100000 100000 100000 0.1 0 0\n";
  for (int i = 0; i < 100; ++i) dat += std::to_string(10.0 * i) + " 1 1 1\n";
  write(dir / "dilute.dat", dat);
  const fs::path file = write(dir / "case.toml", "[system]\nconfiguration = \"dilute.dat\"\n[flow]\nshear_rate = 1\n");
  EXPECT_EQ(run_binary({"evaluate", file.string()}), 0);
}

// Found on main at 2da53fb: `restart --strain inf` ran forever.
TEST(CaseInputExitCodes, restart_to_an_infinite_strain_is_refused) {
  const fs::path dir = oobleck::testing::temp_dir("case_input_restart_inf");
  const fs::path file = write(dir / "case.toml", kCase);
  const std::string run_file = (dir / "out" / "run.h5").string();
  ASSERT_EQ(run_binary({"run", file.string(), "--quiet", "--out", (dir / "out").string()}), 0);
  EXPECT_EQ(run_binary({"restart", run_file, "--quiet", "--strain", "inf"}), 2);
  EXPECT_EQ(run_binary({"restart", run_file, "--quiet", "--strain", "nan"}), 2);
  EXPECT_EQ(run_binary({"restart", run_file, "--quiet", "--strain", "0.003"}), 0);
}
