#include "oobleck/geometry/configuration.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

namespace oobleck {

double Configuration::volume_fraction() const {
  double v = 0;
  for (double a : radii) v += 4.0 / 3.0 * std::numbers::pi * a * a * a;
  return v / box.volume();
}

double Configuration::max_radius() const {
  return radii.empty() ? 0.0 : *std::max_element(radii.begin(), radii.end());
}

void Configuration::validate() const {
  if (positions.size() != radii.size())
    throw std::invalid_argument(fmt::format("{} positions but {} radii", positions.size(), radii.size()));
  if (positions.empty()) throw std::invalid_argument("configuration has no particles");
  for (std::size_t i = 0; i < size(); ++i) {
    if (!(radii[i] > 0) || !std::isfinite(radii[i]))
      throw std::invalid_argument(fmt::format("particle {}: radius {} is not positive", i, radii[i]));
    if (!positions[i].allFinite())
      throw std::invalid_argument(fmt::format("particle {}: position is not finite", i));
  }
  if (!std::isfinite(strain)) throw std::invalid_argument("strain is not finite");
}

}  // namespace oobleck
