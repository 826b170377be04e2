// Physics of the pair lubrication law: PRL eq. 1 squeeze force, rigid-body invariance of
// the singular terms, symmetry, and consistency of the E∞ forcing and stresslets with
// the published G, H and M functions.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include <Eigen/Eigenvalues>

#include "oobleck/hydrodynamics/lubrication.hpp"

using namespace oobleck;
namespace jo = oobleck::jeffrey_onishi;

namespace {
LubricationParameters tangential() { return {LubricationModel::tangential, 1e-3, 0.5}; }

PairResistance resistance_at(const Vec3& n, double ai, double aj, double gap, LubricationParameters p = tangential()) {
  const PairGeometry g = make_pair_geometry<double>((ai + aj + gap) * n, ai, aj);
  return pair_resistance(g, p, 0.0, false);
}

Vec3 random_unit(std::mt19937& rng) {
  std::normal_distribution<double> d;
  Vec3 v(d(rng), d(rng), d(rng));
  return v.normalized();
}

double max_coefficient(const PairResistance& c) {
  return std::max({std::abs(c.squeeze), std::abs(c.shear), std::abs(c.coupling_i), std::abs(c.coupling_j),
                   std::abs(c.rotation_i), std::abs(c.rotation_j), std::abs(c.rotation_ij)});
}
}  // namespace

TEST(Lubrication, squeeze_force_of_equal_spheres_is_prl_eq1_to_roundoff) {
  // F = (3π/2) η0 a² V / (h + δ) for a = 1 (ξ = h), along the line of centres.
  const double eta0 = solvent_viscosity, delta = 1e-3;
  for (double h : {1e-4, 1e-3, 0.01, 0.1, 0.4}) {
    const Vec3 n(0, 0, 1);
    const PairResistance c = resistance_at(n, 1.0, 1.0, h);
    const double approach = 0.37;
    Vec12T<double> v = Vec12T<double>::Zero();
    v.segment<3>(6) = -approach * n;  // j moves towards i
    const Vec12T<double> f = c.force(v);
    const double expected = 1.5 * std::numbers::pi * eta0 / (h + delta) * approach;
    // Round-off: the gap is |r| − 2, known to ~ε·2, amplified by 1/(h + δ).
    const double tol = expected * (1e-14 + 8e-16 / (h + delta));
    EXPECT_NEAR(f.head<3>().dot(-n), expected, tol) << "h = " << h;
    EXPECT_NEAR(f.segment<3>(6).dot(n), expected, tol);
    EXPECT_NEAR((f.head<3>() + f.segment<3>(6)).norm(), 0.0, 1e-13 * expected);
  }
}

TEST(Lubrication, squeeze_force_of_unequal_spheres_is_6pi_mu_reduced_radius_squared_over_gap) {
  // Leading squeeze: F = 6πμ (a1a2/(a1+a2))² V / h, regularized in the reduced gap.
  const double ai = 1.0, aj = 1.4, h = 2e-3, delta = 1e-3;
  const PairResistance c = resistance_at(Vec3::UnitX(), ai, aj, h);
  const double xi = 2 * h / (ai + aj);
  const double reduced = ai * aj / (ai + aj);
  const double expected = reduced * reduced / (0.5 * (ai + aj)) / (xi + delta);  // 6πμ = 1
  EXPECT_NEAR(c.squeeze, expected, expected * (1e-14 + 1e-15 * (ai + aj) / (xi + delta)));
}

TEST(Lubrication, rigid_body_motion_of_a_pair_meets_no_singular_resistance) {
  std::mt19937 rng(3);
  for (double aj : {1.0, 1.4, 1 / 1.4}) {
    for (int trial = 0; trial < 5; ++trial) {
      const double ai = 1.0;
      const Vec3 n = random_unit(rng);
      const PairResistance c = resistance_at(n, ai, aj, 1e-3);
      const double scale = max_coefficient(c);
      const Vec3 u = random_unit(rng), w = random_unit(rng);
      Vec12T<double> translation;
      translation << u, Vec3::Zero(), u, Vec3::Zero();
      EXPECT_LT(c.force(translation).norm(), 1e-13 * scale);
      // Rigid rotation about i's centre at JO's separation a_i + a_j.
      Vec12T<double> rotation;
      rotation << Vec3::Zero(), w, w.cross((ai + aj) * n), w;
      EXPECT_LT(c.force(rotation).norm(), 1e-12 * scale) << "aj = " << aj;
      const Mat3 zero_strain = Mat3::Zero();
      EXPECT_LT(c.stresslet(translation, zero_strain).norm(), 1e-13 * scale);
      EXPECT_LT(c.stresslet(rotation, zero_strain).norm(), 1e-12 * scale) << "aj = " << aj;
    }
  }
}

TEST(Lubrication, pair_matrix_is_symmetric_and_positive_semidefinite) {
  std::mt19937 rng(5);
  for (double aj : {1.0, 1.4}) {
    for (double h : {1e-5, 1e-3, 0.2}) {
      const PairResistance c = resistance_at(random_unit(rng), 1.0, aj, h);
      Mat6T<double> ii, ij, jj;
      c.blocks(ii, ij, jj);
      Eigen::Matrix<double, 12, 12> r;
      r << ii, ij, ij.transpose(), jj;
      EXPECT_EQ((r - r.transpose()).norm(), 0.0);
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 12, 12>> es(r);
      EXPECT_GT(es.eigenvalues().minCoeff(), -1e-12 * es.eigenvalues().maxCoeff());
    }
  }
}

TEST(Lubrication, strain_forcing_equals_the_reciprocal_of_published_g_and_h) {
  // Force from E∞ on sphere 1: (G_11 + G_21)ᵀ : E, torque: (H_11 + H_21)ᵀ : E
  // (reciprocal theorem), with G normalized by 4πμa_α² and H by 8πμa_α³.
  std::mt19937 rng(7);
  for (double aj : {1.0, 1.4, 1 / 1.4}) {
    const double ai = 1.0, l = aj / ai, h = 4e-3;
    const Vec3 n = random_unit(rng);
    const PairResistance c = resistance_at(n, ai, aj, h);
    Mat3 e = Mat3::Random();
    e = 0.5 * (e + e.transpose());
    e -= e.trace() / 3 * Mat3::Identity();
    const Vec12T<double> f = c.strain_forcing(e, (ai + aj + h) * n);
    const double xi = 2 * h / (ai + aj);
    const double inv = 1 / (xi + 1e-3), lg = std::log(1 / (xi + 1e-3));
    const double g_normal = 2.0 / 3 * (ai * ai * jo::xg11(l) + aj * aj * jo::xg21(l)) * inv;
    const double g_shear = 2.0 / 3 * (ai * ai * jo::yg11(l) + aj * aj * jo::yg21(l)) * lg;
    const Vec3 en = e * n;
    const Vec3 expected_force = g_normal * n.dot(en) * n + 2 * g_shear * (en - n * n.dot(en));
    EXPECT_NEAR((f.head<3>() - expected_force).norm(), 0.0, 1e-12 * expected_force.norm()) << aj;
    const double h_sum = 4.0 / 3 * (std::pow(ai, 3) * jo::yh11(l) + std::pow(aj, 3) * jo::yh21(l)) * lg;
    const Vec3 expected_torque = 2 * h_sum * n.cross(en);
    EXPECT_NEAR((f.segment<3>(3) - expected_torque).norm(), 0.0, 1e-12 * expected_torque.norm()) << aj;
  }
}

TEST(Lubrication, strain_stresslet_equals_published_m_functions) {
  // S : from E∞ alone = Σ_β M_αβ : E with X^M (squeeze) and Y^M (shear), (20/3)πμa_α³.
  std::mt19937 rng(11);
  for (double aj : {1.0, 1.4, 1 / 1.4}) {
    const double ai = 1.0, l = aj / ai, h = 2e-3;
    const Vec3 n = random_unit(rng);
    const PairResistance c = resistance_at(n, ai, aj, h);
    Mat3 e = Mat3::Random();
    e = 0.5 * (e + e.transpose());
    e -= e.trace() / 3 * Mat3::Identity();
    const Mat3 s = c.stresslet(Vec12T<double>::Zero(), e);
    const double xi = 2 * h / (ai + aj);
    const double inv = 1 / (xi + 1e-3), lg = std::log(1 / (xi + 1e-3));
    const double m_norm_i = 10.0 / 9 * std::pow(ai, 3), m_norm_j = 10.0 / 9 * std::pow(aj, 3);
    const double xm = (m_norm_i * (jo::xm11(l) + jo::xm12(l)) + m_norm_j * (jo::xm22(l) + jo::xm21(l))) * inv;
    const double ym = (m_norm_i * (jo::ym11(l) + jo::ym12(l)) + m_norm_j * (jo::ym22(l) + jo::ym21(l))) * lg;
    const Mat3 nn = n * n.transpose();
    const Vec3 en = e * n;
    const double nen = n.dot(en);
    const Mat3 d0 = 1.5 * (nn - Mat3::Identity() / 3) * nen;
    const Mat3 d1 = n * en.transpose() + en * n.transpose() - 2 * nn * nen;
    const Mat3 expected = xm * d0 + ym * d1;
    EXPECT_NEAR((s - expected).norm(), 0.0, 1e-12 * expected.norm()) << aj;
  }
}

TEST(Lubrication, regularization_and_range_cutoff) {
  const Vec3 n = Vec3::UnitZ();
  // Beyond max_gap the pair is inactive; the log terms vanish where ξ + δ > 1.
  EXPECT_FALSE(resistance_at(n, 1, 1, 0.51).active);
  EXPECT_TRUE(resistance_at(n, 1, 1, 0.49).active);
  LubricationParameters wide = tangential();
  wide.max_gap = 2.0;
  const PairResistance far = resistance_at(n, 1, 1, 1.2, wide);
  EXPECT_TRUE(far.active);
  EXPECT_EQ(far.shear, 0.0);
  EXPECT_GT(far.squeeze, 0.0);
  // At zero gap the squeeze is 1/δ.
  const PairResistance touching = resistance_at(n, 1, 1, 0.0);
  EXPECT_NEAR(touching.squeeze, 0.25 / 1e-3, 1e-9);
  EXPECT_NEAR(touching.shear, 1.0 / 6 * std::log(1e3), 1e-12);
}

TEST(Lubrication, normal_model_keeps_only_squeeze_terms) {
  LubricationParameters p = tangential();
  p.model = LubricationModel::normal;
  const PairResistance c = resistance_at(Vec3::UnitX(), 1, 1.4, 0.01, p);
  EXPECT_GT(c.squeeze, 0);
  EXPECT_GT(c.stresslet_squeeze_i, 0);
  EXPECT_EQ(c.shear, 0);
  EXPECT_EQ(c.coupling_i, 0);
  EXPECT_EQ(c.rotation_ij, 0);
  EXPECT_EQ(c.stresslet_shear_j, 0);
  p.model = LubricationModel::none;
  EXPECT_FALSE(resistance_at(Vec3::UnitX(), 1, 1.4, 0.01, p).active);
}

TEST(Lubrication, contact_replaces_squeeze_by_the_dashpot_and_keeps_shear_at_zero_gap) {
  const PairGeometry g = make_pair_geometry<double>(Vec3(1.98, 0, 0), 1.0, 1.0);
  const PairResistance c = pair_resistance(g, tangential(), 100.0, true);
  EXPECT_EQ(c.squeeze, 0.0);
  EXPECT_EQ(c.dashpot, 100.0);
  EXPECT_EQ(c.stresslet_squeeze_i, 0.0);
  EXPECT_NEAR(c.shear, 1.0 / 6 * std::log(1e3), 1e-12);
}
