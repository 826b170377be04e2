// Preconditioned conjugate gradients for the SPD resistance system, preconditioned by
// a (possibly stale) direct factorization. Not a general Krylov library.
// Written by hand, not SUNDIALS' PCG: same iterations, 1-3 % faster (bench/krylov_bench.cpp).
#pragma once

#include <functional>

#include <Eigen/Core>

namespace oobleck {

struct PcgResult {
  int iterations = 0;
  double relative_residual = 0;
  bool converged = false;
};

// Solves A x = b to ‖b − A x‖ ≤ tolerance ‖b‖, starting from x (warm start).
PcgResult preconditioned_cg(const std::function<void(const Eigen::VectorXd&, Eigen::VectorXd&)>& apply,
                            const std::function<void(const Eigen::VectorXd&, Eigen::VectorXd&)>& precondition,
                            const Eigen::VectorXd& b, Eigen::VectorXd& x, double tolerance, int max_iterations);

}  // namespace oobleck
