#include "oobleck/linalg/pcg.hpp"

#include <cmath>

namespace oobleck {

PcgResult preconditioned_cg(const std::function<void(const Eigen::VectorXd&, Eigen::VectorXd&)>& apply,
                            const std::function<void(const Eigen::VectorXd&, Eigen::VectorXd&)>& precondition,
                            const Eigen::VectorXd& b, Eigen::VectorXd& x, double tolerance, int max_iterations) {
  PcgResult result;
  const double bnorm = b.norm();
  if (bnorm == 0) {
    x.setZero(b.size());
    result.converged = true;
    return result;
  }
  Eigen::VectorXd r(b.size()), z(b.size()), p(b.size()), ap(b.size());
  if (x.size() != b.size()) x.setZero(b.size());
  apply(x, ap);
  r = b - ap;
  double rnorm = r.norm();
  if (rnorm <= tolerance * bnorm) {
    result.converged = true;
    result.relative_residual = rnorm / bnorm;
    return result;
  }
  precondition(r, z);
  p = z;
  double rz = r.dot(z);
  for (int k = 1; k <= max_iterations; ++k) {
    apply(p, ap);
    const double alpha = rz / p.dot(ap);
    x += alpha * p;
    r -= alpha * ap;
    rnorm = r.norm();
    result.iterations = k;
    if (rnorm <= tolerance * bnorm) {
      result.converged = true;
      break;
    }
    precondition(r, z);
    const double rz_new = r.dot(z);
    p = z + (rz_new / rz) * p;
    rz = rz_new;
  }
  result.relative_residual = rnorm / bnorm;
  return result;
}

}  // namespace oobleck
