// The case's pair range against its box (issue 11): a box too small for the range is an input
// error naming the keys and what fits, and what it says fits is what the pair list accepts.
#include "oobleck/io/case_file_fit.hpp"

#include <gtest/gtest.h>

#include <string>

#include "case_file_cases.hpp"
#include "oobleck/geometry/packing.hpp"
#include "oobleck/geometry/pair_list.hpp"

using namespace oobleck;
using namespace oobleck::case_file_testing;

namespace {

CaseParameters generated(int n, const std::vector<std::string>& overrides = {}) {
  std::vector<std::string> sets = overrides;
  sets.push_back("system.n=" + std::to_string(n));
  return parse_case(kMinimal, "case.toml", sets);  // phi 0.3, size_ratio 1.4, max_gap 0.5, skin 0.5
}

// The independent reference: does the pair list accept the packing this case generates?
bool pair_list_accepts(const CaseParameters& p) {
  PackingOptions o;
  o.n = p.system.n;
  o.phi = p.system.phi;
  o.size_ratio = p.system.size_ratio;
  o.box = parse_box_shape(p.system.box);
  const Configuration c = generate_packing(o);
  try {
    PairList(c.positions, c.radii, c.box, 0.0, p.hydrodynamics.max_gap, p.integrator.skin);
  } catch (const std::invalid_argument&) {
    return false;
  }
  return true;
}

}  // namespace

// Found on main at 2da53fb: a box too small for n, or a skin too large, was exit 3 from the pair list.
TEST(CaseFileFit, a_generated_box_too_small_names_the_smallest_n_and_the_keys_that_fit) {
  const std::string small = error_of([] { check_generated_box_fits(generated(16)); });
  EXPECT_NE(small.find("case.toml: system.n = 16: the pair range 2 a_max (1 + max_gap/2) + skin = 4 (a_max = 1.4, "
                       "hydrodynamics.max_gap = 0.5, integrator.skin = 0.5) exceeds half the shortest box side"),
            std::string::npos)
      << small;
  EXPECT_NE(small.find("(accepted: system.n >= 25 at this phi and size_ratio; or at n = 16, hydrodynamics.max_gap <= "),
            std::string::npos)
      << small;
  // The smallest n it names is where the pair list starts to accept the generated packing.
  EXPECT_FALSE(pair_list_accepts(generated(24)));
  EXPECT_THROW(check_generated_box_fits(generated(24)), InputError);
  EXPECT_TRUE(pair_list_accepts(generated(25)));
  EXPECT_NO_THROW(check_generated_box_fits(generated(25)));

  // A skin too large: the largest skin it names fits, a little more does not.
  const std::string skin = error_of([] { check_generated_box_fits(generated(64, {"integrator.skin=100"})); });
  const std::size_t at = skin.find("integrator.skin <= ");
  ASSERT_NE(at, std::string::npos) << skin;
  const double largest = std::stod(skin.substr(at + 19));
  EXPECT_TRUE(pair_list_accepts(generated(64, {"integrator.skin=" + std::to_string(largest * (1 - 1e-3))})));
  EXPECT_FALSE(pair_list_accepts(generated(64, {"integrator.skin=" + std::to_string(largest * (1 + 1e-3))})));
}

TEST(CaseFileFit, a_configuration_whose_largest_sphere_does_not_fit_says_what_box_it_needs) {
  Configuration c;
  c.box = Box(6, 6, 6);
  c.positions = {Vec3(0, 0, 0), Vec3(3, 0, 0)};
  c.radii = {1.0, 2.0};
  const CaseParameters p = generated(64);
  EXPECT_EQ(
      error_of([&] { check_configuration_fits(p, c, "system.configuration = c.dat"); }),
      p.case_file.string() +
          ": system.configuration = c.dat: the pair range 2 a_max (1 + max_gap/2) + skin = 5.5 (a_max = 2, "
          "hydrodynamics.max_gap = 0.5, integrator.skin = 0.5) exceeds half the shortest box side, 3 (accepted: none: "
          "the largest sphere needs a shortest box side above 4 a_max = 8)");
  c.radii = {1.0, 1.0};
  EXPECT_NO_THROW(check_configuration_fits(p, c, "c.dat"));  // 2 (2.5 + 0.5) = 6: just fits
}
