// The contact network of a state: clusters of touching particles (the PRL's n_cc) and
// whether the largest one percolates across the periodic box, per direction.
// Not the contact forces themselves (contacts/).
#pragma once

#include <array>
#include <vector>

#include "oobleck/geometry/vec3.hpp"

namespace oobleck {

struct ContactBond {
  int i, j;
  Vec3 r;  // x_j − x_i through the image the pair interacts with
};

struct ContactClusters {
  int largest = 0;                       // particles in the largest cluster
  int count = 0;                         // clusters of two or more particles
  std::array<bool, 3> percolates{};      // largest cluster wraps the box along x, y, z
};

// Union-find over the bonds; a cluster percolates along an axis when going around a loop
// of bonds (unwrapped) returns to a particle displaced by a nonzero box vector.
ContactClusters contact_clusters(std::size_t particles, const std::vector<ContactBond>& bonds,
                                 const Vec3& box_lengths);

}  // namespace oobleck
