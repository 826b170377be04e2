// Periodic simulation box with Lees-Edwards boundaries for simple shear u = γ̇ z x̂.
// Not the particles or their pairs: see configuration.hpp and pair_list.hpp.
#pragma once

#include <string>

#include "oobleck/geometry/vec3.hpp"

namespace oobleck {

// Flow x, gradient z, vorticity y. An image across +z is displaced by +strain·Lz in x
// (the top layer moves ahead of the bottom one), and moves faster by γ̇·Lz in x.
class Box {
 public:
  Box() = default;
  // Throws std::invalid_argument with invalid_lengths' reason.
  Box(double lx, double ly, double lz);

  // Why these lengths make no box, naming the accepted range; empty when they do (every
  // side > 0 and a finite volume). Readers report it at their own line.
  static std::string invalid_lengths(double lx, double ly, double lz);

  double lx() const { return lx_; }
  double ly() const { return ly_; }
  double lz() const { return lz_; }
  double volume() const { return lx_ * ly_ * lz_; }
  Vec3 lengths() const { return {lx_, ly_, lz_}; }

  // Displacement of the periodic image with integer offsets k at the given strain. The
  // Lees-Edwards shift is the unwrapped strain·Lz, so image vectors are smooth in strain.
  Vec3 image_offset(const Vec3i& k, double strain) const;

  // Minimum-image separation of d = x_j − x_i at this strain; the chosen offsets in k.
  Vec3 minimum_image(const Vec3& d, double strain, Vec3i* k = nullptr) const;

  // The position brought into [0, L) per axis, crossing z with the Lees-Edwards shift.
  Vec3 wrap(const Vec3& x, double strain) const;

 private:
  double lx_ = 0, ly_ = 0, lz_ = 0;
};

}  // namespace oobleck
