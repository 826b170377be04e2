// The rolling-friction law against hand-derived values: the rolling spring acts by equal
// and opposite torques only, its cap is μ_r F_n, its rate is the rolling velocity, the
// torques are work-conjugate to it, and the sliding part is the Coulomb law's.
#include <gtest/gtest.h>

#include "oobleck/contacts/contact_laws.hpp"

using namespace oobleck;

namespace {
ContactParameters params() { return {1e4, 5e3, 0.5, 1e-3}; }
CoulombRollingLaw rolling(double kr = 2e3, double mu_r = 0.1) {
  return CoulombRollingLaw(LawValues{{"kr", kr}, {"mu_r", mu_r}});
}
PairGeometry overlapping(double overlap, double ai, double aj, Vec3 n = Vec3::UnitX()) {
  return make_pair_geometry<double>((ai + aj - overlap) * n.normalized(), ai, aj);
}
HistoryT<double, 6> history(const Vec3& stretch, const Vec3& zeta) {
  HistoryT<double, 6> h;
  h << stretch, zeta;
  return h;
}
}  // namespace

TEST(CoulombRolling, equal_spheres_get_equal_and_opposite_torques_and_no_force) {
  // a_i = a_j = 1, n = x̂, overlap 0.02: F_n = k_n ā δ = 1e4 · 1 · 0.02 = 200, cap μ_r F_n = 20.
  // ζ = 1e-3 ẑ: F_r = k_r ā ζ = 2e3 · 1e-3 ẑ = 2 ẑ; arm 2 a_ij = 1: T_i = x̂ × 2ẑ = −2 ŷ, T_j = +2 ŷ.
  const auto g = overlapping(0.02, 1.0, 1.0);
  const auto c = rolling().force<double>(g, history(Vec3::Zero(), Vec3(0, 0, 1e-3)), params(), ContactMode::automatic);
  EXPECT_NEAR((c.force_i - Vec3(-200, 0, 0)).norm(), 0.0, 1e-12);  // the normal spring only
  EXPECT_NEAR((c.torque_i - Vec3(0, -2, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((c.torque_j - Vec3(0, 2, 0)).norm(), 0.0, 1e-12);
  EXPECT_FALSE(c.rolling_capped);
  EXPECT_FALSE(c.sliding);
  // The part of ζ along n does not count.
  const auto along =
      rolling().force<double>(g, history(Vec3::Zero(), Vec3(5e-4, 0, 1e-3)), params(), ContactMode::automatic);
  EXPECT_NEAR((along.torque_i - c.torque_i).norm(), 0.0, 1e-12);
}

TEST(CoulombRolling, rolling_adds_no_force_and_balanced_torques_to_the_coulomb_law_for_unequal_spheres) {
  // a_i = 1, a_j = 1.4: ā = 1.2, 2 a_ij = 2.8/2.4. ζ = 1e-3 ŷ: F_r = 2e3 · 1.2 · 1e-3 ŷ = 2.4 ŷ,
  // T_i = (2.8/2.4) x̂ × 2.4 ŷ = 2.8 ẑ = −T_j, on top of the Coulomb torques of the stretch.
  const auto g = overlapping(0.01, 1.0, 1.4);
  const Vec3 stretch(0, 1e-4, -2e-4);
  const auto with = rolling().force<double>(g, history(stretch, Vec3(0, 1e-3, 0)), params(), ContactMode::automatic);
  const auto without = CoulombLaw().force<double>(g, stretch, params(), ContactMode::automatic);
  EXPECT_EQ(with.force_i, without.force_i);
  EXPECT_EQ(with.tangential_force, without.tangential_force);
  const Vec3 rolling_i = with.torque_i - without.torque_i, rolling_j = with.torque_j - without.torque_j;
  EXPECT_NEAR((rolling_i - Vec3(0, 0, 2.8)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((rolling_i + rolling_j).norm(), 0.0, 1e-15);  // torque balance
}

TEST(CoulombRolling, rolling_force_is_capped_at_mu_r_times_the_normal_force) {
  // F_n = 1e4 · 1.2 · 0.01 = 120, cap 0.1 · 120 = 12 < k_r ā |ζ| = 2e3 · 1.2 · 0.05√2 ≈ 170.
  const auto g = overlapping(0.01, 1.0, 1.4);
  const Vec3 zeta(0, 0.05, 0.05);
  const auto c = rolling().force<double>(g, history(Vec3::Zero(), zeta), params(), ContactMode::automatic);
  EXPECT_TRUE(c.rolling_capped);
  const double arm = 2 * 1.4 / 2.4;
  EXPECT_NEAR(c.torque_i.norm() / arm, 12.0, 1e-12);  // |F_r| = μ_r F_n
  EXPECT_NEAR(c.torque_i.normalized().dot(Vec3::UnitX().cross(zeta).normalized()), 1.0, 1e-14);
  // Just below the cap it is the spring: |ζ| = 0.99 · 12 / (k_r ā).
  const Vec3 below(0, 0.99 * 12 / (2e3 * 1.2), 0);
  const auto b = rolling().force<double>(g, history(Vec3::Zero(), below), params(), ContactMode::automatic);
  EXPECT_FALSE(b.rolling_capped);
  EXPECT_NEAR(b.torque_i.norm() / arm, 0.99 * 12, 1e-12);
  // Out of contact: nothing.
  const auto apart = make_pair_geometry<double>(Vec3(2.5, 0, 0), 1.0, 1.4);
  const auto none = rolling().force<double>(apart, history(Vec3::Zero(), zeta), params(), ContactMode::automatic);
  EXPECT_EQ(none.torque_i.norm(), 0.0);
}

TEST(CoulombRolling, displacement_rate_is_the_rolling_velocity_and_the_torques_are_its_work_conjugate) {
  // Ω_j − Ω_i = ω ŷ, n = x̂, no translation, no shear: v_r = 2 a_ij ω ŷ × x̂ = −2 a_ij ω ẑ.
  const auto g = overlapping(0.01, 1.0, 1.4);
  const double omega = 0.3, arm = 2 * 1.4 / 2.4;
  PairVelocityT<double> v = PairVelocityT<double>::Zero();
  v.segment<3>(3) = Vec3(0, 0.1, 0);          // Ω_i
  v.segment<3>(9) = Vec3(0, 0.1 + omega, 0);  // Ω_j
  const Vec3 zeta(0, 1e-4, 2e-4);
  const auto law = rolling();
  const auto rate = law.rate<double>(g, true, history(Vec3::Zero(), zeta), v, 0.0, params(), ContactMode::automatic);
  EXPECT_NEAR((Vec3(rate.tail<3>()) - Vec3(0, 0, -arm * omega)).norm(), 0.0, 1e-15);
  // The stretch part is the Coulomb law's rate.
  const Vec3 coulomb = CoulombLaw().rate<double>(g, true, Vec3::Zero(), v, 0.0, params(), ContactMode::automatic);
  EXPECT_EQ(Vec3(rate.head<3>()), coulomb);
  // Power of the rolling torques T_i·Ω_i + T_j·Ω_j = −F_r·v_r (F_r = k_r ā ζ, below the cap).
  const auto c = law.force<double>(g, history(Vec3::Zero(), zeta), params(), ContactMode::automatic);
  const Vec3 fr = 2e3 * 1.2 * zeta;
  const double power = c.torque_i.dot(Vec3(v.segment<3>(3))) + c.torque_j.dot(Vec3(v.segment<3>(9)));
  EXPECT_NEAR(power, -fr.dot(Vec3(rate.tail<3>())), 1e-15);
  // Out of contact ζ decays on t_n.
  const auto apart = law.rate<double>(g, false, history(Vec3::Zero(), zeta), v, 0.0, params(), ContactMode::automatic);
  EXPECT_NEAR((Vec3(apart.tail<3>()) + zeta / 1e-3).norm(), 0.0, 1e-12);
}

TEST(CoulombRolling, capped_displacement_does_not_grow_outwards_and_relaxes_onto_its_cone) {
  const auto g = overlapping(0.01, 1.0, 1.0);  // cone μ_r k_n (−h)/k_r = 0.1 · 1e4 · 0.01 / 2e3 = 5e-3
  const auto law = rolling();
  EXPECT_NEAR(law.rolling_cone(g.gap, params()), 5e-3, 1e-15);
  PairVelocityT<double> v = PairVelocityT<double>::Zero();
  v.segment<3>(9) = Vec3(0, 0, -1.0);  // v_r = 2 a_ij (−ẑ) × x̂ = −ŷ
  const double cone = law.rolling_cone(g.gap, params());
  // Beyond the cone with v_r pointing outwards: the outward part is removed and the excess
  // 0.2 cone relaxes in t_n: rate = 0.2 cone / t_n back along −ζ.
  const Vec3 outward(0, -1.2 * cone, 0);
  const auto out = law.rate<double>(g, true, history(Vec3::Zero(), outward), v, 0.0, params(), ContactMode::automatic);
  EXPECT_NEAR((Vec3(out.tail<3>()) - Vec3(0, 0.2 * cone / 1e-3, 0)).norm(), 0.0, 1e-12);
  // Beyond the cone with v_r pointing inwards: kept, plus the same relaxation.
  const auto in = law.rate<double>(g, true, history(Vec3::Zero(), -outward), v, 0.0, params(), ContactMode::automatic);
  EXPECT_NEAR((Vec3(in.tail<3>()) - Vec3(0, -1.0 - 0.2 * cone / 1e-3, 0)).norm(), 0.0, 1e-12);
  // Inside the cone the rate is v_r itself.
  const auto inside =
      law.rate<double>(g, true, history(Vec3::Zero(), 0.5 * outward), v, 0.0, params(), ContactMode::automatic);
  EXPECT_NEAR((Vec3(inside.tail<3>()) - Vec3(0, -1.0, 0)).norm(), 0.0, 1e-15);
}

TEST(CoulombRolling, projection_puts_both_vectors_on_their_cones_and_drops_them_out_of_contact) {
  const auto g = overlapping(0.01, 1.0, 1.0);
  const auto law = rolling();
  double h[6] = {0.3, 1.0, 0, 0.2, 0, 1.0};
  law.project(g, h, params());
  const Vec3 stretch(h), zeta(h + 3);
  EXPECT_NEAR(stretch.norm(), params().cone(g.gap), 1e-15);
  EXPECT_NEAR(zeta.norm(), law.rolling_cone(g.gap, params()), 1e-15);
  EXPECT_NEAR(zeta.dot(g.normal), 0.0, 1e-18);
  const auto apart = make_pair_geometry<double>(Vec3(2.1, 0, 0), 1.0, 1.0);
  double k[6] = {0.3, 1.0, 0, 0.2, 0, 1.0};
  law.project(apart, k, params());
  for (double x : k) EXPECT_EQ(x, 0.0);
}
