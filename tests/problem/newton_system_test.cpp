// The sparse velocity-space Newton solve equals the dense solve with a finite-difference
// Jacobian of the right-hand side (CVODE form) and of the DAE residual (IDA form).
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "oobleck/problem/suspension.hpp"
#include "test_support.hpp"

using namespace oobleck;

namespace {

// A small, dense, sheared system with lubricated pairs, contacts and stretches.
struct SmallSystem {
  Configuration conf;
  SuspensionSettings settings;
  ContactHistory history;
};

SmallSystem small_system(unsigned seed, double mu = 1.0, const ContactLaw& law = CoulombLaw{}) {
  SmallSystem s;
  s.settings.model.law = law;
  s.history.size = static_cast<std::size_t>(history_size(law));
  s.conf = oobleck::testing::random_configuration(30, 0.3, seed);
  const double shrink = 0.82;
  s.conf.box = Box(s.conf.box.lx() * shrink, s.conf.box.ly() * shrink, s.conf.box.lz() * shrink);
  for (auto& x : s.conf.positions) x *= shrink;
  s.conf.strain = 0.23;
  s.settings.model.contact = {300.0, 150.0, mu, 0.05};
  s.settings.model.repulsion = {0.3, 0.05};
  s.settings.skin = 0.3;
  s.settings.model.lubrication.max_gap = 0.25;
  s.settings.rhs_tolerance = 0;  // exact solves: the finite differences need a smooth RHS
  s.settings.newton_tolerance = 0;
  // Random histories on touching pairs, some beyond the Coulomb cone (sliding).
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-4e-3, 4e-3);
  const std::size_t n = s.conf.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const Vec3 r = s.conf.box.minimum_image(s.conf.positions[j] - s.conf.positions[i], s.conf.strain);
      if (r.norm() >= s.conf.radii[i] + s.conf.radii[j]) continue;
      std::vector<double> h(s.history.size);
      for (double& v : h) v = u(rng);
      s.history.add(pair_id(i, j, n), h.data());
    }
  return s;
}

Eigen::MatrixXd fd_jacobian(Suspension& p, double t, const std::vector<double>& y0, double eps) {
  const std::size_t n = y0.size();
  Eigen::MatrixXd j(n, n);
  std::vector<double> yp = y0, ym = y0, fp(n), fm(n);
  for (std::size_t k = 0; k < n; ++k) {
    yp[k] = y0[k] + eps;
    ym[k] = y0[k] - eps;
    p.rhs(t, yp.data(), fp.data());
    p.rhs(t, ym.data(), fm.data());
    for (std::size_t r = 0; r < n; ++r) j(r, k) = (fp[r] - fm[r]) / (2 * eps);
    yp[k] = ym[k] = y0[k];
  }
  return j;
}

}  // namespace

TEST(NewtonSystem, sparse_newton_solve_matches_finite_difference_jacobian) {
  for (unsigned seed : {21u, 22u}) {
    SmallSystem sys = small_system(seed);
    // Seed 21: direct UMFPACK factorization of N; seed 22: GMRES on CHOLMOD of sym(N).
    sys.settings.newton_method = seed == 21 ? NewtonMethod::direct : NewtonMethod::gmres_symmetric;
    sys.settings.newton_tolerance = seed == 21 ? 0.0 : 1e-13;
    Suspension p(sys.conf, sys.settings, sys.history);
    const double t = sys.conf.strain;
    std::vector<double> y = p.state();
    // Move off the rebuild point so displacements are nonzero.
    for (std::size_t k = 0; k < 3 * sys.conf.size(); ++k) y[k] = 1e-3 * std::sin(1.0 + k);
    std::vector<double> f(y.size());
    p.rhs(t, y.data(), f.data());
    const auto counts = p.force_balance().contact_counts();
    ASSERT_GT(counts.contacts, 2);
    const Eigen::MatrixXd j = fd_jacobian(p, t, y, 1e-7);
    for (double gamma : {1e-4, 1e-2}) {
      const Eigen::MatrixXd m = Eigen::MatrixXd::Identity(y.size(), y.size()) - gamma * j;
      Eigen::VectorXd b = Eigen::VectorXd::Random(y.size());
      const Eigen::VectorXd expected = m.partialPivLu().solve(b);
      p.newton_setup(t, y.data(), gamma);
      Eigen::VectorXd z(y.size());
      p.newton_solve(b.data(), z.data());
      EXPECT_LT((z - expected).norm(), 1e-7 * expected.norm()) << "seed " << seed << " gamma " << gamma;
      // And the residual of the exact linear system is at round-off of the FD Jacobian.
      EXPECT_LT((m * z - b).norm(), 1e-6 * b.norm());
    }
  }
}

// Stress control: γ̇ follows from the state, so the Newton matrix needs ∂γ̇/∂y and the strain
// column ∂f/∂γ (the Lees-Edwards shift moves the boundary pairs). With them (the default) the
// solve matches the dense solve with the finite-difference Jacobian; with γ̇ frozen it does not.
TEST(NewtonSystem, stress_control_newton_solve_includes_the_shear_rates_dependence_on_the_state) {
  for (bool exact : {true, false}) {
    SmallSystem sys = small_system(25);
    sys.settings.control = FlowControl::stress;
    sys.settings.exact_stress_jacobian = exact;
    sys.settings.newton_method = NewtonMethod::direct;
    Suspension p(sys.conf, sys.settings, sys.history);
    ASSERT_TRUE(p.layout().has_strain());
    const double t = p.initial_variable();
    std::vector<double> y = p.state();
    for (std::size_t k = 0; k < 3 * sys.conf.size(); ++k) y[k] = 1e-3 * std::sin(1.0 + k);
    std::vector<double> f(y.size());
    p.rhs(t, y.data(), f.data());
    ASSERT_GT(p.force_balance().contact_counts().contacts, 2);
    const Eigen::MatrixXd j = fd_jacobian(p, t, y, 1e-7);
    const double gamma = 1e-2;
    const Eigen::MatrixXd m = Eigen::MatrixXd::Identity(y.size(), y.size()) - gamma * j;
    const Eigen::VectorXd b = Eigen::VectorXd::Random(y.size());
    const Eigen::VectorXd expected = m.partialPivLu().solve(b);
    p.newton_setup(t, y.data(), gamma);
    Eigen::VectorXd z(y.size());
    p.newton_solve(b.data(), z.data());
    const double error = (z - expected).norm() / expected.norm();
    if (exact) {
      EXPECT_LT(error, 1e-5);
    } else {
      EXPECT_GT(error, 1e-3) << "γ̇ frozen: the test would not see a missing coupling";
    }
  }
}

// The rolling law's 6-value history gives 12×6, 6×6 and 6×12 blocks: the same check.
TEST(NewtonSystem, rolling_law_newton_solve_matches_finite_difference_jacobian) {
  CoulombRollingLaw rolling;
  rolling.kr = 200.0;
  rolling.mu_r = 0.3;  // some rolling displacements beyond the cap
  SmallSystem sys = small_system(24, 1.0, rolling);
  sys.settings.newton_method = NewtonMethod::direct;
  Suspension p(sys.conf, sys.settings, sys.history);
  ASSERT_EQ(p.layout().history_size(), 6u);
  const double t = sys.conf.strain;
  std::vector<double> y = p.state();
  for (std::size_t k = 0; k < 3 * sys.conf.size(); ++k) y[k] = 1e-3 * std::sin(1.0 + k);
  std::vector<double> f(y.size());
  p.rhs(t, y.data(), f.data());
  int capped = 0;
  for (const auto& term : p.force_balance().terms()) capped += term.contact.rolling_capped;
  ASSERT_GT(capped, 0);
  const Eigen::MatrixXd j = fd_jacobian(p, t, y, 1e-7);
  const double gamma = 1e-2;
  const Eigen::MatrixXd m = Eigen::MatrixXd::Identity(y.size(), y.size()) - gamma * j;
  Eigen::VectorXd b = Eigen::VectorXd::Random(y.size());
  const Eigen::VectorXd expected = m.partialPivLu().solve(b);
  p.newton_setup(t, y.data(), gamma);
  Eigen::VectorXd z(y.size());
  p.newton_solve(b.data(), z.data());
  EXPECT_LT((z - expected).norm(), 1e-7 * expected.norm());
}

TEST(NewtonSystem, dae_newton_solve_matches_finite_difference_jacobian) {
  SmallSystem sys = small_system(23);
  sys.settings.newton_method = NewtonMethod::gmres_symmetric;
  sys.settings.newton_tolerance = 1e-13;
  Suspension p(sys.conf, sys.settings, sys.history);
  const double t = sys.conf.strain;
  std::vector<double> y = p.state();
  const std::size_t ny = y.size(), nu = p.algebraic_size();
  std::vector<double> u(nu), yp(ny, 0.1);
  p.algebraic_state(t, y.data(), u.data());
  const double gamma = 3e-3, alpha = 1 / gamma;
  // F(y, u) = [α y − g(y, u) ; R u − F] linearised: FD in (y, u).
  auto residual = [&](const std::vector<double>& yy, const std::vector<double>& uu) {
    std::vector<double> ry(ny), ru(nu), ypp(ny, 0.0);
    p.dae_residual(t, yy.data(), ypp.data(), uu.data(), ry.data(), ru.data());
    Eigen::VectorXd r(ny + nu);
    for (std::size_t k = 0; k < ny; ++k) r[k] = ry[k] + alpha * yy[k];  // ẏ = α y + const
    for (std::size_t k = 0; k < nu; ++k) r[ny + k] = ru[k];
    return r;
  };
  Eigen::MatrixXd jac(ny + nu, ny + nu);
  const double eps = 1e-7;
  for (std::size_t k = 0; k < ny + nu; ++k) {
    auto yy = y, uu = u;
    auto& v = k < ny ? yy[k] : uu[k - ny];
    const double v0 = v;
    v = v0 + eps;
    const Eigen::VectorXd rp = residual(yy, uu);
    v = v0 - eps;
    const Eigen::VectorXd rm = residual(yy, uu);
    jac.col(k) = (rp - rm) / (2 * eps);
  }
  Eigen::VectorXd b = Eigen::VectorXd::Random(ny + nu);
  const Eigen::VectorXd expected = jac.partialPivLu().solve(b);
  p.dae_setup(t, y.data(), u.data(), gamma);
  std::vector<double> dy(ny), du(nu);
  p.dae_solve(b.data(), b.data() + ny, dy.data(), du.data());
  Eigen::VectorXd got(ny + nu);
  for (std::size_t k = 0; k < ny; ++k) got[k] = dy[k];
  for (std::size_t k = 0; k < nu; ++k) got[ny + k] = du[k];
  EXPECT_LT((got - expected).norm(), 1e-6 * expected.norm());
}

// A pair-list rebuild that keeps the number of pairs but changes which they are (here the
// middle sphere leaves its left neighbour for its right one) must place each slot's Newton
// blocks where the new pattern has them: the Newton matrix after the rebuild equals the one
// of a suspension built afresh at that configuration (a resumed run), bit for bit. The block
// handles of the old pattern were kept, and the uninterrupted run diverged from a resumed one.
TEST(NewtonSystem, a_rebuild_to_other_pairs_of_the_same_count_assembles_the_matrix_of_a_fresh_build) {
  Configuration conf;
  conf.box = Box(20, 20, 20);
  conf.radii = {1.0, 1.0, 1.0};
  conf.positions = {Vec3(5, 10, 10), Vec3(7.1, 10, 10), Vec3(12, 10, 10)};
  SuspensionSettings settings;
  settings.model.contact = {300.0, 150.0, 1.0, 0.05};
  settings.skin = 0.3;
  settings.newton_method = NewtonMethod::direct;
  Suspension moved(conf, settings);
  ASSERT_EQ(moved.force_balance().pairs().size(), 1u);
  const double t = 0, gamma = 1e-2;
  std::vector<double> y = moved.state();
  moved.newton_setup(t, y.data(), gamma);  // the handles of pair 0-1
  y[3] += 2.8;                              // sphere 1 to x = 9.9: 0.1 from sphere 2, 2.9 from sphere 0
  moved.restart(t, y.data());
  ASSERT_EQ(moved.force_balance().pairs().size(), 1u);
  ASSERT_EQ(moved.force_balance().pairs()[0].i, 1);
  y = moved.state();
  moved.newton_setup(t, y.data(), gamma);
  Suspension fresh(moved.configuration(t, y.data()), settings, moved.contact_history(y.data()));
  std::vector<double> y_fresh = fresh.state();
  ASSERT_EQ(y_fresh, y);
  fresh.newton_setup(t, y_fresh.data(), gamma);
  EXPECT_EQ(moved.newton_system().matrix().values(), fresh.newton_system().matrix().values());
}
