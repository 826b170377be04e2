// What one pair slot contributes to the equations of motion: its forces (conservative,
// strain forcing, hydrodynamic resistance to the current velocities) and the rate of its
// contact history, with exact local derivatives by automatic differentiation of the
// same templated contact law. Not assembly: suspension.cpp and newton_system.cpp gather
// slots into global objects.
#pragma once

#include <Eigen/Core>

#include "oobleck/forces/pair_interaction.hpp"

namespace oobleck {

// Local linearization of one slot at (r, ξ, u): r the separation, ξ the law's history
// (H values), u the pair velocity (U_i, Ω_i, U_j, Ω_j) relative to U∞. The pair force
// vector is F = F_springs+repulsion(r, ξ) + γ̇ F_E(r) − R(r) u, on (F_i, T_i, F_j, T_j).
// Blocks 12×3, 12×H, H×3, H×H, H×12, held at the largest H of any law (no allocation);
// kernels copy them into fixed-size matrices of their law's H (history<H>()).
struct PairLinearization {
  static constexpr int kMax = kMaxContactHistory;
  Eigen::Matrix<double, 12, 3> force_r = Eigen::Matrix<double, 12, 3>::Zero();
  Eigen::Matrix<double, 12, Eigen::Dynamic, Eigen::ColMajor, 12, kMax> force_history;
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::ColMajor, kMax, 3> rate_r;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMax, kMax> rate_history;
  Eigen::Matrix<double, Eigen::Dynamic, 12, Eigen::ColMajor, kMax, 12> rate_u;

  explicit PairLinearization(int history_size = 3)
      : force_history(Eigen::MatrixXd::Zero(12, history_size)),
        rate_r(Eigen::MatrixXd::Zero(history_size, 3)),
        rate_history(Eigen::MatrixXd::Zero(history_size, history_size)),
        rate_u(Eigen::MatrixXd::Zero(history_size, 12)) {}
  int history_size() const { return static_cast<int>(rate_r.rows()); }
};

struct SlotInputs {
  Vec3 r;
  Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxContactHistory, 1> history;  // H values
  double ai = 1, aj = 1;
  ContactMode mode = ContactMode::automatic;
  Vec12T<double> velocity = Vec12T<double>::Zero();  // relative to U∞
  double shear_rate = 1;                             // γ̇ / γ̇_ref
};

// The exact local derivatives (regime frozen at the evaluation point), for the model's law.
PairLinearization linearize_slot(const SlotInputs& in, const ModelParameters& m);

}  // namespace oobleck
