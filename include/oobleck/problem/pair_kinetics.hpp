// What one pair slot contributes to the equations of motion: its forces (conservative,
// strain forcing, hydrodynamic resistance to the current velocities) and the rate of its
// tangential stretch, with exact local derivatives by automatic differentiation.
// Not assembly: suspension.cpp and newton_system.cpp gather slots into global objects.
#pragma once

#include <Eigen/Core>

#include "oobleck/forces/pair_interaction.hpp"

namespace oobleck {

// Local linearization of one slot at (r, ξ, u): r the separation, ξ the stretch, u the
// pair velocity (U_i, Ω_i, U_j, Ω_j) relative to U∞. The pair force vector is
// F = F_springs+repulsion(r, ξ) + γ̇ F_E(r) − R(r) u, on (F_i, T_i, F_j, T_j).
struct PairLinearization {
  Eigen::Matrix<double, 12, 3> force_r = Eigen::Matrix<double, 12, 3>::Zero();
  Eigen::Matrix<double, 12, 3> force_stretch = Eigen::Matrix<double, 12, 3>::Zero();
  Eigen::Matrix<double, 3, 3> rate_r = Eigen::Matrix<double, 3, 3>::Zero();
  Eigen::Matrix<double, 3, 3> rate_stretch = Eigen::Matrix<double, 3, 3>::Zero();
  Eigen::Matrix<double, 3, 12> rate_u = Eigen::Matrix<double, 3, 12>::Zero();
};

struct SlotInputs {
  Vec3 r;
  Vec3 stretch;
  double ai = 1, aj = 1;
  ContactMode mode = ContactMode::automatic;
  Vec12T<double> velocity = Vec12T<double>::Zero();  // relative to U∞
  double shear_rate = 1;                             // γ̇ / γ̇_ref
};

// Stretch rate per unit time of a slot: the contact law while touching; out of contact
// the stretch decays on t_n (a continuous stand-in for "dropped at separation").
template <class T>
Vec3T<T> slot_stretch_rate(const PairGeometryT<T>& g, bool touching, const Vec3T<T>& stretch,
                           const Vec12T<T>& velocity, double shear_rate, const ContactParameters& contact,
                           ContactMode mode) {
  if (!touching) return -stretch / contact.relaxation_time;
  Vec3T<T> relative = velocity.template segment<3>(6) - velocity.template head<3>();
  relative.x() += shear_rate * g.r.z();  // U∞(x_j + image) − U∞(x_i) = γ̇ r_z x̂
  const Vec3T<T> spin = Vec3T<T>(T(0), T(0.5 * shear_rate), T(0));
  const Vec3T<T> rotation =
      g.ai * (velocity.template segment<3>(3) + spin) + g.aj * (velocity.template tail<3>() + spin);
  return stretch_rate<T>(g, stretch, relative, rotation, contact, mode);
}

// Force on the pair and its stretch rate, plain values.
void slot_kinetics(const SlotInputs& in, const ModelParameters& m, Vec12T<double>* force, Vec3* rate);
// The exact local derivatives (regime frozen at the evaluation point).
PairLinearization linearize_slot(const SlotInputs& in, const ModelParameters& m);

}  // namespace oobleck
