// The Coulomb law's stick/slip decision, held (step-through, fixed-step) and located (exact
// events), in both sliding models (docs/model.md):
// - the cone model (default, the sweeping process): a sliding contact sticks again when its slip
//   rate λ = ξ̂·ξ̇_raw − ṙ turns negative (its slip reverses, or the cone grows past it), and its
//   stretch moves with the cone (radial rate ṙ);
// - the relaxed model: it sticks when its raw slip turns inward only if its stretch is inside
//   the cone; a stretch still beyond it (relaxing onto a cone that shrank) slides on, else the
//   stuck spring would pull harder than μ F_n.
#include <gtest/gtest.h>

#include "oobleck/contacts/coulomb.hpp"

using namespace oobleck;

namespace {
// The relaxed model (its tests below); cone() is the cone model (μ k_n / k_t = 1).
ContactParameters params() { return {1e4, 5e3, 0.5, 1e-3, false}; }
ContactParameters cone_model() { return {1e4, 5e3, 0.5, 1e-3, true}; }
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

ContactMode held_after_slip(double times_cone, const PairVelocityT<double>& v, const ContactParameters& p = params()) {
  const Vec3 xi = stretch(times_cone);
  return coulomb_held_mode(pressed(), xi.data(), ContactMode::held_slip, &v, 0.0, p);
}
double slip_root(double times_cone, const PairVelocityT<double>& v, const ContactParameters& p = params()) {
  const Vec3 xi = stretch(times_cone);
  return coulomb_friction_root(pressed(), xi.data(), ContactMode::slip, v, 0.0, p);
}
}  // namespace

TEST(StickSlipDecision, relaxed_a_held_sliding_contact_whose_slip_reverses_inside_the_cone_sticks) {
  EXPECT_EQ(held_after_slip(0.5, kInward), ContactMode::held_stick);
  // The fixed-step projection leaves the stretch on the cone to round-off: that sticks too.
  EXPECT_EQ(held_after_slip(1.0 + 1e-12, kInward), ContactMode::held_stick);
}

TEST(StickSlipDecision, relaxed_a_held_sliding_contact_beyond_the_cone_slides_on_while_it_winds_back) {
  EXPECT_EQ(held_after_slip(2.0, kInward), ContactMode::held_slip);
  EXPECT_EQ(held_after_slip(1.0 + 1e-4, kInward), ContactMode::held_slip);
  EXPECT_EQ(held_after_slip(2.0, kOutward), ContactMode::held_slip);
  EXPECT_EQ(held_after_slip(0.5, kOutward), ContactMode::held_slip);
}

TEST(StickSlipDecision, relaxed_the_exact_slip_root_turns_positive_only_for_an_inward_slip_inside_the_cone) {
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

namespace {
// Sphere j slipping along +y at `slip` while approaching i along x at `closing` (the gap closes,
// so the cone grows at ṙ = (μ k_n / k_t) closing = closing).
PairVelocityT<double> slipping_closing(double slip, double closing) {
  PairVelocityT<double> v = slipping(slip);
  v(6) = -closing;
  return v;
}
}  // namespace

TEST(StickSlipDecision, cone_a_sliding_contact_that_the_growing_cone_outruns_sticks) {
  // λ = 1 − 2 < 0: the cone leaves the stretch inside although the raw slip still points out.
  const PairVelocityT<double> v = slipping_closing(1.0, 2.0);
  EXPECT_EQ(held_after_slip(1.0, v, cone_model()), ContactMode::held_stick);
  EXPECT_EQ(held_after_slip(1.0, v, params()), ContactMode::held_slip) << "the relaxed model slides on";
  EXPECT_GT(slip_root(1.0, v, cone_model()), 0.0);
  // λ = 3 − 2 > 0: it slides on.
  EXPECT_EQ(held_after_slip(1.0, slipping_closing(3.0, 2.0), cone_model()), ContactMode::held_slip);
  EXPECT_LT(slip_root(1.0, slipping_closing(3.0, 2.0), cone_model()), 0.0);
}

TEST(StickSlipDecision, cone_a_reversal_sticks_on_the_cone_within_the_integration_drift) {
  // BDF keeps the stretch on the cone only to its error: a reversed slip sticks there.
  EXPECT_EQ(held_after_slip(1.0 + 1e-6, kInward, cone_model()), ContactMode::held_stick);
  EXPECT_GT(slip_root(1.0 + 1e-6, kInward, cone_model()), 0.0);
}

TEST(StickSlipDecision, cone_a_stuck_stretch_at_the_cone_slides_only_when_it_moves_outwards) {
  const ContactParameters p = cone_model();
  const auto held_after_stick = [&](double times_cone, const PairVelocityT<double>& v) {
    const Vec3 xi = stretch(times_cone);
    return coulomb_held_mode(pressed(), xi.data(), ContactMode::held_stick, &v, 0.0, p);
  };
  const auto stick_root = [&](double times_cone, const PairVelocityT<double>& v) {
    const Vec3 xi = stretch(times_cone);
    return coulomb_friction_root(pressed(), xi.data(), ContactMode::stick, v, 0.0, p);
  };
  EXPECT_EQ(held_after_stick(1.0 + 1e-6, kOutward), ContactMode::held_slip);
  EXPECT_EQ(held_after_stick(1.0 + 1e-6, slipping_closing(1.0, 2.0)), ContactMode::held_stick);
  EXPECT_EQ(held_after_stick(0.5, kOutward), ContactMode::held_stick) << "inside the cone it sticks";
  EXPECT_LT(stick_root(1.0 + 1e-6, kOutward), 0.0);
  EXPECT_GT(stick_root(1.0 + 1e-6, kInward), 0.0) << "a stick a drift beyond the cone holds while it winds back";
  EXPECT_GT(stick_root(0.5, kOutward), 0.0);
}

TEST(StickSlipDecision, cone_a_sliding_stretch_moves_with_the_cone) {
  // On the cone the radial rate is ṙ (closing: grows; opening: shrinks), the slip along it is
  // removed, and the relaxed model's radial rate is zero there.
  const PairGeometry g = pressed();
  const Vec3 xi = stretch(1.0);
  for (const double closing : {2.0, -0.5}) {
    const PairVelocityT<double> v = slipping_closing(1.0, closing);
    Vec3 relative, rotation;
    pair_motion<double>(g, v, 0.0, relative, rotation);
    const Vec3 cone_rate = stretch_rate<double>(g, xi, relative, rotation, cone_model(), ContactMode::held_slip);
    EXPECT_NEAR(cone_rate.y(), closing, 1e-12) << "closing " << closing;
    const Vec3 relaxed = stretch_rate<double>(g, xi, relative, rotation, params(), ContactMode::held_slip);
    EXPECT_NEAR(relaxed.y(), 0.0, 1e-12);
  }
}
