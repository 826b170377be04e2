// Exact events and step-through integrate one model in the thickened state too: on the golden
// tests' thickened n = 256 state (~490 contacts, ~45 sliding) they agree over 0.003 strain.
// Before the stick/slip fixes (docs/numerics.md, "Exact events") exact events converged to an
// η_r 0.43 % above step-through's and the predictor-corrector's, 1.5e-3 at strain 0.303 already:
// a contact could stick beyond the cone, or slide on after its slip reversed at another's switch.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "app/app_test_cases.hpp"
#include "oobleck/io/case_file.hpp"
#include "oobleck/run/simulation.hpp"
#include "test_support.hpp"

using namespace oobleck;

namespace {

std::vector<double> viscosity(const std::filesystem::path& file, const char* events) {
  Simulation run(load_case(file, {fmt::format("integrator.events=\"{}\"", events)}), oobleck::testing::in_memory());
  EXPECT_EQ(run.run(), 0);
  return run.record().series.column("viscosity");
}

}  // namespace

TEST(PhysicsEventModesThickened, exact_events_and_step_through_agree_on_the_thickened_n256_state) {
  const auto window = oobleck::testing::source_dir() / "tests" / "regression" / "data" / "n256_thickened_window.toml";
  const std::vector<double> exact = viscosity(window, "exact");
  const std::vector<double> stepped = viscosity(window, "step-through");
  ASSERT_EQ(exact.size(), 4u);
  ASSERT_EQ(stepped.size(), exact.size());
  double worst = 0;
  for (std::size_t k = 1; k < exact.size(); ++k) worst = std::max(worst, std::abs(exact[k] - stepped[k]) / exact[k]);
  // Measured: 2.0e-4 now (mostly step-through's floor from the contact starts and ends it places
  // late: bench/event_modes.sh), 1.5e-3 before the fixes.
  EXPECT_LT(worst, 5e-4) << fmt::format("max |Δη_r|/η_r {:.3g} between exact events and step-through", worst);
}
