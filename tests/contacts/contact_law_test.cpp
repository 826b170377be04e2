// Contact springs, the Coulomb cap, torques and the stretch rate of the contact law.
#include <gtest/gtest.h>

#include <cmath>

#include "oobleck/contacts/coulomb.hpp"

using namespace oobleck;

namespace {
ContactParameters params() { return {1e4, 5e3, 0.5, 1e-3}; }
PairGeometry overlapping(double overlap, double ai = 1.0, double aj = 1.4, Vec3 n = Vec3::UnitX()) {
  return make_pair_geometry<double>((ai + aj - overlap) * n.normalized(), ai, aj);
}
}  // namespace

TEST(ContactLaw, normal_spring_is_kn_mean_radius_times_overlap_and_repulsive) {
  const auto g = overlapping(0.02);
  const auto c = contact_force<double>(g, Vec3::Zero(), params());
  EXPECT_NEAR(c.normal_force, 1e4 * 1.2 * 0.02, 1e-9);
  EXPECT_NEAR((c.force_i + c.normal_force * g.normal).norm(), 0.0, 1e-12);  // along −n on i
  EXPECT_EQ(c.tangential_force.norm(), 0.0);
}

TEST(ContactLaw, no_force_without_overlap_and_the_switch_is_at_zero_gap) {
  const auto apart = make_pair_geometry<double>(Vec3(2.4 + 1e-12, 0, 0), 1.0, 1.4);
  EXPECT_EQ(contact_force<double>(apart, Vec3(0, 1e-3, 0), params()).force_i.norm(), 0.0);
  const auto touching = make_pair_geometry<double>(Vec3(2.4 - 1e-12, 0, 0), 1.0, 1.4);
  EXPECT_TRUE(touching.in_contact());
  EXPECT_FALSE(apart.in_contact());
}

TEST(ContactLaw, tangential_spring_uses_only_the_tangential_stretch) {
  const auto g = overlapping(0.02);
  const Vec3 stretch(5e-4, 1e-4, 0);  // x is along n: ignored
  const auto c = contact_force<double>(g, stretch, params());
  EXPECT_NEAR((c.tangential_force - 5e3 * 1.2 * Vec3(0, 1e-4, 0)).norm(), 0.0, 1e-12);
  EXPECT_FALSE(c.sliding);
}

TEST(ContactLaw, coulomb_cap_limits_tangential_force_to_mu_normal_force) {
  const auto g = overlapping(0.01);
  const auto c = contact_force<double>(g, Vec3(0, 0.1, 0.1), params());
  EXPECT_TRUE(c.sliding);
  EXPECT_NEAR(c.tangential_force.norm(), 0.5 * c.normal_force, 1e-12);
  EXPECT_NEAR(c.tangential_force.normalized().dot(Vec3(0, 1, 1).normalized()), 1.0, 1e-14);
}

TEST(ContactLaw, torques_are_radius_times_normal_cross_tangential_force) {
  const auto g = overlapping(0.01, 1.0, 1.4, Vec3(1, 1, 0));
  const auto c = contact_force<double>(g, Vec3(0, 0, 1e-4), params());
  EXPECT_NEAR((c.torque_i - 1.0 * g.normal.cross(c.tangential_force)).norm(), 0.0, 1e-14);
  EXPECT_NEAR((c.torque_j - 1.4 * g.normal.cross(c.tangential_force)).norm(), 0.0, 1e-14);
}

TEST(ContactLaw, stretch_grows_with_tangential_surface_velocity_and_stays_tangent) {
  const auto g = overlapping(0.01);  // n = x
  const Vec3 relative(0.3, 0.2, 0), rotation(0, 0, 0.05);
  const Vec3 rate = stretch_rate<double>(g, Vec3::Zero(), relative, rotation, params());
  // slip = Δv − (a_iΩ_i + a_jΩ_j) × n; tangential part only.
  const Vec3 slip = relative - rotation.cross(g.normal);
  EXPECT_NEAR((rate - (slip - g.normal * g.normal.dot(slip))).norm(), 0.0, 1e-15);
  // With a stretch and a turning normal, ξ·n stays constant.
  const Vec3 stretch(0, 1e-4, 0);
  const Vec3 r2 = raw_stretch_rate<double>(g, stretch, Vec3(0, 0.7, 0), Vec3::Zero());
  const Vec3 ndot = Vec3(0, 0.7, 0) / g.distance;
  EXPECT_NEAR(r2.dot(g.normal) + stretch.dot(ndot), 0.0, 1e-15);
}

TEST(ContactLaw, sliding_stretch_does_not_grow_outwards_and_relaxes_to_the_cone) {
  ContactParameters p = params();
  const auto g = overlapping(0.01);
  const double cone = p.cone(g.gap);
  EXPECT_NEAR(cone, 0.5 * 1e4 * 0.01 / 5e3, 1e-15);
  const Vec3 on_cone(0, cone, 0);
  const Vec3 outward = stretch_rate<double>(g, on_cone, Vec3(0, 1.0, 0), Vec3::Zero(), p);
  EXPECT_NEAR(outward.y(), 0.0, 1e-12);
  const Vec3 inward = stretch_rate<double>(g, on_cone, Vec3(0, -1.0, 0), Vec3::Zero(), p);
  EXPECT_NEAR(inward.y(), -1.0, 1e-12);  // reversal sticks at once
  const Vec3 beyond(0, 2 * cone, 0);
  const Vec3 relax = stretch_rate<double>(g, beyond, Vec3::Zero(), Vec3::Zero(), p);
  EXPECT_NEAR(relax.y(), -cone / p.relaxation_time, 1e-9);
}

TEST(ContactLaw, projection_puts_the_stretch_on_the_cone_and_drops_it_out_of_contact) {
  ContactParameters p = params();
  const auto g = overlapping(0.01);
  const Vec3 projected = project_stretch(g, Vec3(0.3, 1.0, 0), p);
  EXPECT_NEAR(projected.x(), 0.0, 1e-15);
  EXPECT_NEAR(projected.norm(), p.cone(g.gap), 1e-15);
  const auto apart = make_pair_geometry<double>(Vec3(2.5, 0, 0), 1.0, 1.4);
  EXPECT_EQ(project_stretch(apart, Vec3(0, 1, 0), p).norm(), 0.0);
}

TEST(ContactLaw, dashpot_coefficient_is_lfdems_squeeze_geometry_times_4_kn_relaxation_time) {
  // Equal spheres: k_n a t_n. Radii 1 and 1.4: 4 k_n t_n a_i g1(λ), g1 = 2λ²/(1+λ)³ (X^A's leading
  // term, Jeffrey & Onishi 1984), = 8 k_n t_n a_i² a_j²/(a_i+a_j)³ = 1.1343 k_n t_n (LF_DEM's).
  EXPECT_NEAR(params().dashpot(1.0, 1.0), 1e4 * 1.0 * 1e-3, 1e-12);
  EXPECT_NEAR(params().dashpot(1.4, 1.4), 1e4 * 1.4 * 1e-3, 1e-12);
  const double lambda = 1.4, g1 = 2 * lambda * lambda / std::pow(1 + lambda, 3);
  EXPECT_NEAR(params().dashpot(1.0, 1.4), 4 * 1e4 * 1e-3 * 1.0 * g1, 1e-12);
  EXPECT_NEAR(params().dashpot(1.4, 1.0), params().dashpot(1.0, 1.4), 1e-12);
  EXPECT_NEAR(params().dashpot(1.0, 1.4), 1e4 * 1e-3 * 1.1342593, 1e-6);
}
