#include "oobleck/geometry/starting_configuration.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "oobleck/geometry/cell_list.hpp"

namespace oobleck {

std::optional<StartingProblem> position_problem(const Configuration& c, std::size_t i) {
  const Vec3 lengths = c.box.lengths();
  for (int d = 0; d < 3; ++d) {
    const double x = c.positions[i][d], side = lengths[d];
    if (!(x >= -kMaxBoxExcursion * side && x < (1 + kMaxBoxExcursion) * side))
      return StartingProblem{i, fmt::format("position {} = {:.6g} is too far outside the box (accepted: {:g} ≤ {} < {:g}, "
                                            "within {:g} box length of [0, {:g}); the run wraps it into the box)",
                                            "xyz"[d], x, -kMaxBoxExcursion * side, "xyz"[d],
                                            (1 + kMaxBoxExcursion) * side, kMaxBoxExcursion, side)};
  }
  return std::nullopt;
}

std::optional<StartingProblem> position_problem(const Configuration& c) {
  for (std::size_t i = 0; i < c.size(); ++i)
    if (auto problem = position_problem(c, i)) return problem;
  return std::nullopt;
}

std::optional<StartingProblem> starting_problem(const Configuration& c) {
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (!(c.radii[i] >= kMinStartRadius && c.radii[i] <= kMaxStartRadius))
      return StartingProblem{i, fmt::format("radius a = {:.6g} is out of range (accepted: {:g} to {:g}, in units of the "
                                            "small radius a1 = 1)",
                                            c.radii[i], kMinStartRadius, kMaxStartRadius)};
    if (auto problem = position_problem(c, i)) return problem;
  }
  if (!(std::abs(c.strain) <= kMaxStartStrain))
    return StartingProblem{0, fmt::format("Lees-Edwards strain disp / lz = {:.6g} is out of range (accepted: |strain| ≤ {:g})",
                                          c.strain, kMaxStartStrain)};
  return std::nullopt;
}

DeepestOverlap deepest_overlap(const Configuration& c) {
  DeepestOverlap deepest;
  if (c.size() < 2) return deepest;
  std::vector<Vec3> wrapped(c.size());
  for (std::size_t i = 0; i < c.size(); ++i) wrapped[i] = c.box.wrap(c.positions[i], c.strain);
  const auto measure = [&](std::size_t i, std::size_t j, const Vec3& r) {
    const double contact = c.radii[i] + c.radii[j], depth = contact - r.norm();
    if (!(depth > 0)) return;
    ++deepest.overlapping;
    if (depth / (0.5 * contact) > deepest.relative) deepest = {i, j, depth, depth / (0.5 * contact), deepest.overlapping};
  };
  const double reach = 2 * c.max_radius();
  if (2 * reach > std::min({c.box.lx(), c.box.ly(), c.box.lz()})) {
    // A box below twice the largest contact distance: the cell search would visit (reach / L)³
    // images. Such a box cannot hold the pair range (case_file_fit refuses the run); the nearest
    // image of each pair, up to 4096 particles, still catches coincident ones.
    if (c.size() > 4096) return deepest;
    for (std::size_t i = 0; i < c.size(); ++i)
      for (std::size_t j = i + 1; j < c.size(); ++j) measure(i, j, c.box.minimum_image(wrapped[j] - wrapped[i], c.strain));
    return deepest;
  }
  // A dilute box gets coarse cells: memory stays proportional to n.
  const CellList cells(c.box, wrapped, reach, 8 * static_cast<long>(c.size()) + 64);
  for (std::size_t i = 0; i < c.size(); ++i) {
    cells.for_each_candidate(static_cast<int>(i), c.strain, [&](int j, const Vec3i& k) {
      // Each pair once; a particle against its own image is not a pair.
      if (static_cast<std::size_t>(j) > i) measure(i, j, wrapped[j] + c.box.image_offset(k, c.strain) - wrapped[i]);
    });
  }
  return deepest;
}

}  // namespace oobleck
