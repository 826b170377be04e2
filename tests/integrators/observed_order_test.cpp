// Observed orders on a smooth problem (four lubricated spheres, never touching: asserted on every run,
// strain 0.05) against a tight-tolerance BDF reference: explicit Euler 1, predictor-corrector 2,
// backward Euler 1 (fitted slopes within ±0.2), and BDF's error falling with rtol.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "integration_fixtures.hpp"
#include "oobleck/study/study.hpp"  // log_log_slope

using namespace oobleck;
using namespace oobleck::integration_testing;

namespace {

constexpr double kStrain = 0.05;

// Two of each size in an 8³ box, three pairs within lubrication range; the closest, 0–1,
// starts at surface gap 0.121 and opens (measured: no gap of any run drops below it).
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

// Smallest surface gap h = |r| − a_i − a_j over all pairs (minimum image).
double min_surface_gap(const Configuration& c) {
  double h = 1e300;
  for (std::size_t i = 0; i < c.size(); ++i)
    for (std::size_t j = i + 1; j < c.size(); ++j)
      h = std::min(h, c.box.minimum_image(c.positions[j] - c.positions[i], c.strain).norm() - c.radii[i] - c.radii[j]);
  return h;
}

struct Run {
  Configuration end;        // after kStrain
  double min_gap = 1e300;   // smallest surface gap at the start and at kSamples equal strain intervals
};
constexpr int kSamples = 10;  // every fixed step here (kStrain/10 … kStrain/80) lands on the sample strains

// The run to kStrain with the given integrator keys, its gap sampled on the way.
Run run(const std::vector<std::string>& overrides) {
  Integration integration(smooth_cluster(), case_from(kSmoothCase, overrides));
  Run r;
  r.min_gap = min_surface_gap(integration.configuration());
  for (int k = 1; k <= kSamples; ++k) {
    integration.integrator->advance(kStrain * k / kSamples);
    r.min_gap = std::min(r.min_gap, min_surface_gap(integration.configuration()));
  }
  r.end = integration.configuration();
  return r;
}

// Every run of this file must stay smooth: no pair may touch (a contact would switch the
// springs on and the orders would measure the event, not the scheme). Between samples
// (strain 0.005) a pair in range (|r_z| < 3) closes at most at its affine rate, so its gap
// moves by < 3 · 0.005 = 0.015: a sampled gap above 0.05 means none touched in between.
constexpr double kGapMargin = 0.05;

Configuration final_state(const std::vector<std::string>& overrides) {
  const Run r = run(overrides);
  EXPECT_GT(r.min_gap, kGapMargin) << fmt::format("{}", fmt::join(overrides, " "));
  return r.end;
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
  // Sampled 50 times along the tight reference run; final_state checks every other run.
  Integration integration(start, case_from(kSmoothCase, {"integrator.method=bdf", "integrator.rtol=1e-10"}));
  double h = min_surface_gap(start);
  for (int k = 1; k <= 50; ++k) {
    integration.integrator->advance(kStrain * k / 50);
    h = std::min(h, min_surface_gap(integration.configuration()));
  }
  EXPECT_GT(h, kGapMargin);
  EXPECT_LT(h, 0.2);  // but the closest pair is within lubrication range (ξ < 0.5): the problem is stiff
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
