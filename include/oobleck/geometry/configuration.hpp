// A particle configuration: positions, radii, the box and its accumulated strain.
// Not a dynamic state: velocities and contact stretches live in state/.
#pragma once

#include <vector>

#include "oobleck/geometry/box.hpp"

namespace oobleck {

struct Configuration {
  std::vector<Vec3> positions;  // a1 units; inside [0, L) when freshly loaded or wrapped
  std::vector<double> radii;    // a1 = 1 is the small species
  Box box;
  double strain = 0.0;  // Lees-Edwards shear displacement / Lz

  std::size_t size() const { return positions.size(); }
  double volume_fraction() const;
  double max_radius() const;
  // Throws std::invalid_argument with the first problem found (sizes, radii, positions).
  void validate() const;
};

}  // namespace oobleck
