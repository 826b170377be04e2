#include "oobleck/geometry/box.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace oobleck {

Box::Box(double lx, double ly, double lz) : lx_(lx), ly_(ly), lz_(lz) {
  if (const std::string why = invalid_lengths(lx, ly, lz); !why.empty()) throw std::invalid_argument(why);
}

std::string Box::invalid_lengths(double lx, double ly, double lz) {
  for (const auto& [name, length] : {std::pair{"lx", lx}, {"ly", ly}, {"lz", lz}})
    if (!(length > 0)) return fmt::format("{} = {} is out of range (accepted: > 0)", name, length);
  if (!std::isfinite(lx * ly * lz))
    return fmt::format("lx · ly · lz = {} · {} · {} is not a finite volume (accepted: a product below {:g})", lx,
                       ly, lz, std::numeric_limits<double>::max());
  return {};
}

Vec3 Box::image_offset(const Vec3i& k, double strain) const {
  return {k.x() * lx_ + k.z() * strain * lz_, k.y() * ly_, k.z() * lz_};
}

Vec3 Box::minimum_image(const Vec3& d, double strain, Vec3i* k_out) const {
  Vec3i k;
  k.z() = -static_cast<int>(std::lround(d.z() / lz_));
  double dx = d.x() + k.z() * strain * lz_;
  k.x() = -static_cast<int>(std::lround(dx / lx_));
  k.y() = -static_cast<int>(std::lround(d.y() / ly_));
  if (k_out) *k_out = k;
  return d + image_offset(k, strain);
}

Vec3 Box::wrap(const Vec3& x, double strain) const {
  Vec3 w = x;
  const double kz = std::floor(w.z() / lz_);
  w.z() -= kz * lz_;
  w.x() -= kz * strain * lz_;  // crossing +z brings the particle back shifted by −strain·Lz
  w.x() -= std::floor(w.x() / lx_) * lx_;
  w.y() -= std::floor(w.y() / ly_) * ly_;
  // Round-off can leave a coordinate equal to L: fold it to 0.
  if (w.x() >= lx_) w.x() -= lx_;
  if (w.y() >= ly_) w.y() -= ly_;
  if (w.z() >= lz_) w.z() -= lz_;
  return w;
}

}  // namespace oobleck
