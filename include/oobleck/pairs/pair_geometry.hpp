// Geometry of one pair from its separation vector: normal, gap, reduced gap, radii.
// Not a force law: lubrication, contact and repulsion read this and live in their folders.
#pragma once

#include <cmath>

#include "oobleck/geometry/vec3.hpp"

namespace oobleck {

// T is double, or an Eigen AutoDiffScalar when a law's derivative is wanted.
template <class T>
struct PairGeometryT {
  Vec3T<T> r;          // x_j − x_i (image included)
  T distance;          // |r|
  Vec3T<T> normal;     // n = r/|r|, from i to j
  T gap;               // h = |r| − a_i − a_j (negative in contact)
  T reduced_gap;       // ξ = 2h/(a_i + a_j)
  double ai = 1, aj = 1;
  double mean_radius() const { return 0.5 * (ai + aj); }  // ā
  double size_ratio() const { return aj / ai; }           // λ = a_j/a_i
  bool in_contact() const { return value_of(gap) < 0; }
};

template <class T>
PairGeometryT<T> make_pair_geometry(const Vec3T<T>& r, double ai, double aj) {
  using std::sqrt;
  PairGeometryT<T> g;
  g.r = r;
  g.distance = sqrt(r.squaredNorm());
  g.normal = r / g.distance;
  g.gap = g.distance - (ai + aj);
  g.reduced_gap = 2.0 * g.gap / (ai + aj);
  g.ai = ai;
  g.aj = aj;
  return g;
}

using PairGeometry = PairGeometryT<double>;

}  // namespace oobleck
