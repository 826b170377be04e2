// Two spheres (a = 1 and 1.4) brought into frictional contact by the shear, through
// contact (stick, then slide) and apart again: every integrator converges to the same
// trajectory, the same contact interval and the same peak contact force.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "integration_fixtures.hpp"

using namespace oobleck;
using namespace oobleck::integration_testing;

namespace {

// The pair starts apart (reduced gap 0.42) in the compressional quadrant of u = γ̇ z x̂.
// The shear presses it into contact at strain ≈ 1.62 (regularization 0.05 lets the gap
// close), the contact sticks, starts sliding at ≈ 2.63 and opens at ≈ 2.98 in the
// extensional quadrant; the pair then drifts apart. Repulsion 1/Γ̇ = 0.001 is negligible.
Configuration colliding_pair() { return pair_in_box(1.0, 1.4, Vec3(10, 10, 10), Vec3(7.2, 10.1, 10.8)); }

const std::string kCollisionCase = sheared_pair_case(1.0);

constexpr double kEndStrain = 6.0;
constexpr double kRowInterval = 0.005;  // fine rows: the peak and the contact interval are sampled at 0.005

struct CollisionHistory {
  std::vector<Configuration> rows;  // every 0.1 strain (trajectory comparison)
  double peak_force = 0;            // largest spring normal force, parabola through the largest row
  double contact_start = -1, contact_end = -1;  // first and last touching rows
  bool slid = false;
};

CollisionHistory run_collision(const std::vector<std::string>& overrides) {
  Integration run(colliding_pair(), case_from(kCollisionCase, overrides));
  CollisionHistory h;
  std::vector<double> force;
  const int rows = static_cast<int>(std::lround(kEndStrain / kRowInterval));
  const int per_configuration = static_cast<int>(std::lround(0.1 / kRowInterval));
  for (int k = 1; k <= rows; ++k) {
    const double t = k * kRowInterval;
    run.integrator->advance(t);
    run.observe();
    const auto& terms = run.problem->force_balance().terms();
    double fn = 0;
    for (const auto& term : terms) {
      if (!term.touching) continue;
      fn = std::max(fn, term.contact.normal_force);
      if (h.contact_start < 0) h.contact_start = t;
      h.contact_end = t;
      h.slid |= term.contact.sliding;
    }
    force.push_back(fn);
    if (k % per_configuration == 0) h.rows.push_back(run.configuration());
  }
  const auto top = std::max_element(force.begin() + 1, force.end() - 1);
  const double fm = top[-1], f0 = top[0], fp = top[1];
  h.peak_force = f0 + 0.125 * (fp - fm) * (fp - fm) / (2 * f0 - fm - fp);  // vertex of the parabola
  return h;
}

double trajectory_difference(const CollisionHistory& a, const CollisionHistory& b) {
  double d = 0;
  for (std::size_t k = 0; k < a.rows.size(); ++k) d = std::max(d, max_position_difference(a.rows[k], b.rows[k]));
  return d;
}

// Tight-tolerance BDF with exact events: the reference trajectory (≈ 0.1 s).
const CollisionHistory& reference() {
  static const CollisionHistory r = run_collision(
      {"integrator.method=bdf", "integrator.rtol=1e-10", "integrator.atol=1e-13", "integrator.events=exact"});
  return r;
}

void expect_agreement(const CollisionHistory& h, const std::string& what, double force_tolerance,
                      double position_tolerance) {
  const CollisionHistory& r = reference();
  std::fprintf(stderr, "MEASURE %s: peak %.7f (ref %.7f, rel %.2e) traj %.2e start %.3f/%.3f end %.3f/%.3f\n", what.c_str(), h.peak_force, r.peak_force, std::abs(h.peak_force/r.peak_force-1), trajectory_difference(h, r), h.contact_start, r.contact_start, h.contact_end, r.contact_end);
  EXPECT_NEAR(h.peak_force, r.peak_force, force_tolerance * r.peak_force)
      << what << ": peak normal force " << fmt::format("{:.7f} vs {:.7f}", h.peak_force, r.peak_force);
  EXPECT_LE(trajectory_difference(h, r), position_tolerance) << what;
  EXPECT_NEAR(h.contact_start, r.contact_start, 1.5 * kRowInterval) << what;
  EXPECT_NEAR(h.contact_end, r.contact_end, 1.5 * kRowInterval) << what;
  EXPECT_TRUE(h.slid) << what << ": the contact should slide before it opens";
}

}  // namespace

TEST(TwoSphereCollision, reference_run_goes_through_contact_sticks_slides_and_separates) {
  const CollisionHistory& r = reference();
  EXPECT_NEAR(r.contact_start, 1.62, 0.05);
  EXPECT_NEAR(r.contact_end, 2.98, 0.05);
  EXPECT_TRUE(r.slid);
  // Overlap ≈ 5.8e-5 at the peak: k_n ā |h| = 1e4 · 1.2 · 5.81e-5.
  EXPECT_NEAR(r.peak_force, 0.6972, 5e-4);
}

// Step-through switches contact and stick/slip at step ends, so each switch lags by up to
// one step: the trajectory error is limited by the steps at the events, not by rtol alone
// (measured 1.3e-5 at rtol 1e-8 against 5e-7 with exact events). It must still shrink as
// rtol tightens.
TEST(TwoSphereCollision, bdf_step_through_converges_to_the_reference) {
  const CollisionHistory coarse = run_collision({"integrator.method=bdf", "integrator.rtol=1e-6", "integrator.atol=1e-9"});
  const CollisionHistory fine = run_collision({"integrator.method=bdf", "integrator.rtol=1e-8", "integrator.atol=1e-11"});
  expect_agreement(fine, "bdf rtol 1e-8", 1e-5, 3e-5);
  EXPECT_LT(trajectory_difference(fine, reference()), 0.5 * trajectory_difference(coarse, reference()));
}

// Root finding on contact start/end and stick/slip, stop, switch, reinit.
TEST(TwoSphereCollision, bdf_exact_events_agrees_with_the_reference) {
  expect_agreement(run_collision({"integrator.method=bdf", "integrator.rtol=1e-8", "integrator.atol=1e-11",
                                  "integrator.events=exact"}),
                   "bdf exact events rtol 1e-8", 1e-5, 1e-5);
}

TEST(TwoSphereCollision, bdf_dae_converges_to_the_reference) {
  const CollisionHistory coarse = run_collision({"integrator.method=bdf-dae", "integrator.rtol=1e-6", "integrator.atol=1e-9"});
  const CollisionHistory fine = run_collision({"integrator.method=bdf-dae", "integrator.rtol=1e-8", "integrator.atol=1e-11"});
  expect_agreement(fine, "bdf-dae rtol 1e-8", 1e-5, 3e-5);
  EXPECT_LT(trajectory_difference(fine, reference()), 0.5 * trajectory_difference(coarse, reference()));
}

TEST(TwoSphereCollision, predictor_corrector_converges_to_the_reference) {
  const CollisionHistory coarse = run_collision({"integrator.method=predictor-corrector", "integrator.dt=1e-4"});
  const CollisionHistory fine = run_collision({"integrator.method=predictor-corrector", "integrator.dt=1e-5"});
  expect_agreement(fine, "predictor-corrector dt 1e-5", 1e-5, 1e-5);
  EXPECT_LT(trajectory_difference(fine, reference()), 0.2 * trajectory_difference(coarse, reference()));
}

TEST(TwoSphereCollision, euler_converges_to_the_reference) {
  const CollisionHistory coarse = run_collision({"integrator.method=euler", "integrator.dt=1e-4"});
  const CollisionHistory fine = run_collision({"integrator.method=euler", "integrator.dt=1e-5"});
  expect_agreement(fine, "euler dt 1e-5", 1e-4, 1e-4);
  EXPECT_LT(trajectory_difference(fine, reference()), 0.2 * trajectory_difference(coarse, reference()));
}

TEST(TwoSphereCollision, backward_euler_agrees_with_the_reference) {
  expect_agreement(run_collision({"integrator.method=backward-euler", "integrator.dt=1e-4", "integrator.atol=1e-12"}),
                   "backward-euler dt 1e-4", 1e-3, 1e-3);
}

TEST(PhysicsTwoSphereCollision, backward_euler_converges_to_the_reference) {
  const CollisionHistory coarse =
      run_collision({"integrator.method=backward-euler", "integrator.dt=1e-4", "integrator.atol=1e-12"});
  const CollisionHistory fine =
      run_collision({"integrator.method=backward-euler", "integrator.dt=1e-5", "integrator.atol=1e-12"});
  expect_agreement(fine, "backward-euler dt 1e-5", 1e-4, 1e-4);
  EXPECT_LT(trajectory_difference(fine, reference()), 0.2 * trajectory_difference(coarse, reference()));
}
