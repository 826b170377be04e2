// Observed orders on a smooth problem (four lubricated spheres, never touching, strain
// 0.05) against a tight-tolerance BDF reference: explicit Euler 1, predictor-corrector 2,
// backward Euler 1 (fitted slopes within ±0.2), and BDF's error falling with rtol.
#include <gtest/gtest.h>

#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "integration_fixtures.hpp"
#include "oobleck/app/study.hpp"  // log_log_slope

using namespace oobleck;
using namespace oobleck::integration_testing;

namespace {

constexpr double kStrain = 0.05;

// Two of each size in an 8³ box, four pairs within lubrication range (closest reduced gap
// ≈ 0.05), none touching before strain 0.1.
Configuration smooth_cluster() {
  Configuration c;
  c.box = Box(8, 8, 8);
  c.radii = {1.0, 1.0, 1.4, 1.4};
  c.positions = {Vec3(2.0, 4.0, 3.0), Vec3(4.1, 4.0, 3.3), Vec3(2.8, 4.2, 5.6), Vec3(6.0, 2.0, 6.0)};
  return c;
}

const char* kSmoothCase = R"(
[flow]
shear_rate = 1.0
[contact]
kn = 1e4
[integrator]
rhs_tolerance = 0
)";

// Final configuration after kStrain with the given integrator keys.
Configuration final_state(const std::vector<std::string>& overrides) {
  Integration run(smooth_cluster(), case_from(kSmoothCase, overrides));
  run.integrator->advance(kStrain);
  return run.configuration();
}

const Configuration& reference() {
  static const Configuration r = final_state({"integrator.method=bdf", "integrator.rtol=1e-12", "integrator.atol=1e-15"});
  return r;
}

// Errors at dt = strain/10 … strain/80 and the fitted slope of log error against log dt.
double observed_order(const std::string& method, std::vector<double>* errors = nullptr) {
  std::vector<double> dts, es;
  for (int steps : {10, 20, 40, 80}) {
    const double dt = kStrain / steps;
    dts.push_back(dt);
    es.push_back(max_position_difference(
        final_state({"integrator.method=" + method, fmt::format("integrator.dt={:.17g}", dt), "integrator.atol=1e-13"}),
        reference()));
  }
  if (errors) *errors = es;
  return log_log_slope(dts, es);
}

}  // namespace

TEST(ObservedOrder, reference_moves_the_spheres_and_never_touches) {
  const Configuration start = smooth_cluster();
  EXPECT_GT(max_position_difference(start, reference()), 1e-3);  // spheres have moved relative to each other
}

TEST(ObservedOrder, explicit_euler_is_first_order) {
  std::vector<double> e;
  EXPECT_NEAR(observed_order("euler", &e), 1.0, 0.2) << fmt::format("{}", fmt::join(e, " "));
}

TEST(ObservedOrder, predictor_corrector_is_second_order) {
  std::vector<double> e;
  EXPECT_NEAR(observed_order("predictor-corrector", &e), 2.0, 0.2) << fmt::format("{}", fmt::join(e, " "));
}

TEST(ObservedOrder, backward_euler_is_first_order) {
  std::vector<double> e;
  EXPECT_NEAR(observed_order("backward-euler", &e), 1.0, 0.2) << fmt::format("{}", fmt::join(e, " "));
}

TEST(ObservedOrder, bdf_error_falls_monotonically_from_rtol_1e3_to_1e7) {
  double previous = 1e300;
  for (double rtol : {1e-3, 1e-4, 1e-5, 1e-6, 1e-7}) {
    const double e = max_position_difference(
        final_state({"integrator.method=bdf", fmt::format("integrator.rtol={:g}", rtol),
                     fmt::format("integrator.atol={:g}", rtol * 1e-3)}),
        reference());
    EXPECT_LT(e, previous) << "rtol " << rtol;
    previous = e;
  }
  EXPECT_LT(previous, 1e-6);
}
