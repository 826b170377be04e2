// The Coulomb law's slip → stick decision, held (step-through, fixed-step) and located (exact
// events): a sliding contact sticks again when its raw slip turns inward only if its stretch is
// inside the cone. A stretch still beyond it (relaxing onto a cone that shrank) slides on, else
// the stuck spring would pull harder than μ F_n (and step-through alternated stick and slip at
// every step end; exact events never released the stick).
#include <gtest/gtest.h>

#include "oobleck/contacts/coulomb.hpp"

using namespace oobleck;

namespace {
ContactParameters params() { return {1e4, 5e3, 0.5, 1e-3}; }
// Spheres of radii 1 and 1.4 along x, overlapping by 1e-4: the cone μ k_n |h| / k_t is 1e-4.
PairGeometry pressed() { return make_pair_geometry<double>(Vec3(2.4 - 1e-4, 0, 0), 1.0, 1.4); }
double cone() { return params().cone(pressed().gap); }
// Sphere j moving along ±y relative to i, no rotation, no imposed flow: the raw slip is ±y.
PairVelocityT<double> slipping(double vy) {
  PairVelocityT<double> v = PairVelocityT<double>::Zero();
  v(7) = vy;
  return v;
}
const PairVelocityT<double> kInward = slipping(-1.0), kOutward = slipping(1.0);  // the stretch is along +y
Vec3 stretch(double times_cone) { return Vec3(0, times_cone * cone(), 0); }

ContactMode held_after_slip(double times_cone, const PairVelocityT<double>& v) {
  const Vec3 xi = stretch(times_cone);
  return coulomb_held_mode(pressed(), xi.data(), ContactMode::held_slip, &v, 0.0, params());
}
double slip_root(double times_cone, const PairVelocityT<double>& v, const ContactParameters& p = params()) {
  const Vec3 xi = stretch(times_cone);
  return coulomb_friction_root(pressed(), xi.data(), ContactMode::slip, v, 0.0, p);
}
}  // namespace

TEST(StickSlipDecision, a_held_sliding_contact_whose_slip_reverses_inside_the_cone_sticks) {
  EXPECT_EQ(held_after_slip(0.5, kInward), ContactMode::held_stick);
  // The fixed-step projection leaves the stretch on the cone to round-off: that sticks too.
  EXPECT_EQ(held_after_slip(1.0 + 1e-12, kInward), ContactMode::held_stick);
}

TEST(StickSlipDecision, a_held_sliding_contact_beyond_the_cone_slides_on_while_it_winds_back) {
  EXPECT_EQ(held_after_slip(2.0, kInward), ContactMode::held_slip);
  EXPECT_EQ(held_after_slip(1.0 + 1e-4, kInward), ContactMode::held_slip);
  EXPECT_EQ(held_after_slip(2.0, kOutward), ContactMode::held_slip);
  EXPECT_EQ(held_after_slip(0.5, kOutward), ContactMode::held_slip);
}

TEST(StickSlipDecision, the_exact_slip_root_turns_positive_only_for_an_inward_slip_inside_the_cone) {
  // The root convention: negative while sliding, a crossing to positive is the switch to stick.
  EXPECT_GT(slip_root(0.5, kInward), 0.0);
  EXPECT_LT(slip_root(2.0, kInward), 0.0) << "beyond the cone a reversed slip must not stick";
  EXPECT_LT(slip_root(0.5, kOutward), 0.0);
  // On the cone (as just projected at stick → slip) the root starts negative, not at zero.
  EXPECT_LT(slip_root(1.0, kInward), 0.0);
}

TEST(StickSlipDecision, a_frictionless_contact_slides_for_ever) {
  ContactParameters p = params();
  p.mu = 0;
  EXPECT_LT(slip_root(0.5, kInward, p), 0.0);
}
