// Per-component absolute tolerances of the BDF state: displacements get atol, stretches
// atol × integrator.stretch_atol_scale, the elapsed-time row (stress control) atol; and
// the names the step trace (OOBLECK_DEBUG_STEPS) gives to the components.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "integration_fixtures.hpp"
#include "oobleck/io/case_file.hpp"
#include "oobleck/util/errors.hpp"
#include "oobleck/run/case_settings.hpp"

using namespace oobleck;
using namespace oobleck::integration_testing;

namespace {

// Two touching spheres: one pair slot, so the state has 6 displacements and 3 stretches.
Configuration touching_pair() { return pair_in_box(1.0, 1.0, Vec3(10, 10, 10), Vec3(11.999, 10, 10)); }

std::vector<double> tolerances(const std::vector<std::string>& overrides, bool stress_control = false) {
  std::string text = sheared_pair_case(1.0);
  if (stress_control) text.replace(text.find("shear_rate"), 10, "stress");
  const CaseParameters c = case_from(text, overrides);
  Suspension problem(touching_pair(), settings_from_case(c));
  std::vector<double> atol(problem.size());
  problem.absolute_tolerances(c.integrator.atol, atol.data());
  return atol;
}

}  // namespace

TEST(Tolerances, displacements_get_atol_and_stretches_atol_times_their_scale) {
  const std::vector<double> atol =
      tolerances({"integrator.atol=1e-7", "integrator.stretch_atol_scale=10"});
  ASSERT_EQ(atol.size(), 6u + 3u);
  for (int k = 0; k < 6; ++k) EXPECT_EQ(atol[k], 1e-7) << k;
  for (int k = 6; k < 9; ++k) EXPECT_DOUBLE_EQ(atol[k], 1e-6) << k;
}

TEST(Tolerances, the_default_scale_holds_stretches_to_the_displacements_atol) {
  const std::vector<double> atol = tolerances({"integrator.atol=1e-7"});
  for (double a : atol) EXPECT_EQ(a, 1e-7);
}

TEST(Tolerances, the_time_row_of_stress_control_keeps_atol) {
  const std::vector<double> atol = tolerances({"integrator.atol=1e-7", "integrator.stretch_atol_scale=10"}, true);
  ASSERT_EQ(atol.size(), 6u + 3u + 1u);
  EXPECT_EQ(atol.back(), 1e-7);
}

TEST(Tolerances, components_are_named_for_the_step_trace) {
  const CaseParameters c = case_from(sheared_pair_case(1.0));
  Suspension problem(touching_pair(), settings_from_case(c));
  std::vector<double> y = problem.state(), ydot(y.size());
  problem.rhs(0, y.data(), ydot.data());  // pair terms at the state
  EXPECT_EQ(problem.component_name(4), "displacement 1y");
  EXPECT_EQ(problem.component_name(8), "stretch 0z of pair 0-1 (touching)");
}

TEST(Tolerances, a_non_positive_scale_is_an_input_error_naming_the_key) {
  try {
    (void)case_from(sheared_pair_case(1.0), {"integrator.stretch_atol_scale=0"});
    FAIL() << "accepted a zero scale";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("stretch_atol_scale"), std::string::npos) << e.what();
  }
}
