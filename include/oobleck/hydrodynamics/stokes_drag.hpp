// One-body Stokes drag and the Einstein (single-sphere) stresslet, hydrodynamic units.
// Not pair hydrodynamics: see lubrication.hpp.
#pragma once

#include <numbers>

#include "oobleck/geometry/vec3.hpp"

namespace oobleck {

inline double translational_drag(double a) { return a; }                   // 6πη0 a, with 6πη0 = 1
inline double rotational_drag(double a) { return 4.0 / 3.0 * a * a * a; }  // 8πη0 a³
// Stresslet of a force- and torque-free sphere in the strain E∞: (20/3)πη0 a³ E∞.
inline Mat3 einstein_stresslet(double a, const Mat3& rate_of_strain) {
  return (10.0 / 9.0) * a * a * a * rate_of_strain;
}

}  // namespace oobleck
