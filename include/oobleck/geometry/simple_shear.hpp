// The imposed simple shear u∞ = γ̇ z x̂ (flow along x, gradient along z, vorticity along
// −y), in one place: its velocity, its difference across a pair, E∞ and Ω∞. Every layer
// above takes the kinematics from here. Not the Lees-Edwards images (box.hpp).
#pragma once

#include "oobleck/geometry/vec3.hpp"

namespace oobleck {

// u∞_x at height z (the other components are zero). Across a pair with separation r the
// difference is imposed_velocity_x(r_z, γ̇) exactly, Lees-Edwards image included.
template <class T>
T imposed_velocity_x(const T& z, double shear_rate) {
  return shear_rate * z;
}

// E∞ = (∇u∞ + ∇u∞ᵀ)/2: the xz and zx entries γ̇/2.
template <class T>
Mat3T<T> imposed_rate_of_strain(double shear_rate) {
  Mat3T<T> e = Mat3T<T>::Zero();
  e(0, 2) = e(2, 0) = T(0.5 * shear_rate);
  return e;
}

// Ω∞ = (∇ × u∞)/2 = (γ̇/2) ŷ: the rotation a force- and torque-free sphere follows.
template <class T>
Vec3T<T> imposed_rotation(double shear_rate) {
  return Vec3T<T>(T(0), T(0.5 * shear_rate), T(0));
}

}  // namespace oobleck
