// Stress control's exact Newton matrix. γ̇ follows from the state at every evaluation, so
// f(y) = F(y, γ̇(y)) and ∂f/∂y = J_0 + (∂F/∂γ̇)(∂γ̇/∂y)ᵀ + (∂F/∂γ)|γ̇ e_γᵀ, where J_0 is the
// rate-control Jacobian at the frozen γ̇ (NewtonSystem) and e_γ picks the strain component
// (the Lees-Edwards shift, whose column J_0 leaves out). M = I − γ ∂f/∂y = M_0 − γ U Vᵀ is then
// solved by Woodbury's identity on M_0's factor. ∂γ̇/∂y is dense (every particle moves the
// stress), so it is never formed: only its products with vectors, by one force-balance
// evaluation each (a forward difference; the evaluation is the cost of one RHS).
#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "oobleck/problem/suspension.hpp"

namespace oobleck {

namespace {
// Forward-difference step: the largest component of the perturbation is this (lengths in a1,
// strain): far above the round-off of γ̇ (~1e-15 relative) and far below an overlap (~1e-3).
constexpr double kProbe = 1e-7;

double max_abs(const double* v, std::size_t n) {
  double m = 0;
  for (std::size_t k = 0; k < n; ++k) m = std::max(m, std::abs(v[k]));
  return m;
}
}  // namespace

double Suspension::shear_rate_derivative(const double* v) {
  const std::size_t n = layout_.size();
  const double scale = max_abs(v, n);
  if (scale == 0) return 0;
  const double eps = kProbe / scale;
  const LastEvaluation kept = keep_last_evaluation();
  if (coupling_.modes != modes_ || coupling_.held != held_) {
    // The held modes switched since the setup (step-through switches them between steps, and
    // CVODE keeps a Jacobian over many): difference against γ̇ under the modes now, else the
    // quotient is the jump over 1e-7 (measured: η_r 20 % off at σ̃ = 0.01, at every rtol).
    evaluate(coupling_.t, coupling_.y.data());
    coupling_.shear_rate = shear_rate_;
    coupling_.modes = modes_;
    coupling_.held = held_;
  }
  std::vector<double> probe(coupling_.y);
  for (std::size_t k = 0; k < n; ++k) probe[k] += eps * v[k];
  evaluate(coupling_.t, probe.data());
  const double derivative = (shear_rate_ - coupling_.shear_rate) / eps;
  restore_last_evaluation(kept);
  return derivative;
}

// A probe must not stand in for the last evaluation CVODE asked for: the step-through
// slip → stick decision reads its velocities, and the contact signature decides refreshes.
Suspension::LastEvaluation Suspension::keep_last_evaluation() const {
  return {velocity_, unit_rate_velocity_, shear_rate_, last_signature_, max_speed_};
}

void Suspension::restore_last_evaluation(const LastEvaluation& kept) {
  velocity_ = kept.velocity;
  unit_rate_velocity_ = kept.unit_rate_velocity;
  shear_rate_ = kept.shear_rate;
  last_signature_ = kept.signature;
  max_speed_ = kept.max_speed;
  invalidate();  // the assembled geometry is the probe's: the next evaluation recomputes
}

void Suspension::couple_shear_rate(double t, const double* y) {
  coupling_.active = false;
  if (!layout_.has_strain() || !settings_.exact_stress_jacobian) return;
  const std::size_t n = layout_.size(), strain = layout_.strain();
  evaluate(t, y);
  const LastEvaluation kept = keep_last_evaluation();
  coupling_.t = t;
  coupling_.y.assign(y, y + n);
  coupling_.shear_rate = shear_rate_;
  coupling_.modes = modes_;
  coupling_.held = held_;
  // ∂F/∂γ̇ at fixed y: the rates are affine in (U, γ̇), U = γ̇ U_H + U_F.
  std::vector<double> f0(n), f1(n);
  rates(y, velocity_, shear_rate_, f0.data());
  const double dr = kProbe * std::max(1.0, std::abs(shear_rate_));
  const Eigen::VectorXd shifted = velocity_ + dr * unit_rate_velocity_;
  rates(y, shifted, shear_rate_ + dr, f1.data());
  coupling_.u.resize(static_cast<Eigen::Index>(n), 2);
  for (std::size_t k = 0; k < n; ++k) coupling_.u(k, 0) = (f1[k] - f0[k]) / dr;
  // The full ∂f/∂γ by one evaluation at a shifted strain; less the γ̇ part it contains.
  std::vector<double> probe(coupling_.y);
  probe[strain] += kProbe;
  evaluate(t, probe.data());
  rates(probe.data(), velocity_, shear_rate_, f1.data());
  const double rate_per_strain = (shear_rate_ - coupling_.shear_rate) / kProbe;
  for (std::size_t k = 0; k < n; ++k)
    coupling_.u(k, 1) = (f1[k] - f0[k]) / kProbe - coupling_.u(k, 0) * rate_per_strain;
  restore_last_evaluation(kept);
  coupling_.active = true;
  refactor_shear_rate_coupling();
}

void Suspension::refactor_shear_rate_coupling() {
  if (!coupling_.active) return;
  const std::size_t n = layout_.size(), strain = layout_.strain();
  const double gamma = newton_.gamma();
  coupling_.z.resize(static_cast<Eigen::Index>(n), 2);
  Eigen::Matrix2d vz;
  for (int c = 0; c < 2; ++c) {
    newton_.solve(coupling_.u.col(c).data(), coupling_.z.col(c).data());
    vz(0, c) = shear_rate_derivative(coupling_.z.col(c).data());
    vz(1, c) = coupling_.z(static_cast<Eigen::Index>(strain), c);
  }
  const Eigen::Matrix2d capacitance = Eigen::Matrix2d::Identity() - gamma * vz;
  // Singular only if M itself is: then the frozen-γ̇ solve is the better answer.
  if (!(std::abs(capacitance.determinant()) > 1e-12) || !capacitance.allFinite()) {
    coupling_.active = false;
    return;
  }
  coupling_.capacitance = capacitance.inverse();
}

void Suspension::apply_shear_rate_coupling(double* z) {
  if (!coupling_.active) return;
  const std::size_t n = layout_.size();
  Eigen::Vector2d w(shear_rate_derivative(z), z[layout_.strain()]);
  w = newton_.gamma() * (coupling_.capacitance * w);
  Eigen::Map<Eigen::VectorXd>(z, static_cast<Eigen::Index>(n)) += coupling_.z * w;
}

}  // namespace oobleck
