// LF_DEM's own predictor-corrector (integrator.scheme = "lfdem"): the key is refused with
// another method, its contact update keeps every stretch LF_DEM's way (zero out of contact,
// inside the cone in contact), and from LF_DEM's n = 256 reference file it follows LF_DEM's
// disp_max 1e-3 series to 2 % over strain 0-0.1 (the physics test; ~1-2 min).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "integration_fixtures.hpp"
#include "app/app_test_cases.hpp"
#include "oobleck/geometry/packing.hpp"
#include "oobleck/io/case_file.hpp"
#include "oobleck/run/simulation.hpp"
#include "oobleck/util/errors.hpp"
#include "test_support.hpp"

using namespace oobleck;

namespace {

using oobleck::testing::in_memory;

// LF_DEM data file columns by the names of its header ("#4: viscosity"), rows of numbers.
std::map<std::string, std::vector<double>> read_lfdem_series(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::map<int, std::string> names;
  std::map<std::string, std::vector<double>> out;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("#", 0) == 0) {
      const auto colon = line.find(':');
      if (colon == std::string::npos) continue;
      try {
        names[std::stoi(line.substr(1, colon - 1))] = line.substr(colon + 2);
      } catch (const std::exception&) {
      }
      continue;
    }
    std::istringstream row(line);
    double v;
    for (int k = 1; row >> v; ++k)
      if (names.count(k)) out[names[k]].push_back(v);
  }
  return out;
}

}  // namespace

TEST(LfdemScheme, is_refused_with_a_method_other_than_the_predictor_corrector) {
  const std::string text = "[system]\nn = 16\nphi = 0.3\n[flow]\nshear_rate = 1\n[integrator]\nmethod = \"bdf\"\n"
                           "scheme = \"lfdem\"\n";
  try {
    parse_case(text, "scheme.toml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("scheme.toml:8"), std::string::npos) << what;
    EXPECT_NE(what.find("integrator.scheme"), std::string::npos) << what;
    EXPECT_NE(what.find("predictor-corrector"), std::string::npos) << what;
  }
  EXPECT_NO_THROW(parse_case(text, "scheme.toml", {"integrator.method=predictor-corrector"}));
  EXPECT_THROW(parse_case(text, "scheme.toml", {"integrator.method=predictor-corrector", "integrator.scheme=heun"}),
               InputError);
}

// A dense frictional system sheared fast enough for many contacts: after LF_DEM's update the
// stretch of every pair out of contact is zero and every touching pair's is tangent and
// inside its cone, some on it (sliding).
TEST(LfdemScheme, keeps_stretches_zero_apart_and_tangent_inside_the_cone_in_contact) {
  using namespace oobleck::integration_testing;
  const CaseParameters c = case_from(
      "[flow]\nshear_rate = 10\n[contact]\nkn = 2e4\nmu = 1\n[integrator]\nmethod = \"predictor-corrector\"\n"
      "scheme = \"lfdem\"\n");
  PackingOptions packing;
  packing.n = 48;
  packing.phi = 0.55;
  packing.seed = 3;
  Integration run(generate_packing(packing), c);
  const ContactParameters& p = run.problem->settings().model.contact;
  int touching = 0, on_cone = 0;
  for (int k = 1; k <= 10; ++k) {
    run.integrator->advance(0.01 * k);
    run.observe();  // the pair terms at the current state
    const auto& terms = run.problem->force_balance().terms();
    for (std::size_t s = 0; s < terms.size(); ++s) {
      const Vec3 xi(run.state().data() + run.problem->layout().history(s));
      const PairGeometry& g = terms[s].geometry;
      if (!g.in_contact()) {
        EXPECT_EQ(xi.norm(), 0.0) << "slot " << s << " apart at strain " << run.time();
        continue;
      }
      ++touching;
      EXPECT_LE(std::abs(xi.dot(g.normal)), 1e-12 * std::max(xi.norm(), 1e-300)) << "slot " << s;
      EXPECT_LE(xi.norm(), p.cone(g.gap) * (1 + 1e-12)) << "slot " << s;
      on_cone += xi.norm() >= p.cone(g.gap) * (1 - 1e-12);
    }
  }
  EXPECT_GT(touching, 50);
  EXPECT_GT(on_cone, 0);
}

TEST(PhysicsLfdemScheme, follows_lfdem_dispmax_1e3_series_to_two_percent_over_strain_0_to_0_1) {
  const auto reference = oobleck::testing::shared_data_dir() / "lfdem/reference/N256_rate0.02_dispmax1e-3.dat";
  const auto configuration = oobleck::testing::lfdem_file("D3N256VF0.56Bidi1.4_0.5Cubic_7_.dat");
  if (configuration.empty() || !std::filesystem::exists(reference))
    GTEST_SKIP() << "../shared/data/lfdem is absent: no LF_DEM reference series";
  const auto case_file = oobleck::testing::source_dir() / "cases/lfdem/n256_rate0.02_dispmax1e-3.toml";
  Simulation s(load_case(case_file, {"system.configuration=" + configuration.string(), "run.strain=0.1"}),
               in_memory());
  ASSERT_EQ(s.run(), 0);
  const auto& strain = s.record().series.column("strain");
  const auto& eta = s.record().series.column("viscosity");
  auto lfdem = read_lfdem_series(reference);
  const auto& lf_strain = lfdem["cumulated shear strain"];
  const auto& lf_eta = lfdem["viscosity"];
  ASSERT_FALSE(lf_strain.empty());
  constexpr double kEinstein = 2.5 * 0.56;  // LF_DEM's viscosity omits 5φ/2
  int compared = 0;
  double largest = 0;
  for (std::size_t k = 0; k < lf_strain.size() && lf_strain[k] <= 0.1 + 1e-9; ++k)
    for (std::size_t r = 0; r < strain.size(); ++r)
      if (std::abs(strain[r] - lf_strain[k]) < 1e-9) {
        const double expected = lf_eta[k] + kEinstein;
        largest = std::max(largest, std::abs(eta[r] - expected) / expected);
        EXPECT_NEAR(eta[r], expected, 0.02 * expected) << "strain " << strain[r];
        ++compared;
      }
  EXPECT_EQ(compared, 11);
  std::cout << "largest relative difference from LF_DEM over strain 0-0.1: " << largest << "\n";
}
