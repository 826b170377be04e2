// Electrostatic double-layer repulsion between two spheres (Derjaguin form, LF_DEM's
// convention), held at its contact value for overlapping pairs. Not contact forces.
#pragma once

#include <cmath>

#include "oobleck/pairs/pair_geometry.hpp"

namespace oobleck {

struct RepulsionParameters {
  double amplitude = 1.0;      // F_R* in hydrodynamic units: 1/Γ̇ under rate control
  double debye_length = 0.05;  // λ_D / a1
};

// Magnitude of the repulsive force F_R* (a_i a_j/(a_i + a_j)) exp(−h/λ_D), h clamped at 0.
template <class T>
T repulsion_magnitude(const PairGeometryT<T>& g, const RepulsionParameters& p) {
  using std::exp;
  if (p.amplitude == 0) return T(0);
  const double reduced_radius = g.ai * g.aj / (g.ai + g.aj);
  if (g.in_contact()) return T(p.amplitude * reduced_radius);
  return p.amplitude * reduced_radius * exp(-g.gap / p.debye_length);
}

}  // namespace oobleck
