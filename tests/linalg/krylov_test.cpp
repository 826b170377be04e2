// PCG and GMRES solve small systems to the requested tolerance, with a perturbed exact
// inverse as the preconditioner (the way a stale factorization is used).
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "oobleck/linalg/gmres.hpp"
#include "oobleck/linalg/pcg.hpp"

using namespace oobleck;

TEST(Krylov, pcg_with_a_stale_preconditioner_converges_to_tolerance) {
  const int n = 60;
  Eigen::MatrixXd m = Eigen::MatrixXd::Random(n, n);
  const Eigen::MatrixXd a = m * m.transpose() + n * Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd stale = a + 0.1 * Eigen::MatrixXd::Identity(n, n) * n;
  const Eigen::LLT<Eigen::MatrixXd> p(stale);
  const Eigen::VectorXd b = Eigen::VectorXd::Random(n);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  const PcgResult r = preconditioned_cg([&](const Eigen::VectorXd& u, Eigen::VectorXd& v) { v = a * u; },
                                        [&](const Eigen::VectorXd& u, Eigen::VectorXd& v) { v = p.solve(u); }, b, x,
                                        1e-12, 200);
  EXPECT_TRUE(r.converged);
  EXPECT_LT((a * x - b).norm(), 1e-11 * b.norm());
  EXPECT_LT(r.iterations, 30);
}

TEST(Krylov, gmres_solves_a_nonsymmetric_system_with_a_stale_preconditioner) {
  const int n = 80;
  const Eigen::MatrixXd a = Eigen::MatrixXd::Random(n, n) + 3 * n * Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd stale = a + Eigen::MatrixXd::Random(n, n) * 5.0;
  const Eigen::PartialPivLU<Eigen::MatrixXd> p(stale);
  const Eigen::VectorXd b = Eigen::VectorXd::Random(n);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  const GmresResult r = gmres([&](const Eigen::VectorXd& u, Eigen::VectorXd& v) { v = a * u; },
                              [&](const Eigen::VectorXd& u, Eigen::VectorXd& v) { v = p.solve(u); }, b, x, 1e-12, 300,
                              10);
  EXPECT_TRUE(r.converged);
  EXPECT_LT((a * x - b).norm(), 1e-11 * b.norm());
}
