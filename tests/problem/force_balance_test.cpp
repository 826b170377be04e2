// The assembled force balance: R symmetric positive definite, Lees-Edwards invariance,
// action-reaction, the single-sphere and dilute limits, the dashpot relaxation time, and
// agreement of the KLU and CHOLMOD backends.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include <Eigen/Dense>

#include "oobleck/problem/force_balance.hpp"
#include "test_support.hpp"

using namespace oobleck;

namespace {

ModelParameters model(double kn = 1e4, double repulsion = 0.5) {
  ModelParameters m;
  m.contact = {kn, 0.5 * kn, 1.0, 1e-3};
  m.repulsion = {repulsion, 0.05};
  return m;
}

std::vector<double> flat(const std::vector<Vec3>& x) {
  std::vector<double> f;
  for (const auto& v : x) f.insert(f.end(), {v.x(), v.y(), v.z()});
  return f;
}

// A balance assembled and factorized at c with random stretches in contact.
ForceBalance assembled(const Configuration& c, const ModelParameters& m, SolverBackend b = SolverBackend::cholmod,
                       unsigned stretch_seed = 0) {
  ForceBalance fb(m, c.radii, c.box, b);
  fb.set_pairs(PairList(c.positions, c.radii, c.box, c.strain, m.lubrication.max_gap, 0.5));
  std::vector<double> stretch(3 * fb.pairs().size(), 0.0);
  if (stretch_seed) {
    std::mt19937 rng(stretch_seed);
    std::uniform_real_distribution<double> u(-1e-3, 1e-3);
    for (double& s : stretch) s = u(rng);
  }
  const auto x = flat(c.positions);
  fb.assemble(x.data(), c.strain, stretch.data());
  fb.factorize();
  return fb;
}

// A random configuration compressed so some pairs overlap (contacts) and many are close.
Configuration dense_configuration(int n, unsigned seed) {
  Configuration c = oobleck::testing::random_configuration(n, 0.3, seed);
  const double shrink = 0.8;  // φ → 0.3/0.512 ≈ 0.59: overlaps and small gaps
  c.box = Box(c.box.lx() * shrink, c.box.ly() * shrink, c.box.lz() * shrink);
  for (auto& x : c.positions) x *= shrink;
  return c;
}

Eigen::MatrixXd dense(const BlockSparseMatrix& a) {
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(a.rows(), a.rows());
  const auto& p = a.column_pointers();
  const auto& r = a.row_indices();
  for (Index64 c = 0; c < a.rows(); ++c)
    for (Index64 k = p[c]; k < p[c + 1]; ++k) d(r[k], c) = a.values()[k];
  return d;
}

}  // namespace

TEST(ForceBalance, resistance_is_symmetric_and_positive_definite_on_random_dense_configurations) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const Configuration c = dense_configuration(40, seed);
    ForceBalance fb = assembled(c, model(), SolverBackend::cholmod, seed);
    const ContactCounts counts = fb.contact_counts();
    EXPECT_GT(counts.contacts, 0) << "the test wants contacts";
    const Eigen::MatrixXd r = dense(fb.resistance());
    EXPECT_EQ((r - r.transpose()).cwiseAbs().maxCoeff(), 0.0);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(r, Eigen::EigenvaluesOnly);
    EXPECT_GT(es.eigenvalues().minCoeff(), 0.0);
  }
}

TEST(ForceBalance, pair_forces_obey_action_reaction) {
  const Configuration c = dense_configuration(40, 4);
  ModelParameters m = model();
  ForceBalance fb = assembled(c, m, SolverBackend::cholmod, 4);
  Vec3 conservative = Vec3::Zero(), forcing = Vec3::Zero(), hydro = Vec3::Zero();
  Eigen::VectorXd v = Eigen::VectorXd::Random(6 * c.size()), rv;
  fb.resistance().multiply(v, rv);
  double scale = 0;
  for (std::size_t p = 0; p < c.size(); ++p) {
    conservative += fb.conservative_force().segment<3>(6 * p);
    forcing += fb.strain_forcing().segment<3>(6 * p);
    // Remove the one-body drag: what is left is the pair hydrodynamics.
    hydro += rv.segment<3>(6 * p) - c.radii[p] * v.segment<3>(6 * p);
    scale = std::max(scale, rv.segment<3>(6 * p).norm());
  }
  EXPECT_LT(conservative.norm(), 1e-9 * fb.conservative_force().cwiseAbs().maxCoeff());
  EXPECT_LT(forcing.norm(), 1e-10 * fb.strain_forcing().cwiseAbs().maxCoeff());
  EXPECT_LT(hydro.norm(), 1e-10 * scale);
}

TEST(ForceBalance, one_sphere_follows_the_flow_and_gives_the_einstein_viscosity) {
  Configuration c;
  c.box = Box(20, 20, 20);
  c.positions = {Vec3(3, 7, 11)};
  c.radii = {1.0};
  ForceBalance fb = assembled(c, model());
  Eigen::VectorXd u;
  fb.velocities(1.0, u);
  EXPECT_LT(u.norm(), 1e-15);  // U = U∞, Ω = Ω∞
  const Rheology r = rheology(fb.stress(u, 1.0), 1.0);
  const double phi = c.volume_fraction();
  EXPECT_NEAR(r.solvent, 1.0, 1e-14);
  EXPECT_NEAR(r.einstein, 2.5 * phi, 1e-14);
  EXPECT_NEAR(r.viscosity, 1.0 + 2.5 * phi, 1e-14);
  EXPECT_NEAR(r.n1, 0.0, 1e-15);
}

TEST(ForceBalance, dilute_random_suspension_tends_to_einstein) {
  // Far-apart spheres (no pair within range): η_r = 1 + 5φ/2 exactly.
  Configuration c = oobleck::testing::random_configuration(20, 0.002, 8, 3.0);
  ForceBalance fb = assembled(c, model());
  ASSERT_EQ(fb.contact_counts().contacts, 0);
  Eigen::VectorXd u;
  fb.velocities(1.0, u);
  const Rheology r = rheology(fb.stress(u, 1.0), 1.0);
  EXPECT_NEAR(r.viscosity, 1.0 + 2.5 * c.volume_fraction(), 1e-12);
}

TEST(ForceBalance, pair_across_lees_edwards_boundary_matches_the_same_pair_inside) {
  const ModelParameters m = model(1e4, 0.7);
  const Vec3 r(0.9, 0.3, 2.03);  // lubricated, not touching
  for (double strain : {0.0, 0.17, 0.5, 1.31, 3.7}) {
    const Box box(12, 11, 10);
    // Inside: both particles in the middle of the box.
    Configuration inside;
    inside.box = box;
    inside.strain = strain;
    inside.positions = {Vec3(6, 5, 4), Vec3(6, 5, 4) + r};
    inside.radii = {1.0, 1.4};
    // Across: j sits at the bottom, its image above i across z = Lz.
    Configuration across = inside;
    const Vec3 xi(4.2, 8.1, 9.0);
    across.positions = {xi, box.wrap(xi + r, strain)};
    ASSERT_LT(across.positions[1].z(), 2.0);
    ForceBalance a = assembled(inside, m), b = assembled(across, m);
    Eigen::VectorXd ua, ub;
    a.velocities(1.0, ua);
    b.velocities(1.0, ub);
    EXPECT_NEAR((ua - ub).norm(), 0.0, 1e-12 * ua.norm()) << strain;
    const Mat3 sa = a.stress(ua, 1.0).total(), sb = b.stress(ub, 1.0).total();
    EXPECT_NEAR((sa - sb).norm(), 0.0, 1e-12 * sa.norm()) << strain;
    // The relative motion production takes (contacts/contact_law.hpp) from the image pair's geometry.
    Vec3 va, wa, vb, wb;
    pair_motion<double>(a.terms()[0].geometry, a.pair_velocity(0, ua), 1.0, va, wa);
    pair_motion<double>(b.terms()[0].geometry, b.pair_velocity(0, ub), 1.0, vb, wb);
    EXPECT_NEAR((va - vb).norm(), 0.0, 1e-12) << strain;
    EXPECT_NEAR((wa - wb).norm(), 0.0, 1e-12) << strain;
  }
}

TEST(ForceBalance, contact_overlap_relaxes_on_the_dashpot_time) {
  // Two equal spheres pressed together, no flow: overlap decays at the rate
  // 2 k_n ā / (a + 2ζ_n), i.e. on t_n + a/(2 k_n ā).
  ModelParameters m = model(1e4, 0.0);
  Configuration c;
  c.box = Box(20, 20, 20);
  c.positions = {Vec3(10, 10, 10), Vec3(10 + 1.99, 10, 10)};
  c.radii = {1.0, 1.0};
  ForceBalance fb = assembled(c, m);
  Eigen::VectorXd u;
  fb.velocities(0.0, u);
  const double separation_rate = u(6) - u(0);
  const double overlap = 0.01;
  const double tau = m.contact.relaxation_time + 1.0 / (2 * m.contact.kn * 1.0);
  EXPECT_NEAR(overlap / separation_rate, tau, 1e-12 * tau);
}

TEST(ForceBalance, klu_and_cholmod_give_the_same_velocities) {
  const Configuration c = dense_configuration(60, 6);
  ForceBalance a = assembled(c, model(), SolverBackend::cholmod, 6);
  ForceBalance b = assembled(c, model(), SolverBackend::klu, 6);
  Eigen::VectorXd ua, ub;
  a.velocities(1.0, ua);
  b.velocities(1.0, ub);
  EXPECT_LT((ua - ub).norm(), 1e-10 * ua.norm());
  ForceBalance d = assembled(c, model(), SolverBackend::umfpack, 6);
  Eigen::VectorXd ud;
  d.velocities(1.0, ud);
  EXPECT_LT((ua - ud).norm(), 1e-10 * ua.norm());
}

TEST(ForceBalance, stress_is_symmetric_and_lubrication_stresslets_are_traceless) {
  const Configuration c = dense_configuration(40, 7);
  ForceBalance fb = assembled(c, model(), SolverBackend::cholmod, 7);
  Eigen::VectorXd u;
  fb.velocities(1.0, u);
  const StressComponents s = fb.stress(u, 1.0);
  EXPECT_LT((s.total() - s.total().transpose()).norm(), 1e-12 * s.total().norm());
  EXPECT_LT(std::abs(s.hydro.trace()), 1e-12 * s.hydro.norm());
  EXPECT_GT(rheology(s, 1.0).viscosity, 1.0);
}
