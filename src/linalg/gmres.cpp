#include "oobleck/linalg/gmres.hpp"

#include <cmath>
#include <vector>

#include <Eigen/Dense>

namespace oobleck {

GmresResult gmres(const LinearOperator& apply, const LinearOperator& precondition, const Eigen::VectorXd& b,
                  Eigen::VectorXd& x, double tolerance, int max_iterations, int restart) {
  GmresResult result;
  const Eigen::Index n = b.size();
  const double bnorm = b.norm();
  if (x.size() != n) x.setZero(n);
  if (bnorm == 0) {
    x.setZero(n);
    result.converged = true;
    return result;
  }
  Eigen::VectorXd r(n), w(n), z(n);
  std::vector<Eigen::VectorXd> v(restart + 1, Eigen::VectorXd(n));
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(restart + 1, restart);
  Eigen::VectorXd cs(restart), sn(restart), g(restart + 1);
  while (result.iterations < max_iterations) {
    apply(x, w);
    r = b - w;
    double beta = r.norm();
    result.relative_residual = beta / bnorm;
    if (beta <= tolerance * bnorm) {
      result.converged = true;
      return result;
    }
    v[0] = r / beta;
    g.setZero();
    g[0] = beta;
    int k = 0;
    for (; k < restart && result.iterations < max_iterations; ++k) {
      ++result.iterations;
      precondition(v[k], z);
      apply(z, w);
      for (int i = 0; i <= k; ++i) {  // modified Gram-Schmidt
        h(i, k) = w.dot(v[i]);
        w -= h(i, k) * v[i];
      }
      h(k + 1, k) = w.norm();
      if (h(k + 1, k) > 0) v[k + 1] = w / h(k + 1, k);
      for (int i = 0; i < k; ++i) {  // apply the earlier Givens rotations
        const double t = cs[i] * h(i, k) + sn[i] * h(i + 1, k);
        h(i + 1, k) = -sn[i] * h(i, k) + cs[i] * h(i + 1, k);
        h(i, k) = t;
      }
      const double d = std::hypot(h(k, k), h(k + 1, k));
      cs[k] = h(k, k) / d;
      sn[k] = h(k + 1, k) / d;
      h(k, k) = d;
      h(k + 1, k) = 0;
      g[k + 1] = -sn[k] * g[k];
      g[k] = cs[k] * g[k];
      result.relative_residual = std::abs(g[k + 1]) / bnorm;
      if (result.relative_residual <= tolerance) {
        ++k;
        break;
      }
    }
    // x += M⁻¹ V y with H y = g (upper triangular k × k).
    const Eigen::VectorXd y = h.topLeftCorner(k, k).triangularView<Eigen::Upper>().solve(g.head(k));
    w.setZero();
    for (int i = 0; i < k; ++i) w += y[i] * v[i];
    precondition(w, z);
    x += z;
    if (result.relative_residual <= tolerance) {
      result.converged = true;
      return result;
    }
  }
  return result;
}

}  // namespace oobleck
