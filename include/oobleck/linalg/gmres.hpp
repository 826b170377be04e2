// Restarted GMRES with right preconditioning (for the nonsymmetric Newton matrix, with a
// stale direct factorization as the preconditioner). Not a general Krylov library.
// Written by hand, not SUNDIALS' SPGMR: same iterations, 2-10 % faster (bench/krylov_bench.cpp).
#pragma once

#include <functional>

#include <Eigen/Core>

namespace oobleck {

struct GmresResult {
  int iterations = 0;
  double relative_residual = 0;
  bool converged = false;
};

using LinearOperator = std::function<void(const Eigen::VectorXd&, Eigen::VectorXd&)>;

// Solves A x = b to ‖b − A x‖ ≤ tolerance ‖b‖ from the initial guess x, with M⁻¹ applied
// on the right (A M⁻¹ y = b, x = M⁻¹ y), restarting every `restart` iterations.
GmresResult gmres(const LinearOperator& apply, const LinearOperator& precondition, const Eigen::VectorXd& b,
                  Eigen::VectorXd& x, double tolerance, int max_iterations, int restart = 40);

}  // namespace oobleck
