// A contact held over a step (step-through, fixed-step) whose gap opens within the step: its
// springs never pull and its Coulomb cone never goes negative, and both vanish continuously
// at h = 0 (the step's system stays continuous).
#include <gtest/gtest.h>

#include <cmath>

#include "oobleck/contacts/coulomb.hpp"
#include "oobleck/contacts/coulomb_rolling.hpp"

using namespace oobleck;

namespace {
ContactParameters params() { return {1e4, 5e3, 0.5, 1e-3}; }
// Gap h (in a1) along x between spheres of radii 1 and 1.4: h > 0 is open.
PairGeometry at_gap(double gap) { return make_pair_geometry<double>(Vec3(2.4 + gap, 0, 0), 1.0, 1.4); }
const Vec3 kStretch(0, 2e-4, 0);  // tangential
}  // namespace

TEST(HeldContactOpenGap, the_normal_spring_of_a_held_contact_never_pulls) {
  for (ContactMode mode : {ContactMode::held_stick, ContactMode::held_slip}) {
    const auto open = contact_force<double>(at_gap(1e-4), kStretch, params(), mode);
    EXPECT_EQ(open.normal_force, 0.0);
    EXPECT_EQ(open.force_i.dot(at_gap(1e-4).normal), 0.0) << "no force along n on an open held contact";
    // Continuous at h = 0: just closed, the spring is small and repulsive.
    const auto closed = contact_force<double>(at_gap(-1e-9), kStretch, params(), mode);
    EXPECT_GT(closed.normal_force, 0.0);
    EXPECT_LT(closed.normal_force, 1e-4);
  }
}

TEST(HeldContactOpenGap, a_sliding_held_contact_has_no_tangential_force_once_open) {
  // The cap μ F_n is zero, not negative: the tangential force vanishes rather than reversing.
  const auto c = contact_force<double>(at_gap(1e-4), kStretch, params(), ContactMode::held_slip);
  EXPECT_EQ(c.tangential_force.norm(), 0.0);
}

TEST(HeldContactOpenGap, the_stretch_of_a_sliding_held_contact_relaxes_to_zero_not_through_it) {
  // With the cone at 0 the excess |ξ_t| − 0 relaxes on t_n: the rate along ξ_t is −|ξ_t|/t_n
  // (no relative motion here). A negative cone would drive it past zero, faster.
  const auto g = at_gap(1e-4);
  const Vec3 rate = stretch_rate<double>(g, kStretch, Vec3::Zero(), Vec3::Zero(), params(), ContactMode::held_slip);
  EXPECT_NEAR(rate.dot(kStretch.normalized()), -kStretch.norm() / params().relaxation_time, 1e-12);
}

TEST(HeldContactOpenGap, the_rolling_cap_of_a_held_contact_is_zero_once_open) {
  const CoulombRollingLaw law;
  HistoryT<double, 6> history;
  history << kStretch, Vec3(0, 0, 1e-4);
  const auto g = at_gap(1e-4);
  const auto c = law.force<double>(g, history, params(), ContactMode::held_stick);
  EXPECT_EQ(c.normal_force, 0.0);
  EXPECT_TRUE(c.torque_i.allFinite() && c.torque_j.allFinite());  // the cap 0 scales a nonzero spring
  PairVelocityT<double> v = PairVelocityT<double>::Zero();
  const HistoryT<double, 6> r = law.rate<double>(g, true, history, v, 0.0, params(), ContactMode::held_stick);
  const Vec3 zeta = history.tail<3>();
  EXPECT_NEAR(r.tail<3>().dot(zeta.normalized()), -zeta.norm() / params().relaxation_time, 1e-12);
}
