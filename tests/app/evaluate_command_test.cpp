// `oobleck evaluate` on real LF_DEM configurations, the same configuration through HDF5,
// and the command line's handling of bad input (exit code 2, one line naming file:line).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "oobleck/io/configuration_io.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

namespace {

struct Command {
  int code;
  std::string out, err;
};

Command run(const std::string& args, const fs::path& dir) {
  const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = std::string(OOBLECK_BINARY) + " " + args + " > " + out.string() + " 2> " + err.string();
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, oobleck::testing::read_text(out), oobleck::testing::read_text(err)};
}

fs::path write_case(const fs::path& dir, const std::string& name, const std::string& text) {
  const fs::path p = dir / name;
  std::ofstream(p) << text;
  return p;
}

std::string case_for(const fs::path& conf) {
  return "[system]\nconfiguration = \"" + conf.string() + "\"\n[flow]\nshear_rate = 0.1\n[contact]\nkn = 1e5\n";
}

}  // namespace

TEST(EvaluateCommand, each_lfdem_configuration_gives_a_symmetric_finite_stress) {
  const fs::path dir = oobleck::testing::temp_dir("evaluate_lfdem");
  int found = 0;
  for (const char* name : {"D3N200VF0.45Bidi1.4_0.5Cubic_1.dat", "D3N256VF0.56Bidi1.4_0.5Cubic_7_.dat",
                           "D3N512VF0.56Bidi1.4_0.5Cubic_1_.dat"}) {
    const fs::path file = oobleck::testing::lfdem_file(name);
    if (file.empty()) continue;
    ++found;
    const Command c = run("evaluate " + write_case(dir, "case.toml", case_for(file)).string() + " --json", dir);
    ASSERT_EQ(c.code, 0) << name << ": " << c.err;
    const auto j = nlohmann::json::parse(c.out);
    const auto& s = j["stress_tensor"];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        EXPECT_TRUE(std::isfinite(s[a][b].get<double>())) << name;
        EXPECT_NEAR(s[a][b].get<double>(), s[b][a].get<double>(), 1e-9 * std::abs(s[0][2].get<double>())) << name;
      }
    EXPECT_GT(j["viscosity"].get<double>(), 1.0 + 2.5 * j["phi"].get<double>()) << name;
  }
  if (found == 0) GTEST_SKIP() << "../shared/data/lfdem is absent: no LF_DEM configurations to evaluate";
}

TEST(EvaluateCommand, lfdem_file_and_its_hdf5_copy_evaluate_identically) {
  const fs::path file = oobleck::testing::lfdem_file("D3N256VF0.56Bidi1.4_0.5Cubic_7_.dat");
  if (file.empty()) GTEST_SKIP() << "../shared/data/lfdem is absent";
  const fs::path dir = oobleck::testing::temp_dir("evaluate_copy");
  const fs::path h5 = dir / "copy.h5";
  oobleck::write_configuration(h5, oobleck::read_configuration(file));
  const Command a = run("evaluate " + write_case(dir, "a.toml", case_for(file)).string() + " --json", dir);
  const Command b = run("evaluate " + write_case(dir, "b.toml", case_for(h5)).string() + " --json", dir);
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_EQ(a.out, b.out);  // bit for bit: the same numbers printed
}

TEST(EvaluateCommand, bad_input_exits_2_with_one_line_naming_file_line_and_range) {
  const fs::path dir = oobleck::testing::temp_dir("evaluate_bad");
  const fs::path bad = write_case(dir, "bad.toml", "[system]\nn = 64\nphi = 0.4\n[flow]\nshear_rate = -1\n");
  const Command c = run("evaluate " + bad.string(), dir);
  EXPECT_EQ(c.code, 2);
  EXPECT_NE(c.err.find("bad.toml:5: flow.shear_rate = -1 is out of range (accepted: >= 1e-12 and <= 1000000000000)"), std::string::npos) << c.err;
  EXPECT_EQ(std::count(c.err.begin(), c.err.end(), '\n'), 1) << c.err;
  const Command unknown = run("evaluate " + bad.string() + " --set flow.shear_rat=1", dir);
  EXPECT_EQ(unknown.code, 2);
  const Command missing = run("evaluate " + (dir / "nope.toml").string(), dir);
  EXPECT_EQ(missing.code, 2);
  const Command usage = run("evaluate", dir);
  EXPECT_EQ(usage.code, 2);
}

TEST(RunCommand, bad_input_writes_nothing_and_an_existing_run_is_not_overwritten) {
  const fs::path dir = oobleck::testing::temp_dir("run_bad");
  const fs::path bad = write_case(dir, "bad.toml", "[system]\nn = 64\nphi = 0.4\n[flow]\nshear_rate = 1\n[run]\nstrain = 0\n");
  const Command c = run("run " + bad.string() + " --out " + (dir / "out").string(), dir);
  EXPECT_EQ(c.code, 2);
  EXPECT_FALSE(fs::exists(dir / "out"));
  const fs::path good = write_case(dir, "good.toml",
                                   "[system]\nn = 64\nphi = 0.4\n[flow]\nshear_rate = 1\n[run]\nstrain = 0.002\n"
                                   "output_interval = 0.001\n[integrator]\nmethod = \"euler\"\ndt = 5e-4\n");
  ASSERT_EQ(run("run " + good.string() + " --quiet --out " + (dir / "out").string(), dir).code, 0);
  const auto before = fs::last_write_time(dir / "out" / "run.h5");
  const Command again = run("run " + good.string() + " --quiet --out " + (dir / "out").string(), dir);
  EXPECT_EQ(again.code, 2);
  EXPECT_NE(again.err.find("--force"), std::string::npos) << again.err;
  EXPECT_EQ(fs::last_write_time(dir / "out" / "run.h5"), before);
  EXPECT_EQ(run("run " + good.string() + " --quiet --force --out " + (dir / "out").string(), dir).code, 0);
}
