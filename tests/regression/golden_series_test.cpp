// The refactoring guard: every time-series column of short windows of the benchmark cases
// (every integrator, both rates, both event modes, stress control) equals the series stored
// in tests/regression/golden/ before the redesign, to 1e-12 relative. A change of the
// numbers is a change of behaviour: it must be deliberate, and the files rewritten with
//   OPENBLAS_CORETYPE=Haswell OOBLECK_WRITE_GOLDEN=1 build/tests/oobleck_tests --gtest_filter='*PhysicsGolden*'
// in the same commit, saying why. The n = 200 case needs ../shared/data (skipped without it).
// OpenBLAS chooses its kernels by CPU and the round-off differs between them (up to 1e-3 in the
// chaotic explicit cases: the files written on an AVX-512 machine failed on an AVX2 one), so
// the goldens are of the Haswell (AVX2) kernels, which ctest selects (tests/CMakeLists.txt).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "oobleck/io/case_file.hpp"
#include "oobleck/run/simulation.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace oobleck;

namespace {

struct GoldenCase {
  const char* name;
  const char* file;  // LF_DEM text: in tests/regression/data if it is there, else in ../shared/data/lfdem
  const char* toml;  // everything but [system]
};
// gtest prints the parameter after each test's name (ctest lists it): the name, not its bytes.
inline void PrintTo(const GoldenCase& c, std::ostream* os) { *os << c.name; }


// The bench cases (bench/dst512.toml, convergence_dst.sh, integrators_bench's n = 256 DST
// case) over windows of a few 1e-3 of strain: seconds each. They start from thickened states
// (tests/regression/data/n{256,512}_thickened.dat: the LF_DEM files sheared to strain 0.3 at
// Γ̇ = 1 by the predictor-corrector at disp_max 1e-3, the last snapshot written as LF_DEM
// text), so contacts form, slide and break inside the window (~2-3 contacts per particle).
constexpr const char* kDst = R"([contact]
kn = 1e5
kt = 5e4
mu = 1.0
[repulsion]
length = 0.05
)";

const GoldenCase kCases[] = {
    {"dst256_bdf", "n256_thickened.dat",
     "[flow]\nshear_rate = 1\n[integrator]\nmethod = \"bdf\"\nrtol = 1e-3\natol = 1e-6\n[run]\nstrain = 0.004\n"},
    {"dst256_bdf_exact", "n256_thickened.dat",
     "[flow]\nshear_rate = 1\n[integrator]\nmethod = \"bdf\"\nrtol = 1e-3\natol = 1e-6\nevents = \"exact\"\n"
     "[run]\nstrain = 0.0005\n"},
    {"dst256_bdf_dae", "n256_thickened.dat",
     "[flow]\nshear_rate = 1\n[integrator]\nmethod = \"bdf-dae\"\nrtol = 1e-3\natol = 1e-6\n[run]\nstrain = 0.002\n"},
    // Both explicit cases keep LF_DEM's plain stepping, as stored: the cap binds on the first and the
    // second oscillates (dt = 5e-5 beyond the limit of its stiffest stuck contacts: docs/numerics.md).
    {"dst256_predictor_corrector", "n256_thickened.dat",
     "[flow]\nshear_rate = 1\n[integrator]\nmethod = \"predictor-corrector\"\ndisp_max = 1e-3\n"
     "stability_cap = false\n[run]\nstrain = 0.004\n"},
    {"dst256_euler", "n256_thickened.dat",
     "[flow]\nshear_rate = 1\n[integrator]\nmethod = \"euler\"\ndt = 5e-5\nstability_cap = false\n[run]\nstrain = 0.002\n"},
    {"dst256_backward_euler", "n256_thickened.dat",
     "[flow]\nshear_rate = 1\n[integrator]\nmethod = \"backward-euler\"\ndt = 2e-4\n[run]\nstrain = 0.001\n"},
    {"onset256_bdf", "n256_thickened.dat",
     "[flow]\nshear_rate = 0.02\n[integrator]\nmethod = \"bdf\"\nrtol = 1e-3\natol = 1e-6\n[run]\nstrain = 0.004\n"},
    {"dst512_bdf", "n512_thickened.dat",
     "[flow]\nshear_rate = 1\n[integrator]\nmethod = \"bdf\"\nrtol = 1e-3\natol = 1e-6\n[run]\nstrain = 0.002\n"},
    {"n200_stress_bdf", "D3N200VF0.45Bidi1.4_0.5Cubic_1.dat",
     "[flow]\nstress = 1\n[integrator]\nmethod = \"bdf\"\nrtol = 1e-4\natol = 1e-7\n[run]\nstrain = 0.004\n"},
};

fs::path golden_dir() { return oobleck::testing::source_dir() / "tests" / "regression" / "golden"; }

RunRecord run_case(const GoldenCase& c, const fs::path& conf) {
  std::ostringstream toml;
  toml << "name = \"" << c.name << "\"\n[system]\nconfiguration = \"" << conf.string() << "\"\n" << kDst << c.toml
       << "output_interval = 0.00025\nsnapshot_interval = 1\ncheckpoint_interval = 1\n";
  SimulationOptions o;
  o.write_file = false;
  o.progress = false;
  Simulation sim(parse_case(toml.str(), fs::path(c.name) += ".toml"), o);
  EXPECT_EQ(sim.run(), 0) << c.name;
  return sim.record();
}

void write_series(const fs::path& file, const TimeSeries& s) {
  std::ofstream out(file);
  for (std::size_t k = 0; k < s.names().size(); ++k) out << (k ? "," : "") << s.names()[k];
  out << "\n";
  out.precision(17);
  for (std::size_t r = 0; r < s.rows(); ++r) {
    for (std::size_t k = 0; k < s.names().size(); ++k) out << (k ? "," : "") << s.column(s.names()[k])[r];
    out << "\n";
  }
}

// Column name → values.
std::vector<std::pair<std::string, std::vector<double>>> read_series(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::pair<std::string, std::vector<double>>> cols;
  std::string line, cell;
  std::getline(in, line);
  std::istringstream header(line);
  while (std::getline(header, cell, ',')) cols.push_back({cell, {}});
  while (std::getline(in, line)) {
    std::istringstream row(line);
    for (auto& col : cols) {
      std::getline(row, cell, ',');
      col.second.push_back(std::strtod(cell.c_str(), nullptr));
    }
  }
  return cols;
}

}  // namespace

class PhysicsGolden : public ::testing::TestWithParam<GoldenCase> {};

TEST_P(PhysicsGolden, series_equal_the_stored_ones_to_1e_12) {
  const GoldenCase& c = GetParam();
  const char* kernels = std::getenv("OPENBLAS_CORETYPE");
  ASSERT_TRUE(kernels && std::string(kernels) == "Haswell")
      << "the goldens are of OpenBLAS's Haswell kernels: run under ctest, or set OPENBLAS_CORETYPE=Haswell";
  const fs::path ours = oobleck::testing::source_dir() / "tests" / "regression" / "data" / c.file;
  const fs::path conf = fs::exists(ours) ? ours : oobleck::testing::lfdem_file(c.file);
  if (conf.empty()) GTEST_SKIP() << "../shared/data/lfdem is absent";
  const RunRecord r = run_case(c, conf);
  const fs::path file = golden_dir() / (std::string(c.name) + ".csv");
  if (std::getenv("OOBLECK_WRITE_GOLDEN")) {
    fs::create_directories(golden_dir());
    write_series(file, r.series);
    GTEST_SKIP() << "wrote " << file;
  }
  ASSERT_TRUE(fs::exists(file)) << file;
  const auto stored = read_series(file);
  ASSERT_FALSE(stored.empty());
  for (const auto& [name, values] : stored) {
    if (name == "wall_seconds") continue;  // not a result
    ASSERT_TRUE(r.series.has(name)) << c.name << ": column " << name << " is gone";
    const auto& now = r.series.column(name);
    ASSERT_EQ(now.size(), values.size()) << c.name << ": rows of " << name;
    double scale = 0;
    for (double v : values) scale = std::max(scale, std::abs(v));
    for (std::size_t k = 0; k < values.size(); ++k) {
      if (std::isnan(values[k])) {
        EXPECT_TRUE(std::isnan(now[k])) << c.name << " " << name << "[" << k << "]";
        continue;
      }
      EXPECT_NEAR(now[k], values[k], 1e-12 * std::max(scale, 1e-300))
          << c.name << " " << name << "[" << k << "] (strain " << r.series.column("strain")[k] << ")";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(PhysicsBench, PhysicsGolden, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<GoldenCase>& info) { return std::string(info.param.name); });
