#include "oobleck/geometry/cell_list.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace oobleck {

CellList::CellList(const Box& box, const std::vector<Vec3>& wrapped, double reach, long max_cells)
    : box_(box), reach_(reach) {
  if (!(reach > 0)) throw std::invalid_argument("CellList: reach must be positive");
  const Vec3 lengths = box.lengths();
  // Counted in double and capped first: a long box over a short reach (L / reach > INT_MAX, or a
  // product past LONG_MAX) must not overflow on the way to the cap.
  const double cap = static_cast<double>(std::clamp(max_cells, 1L, static_cast<long>(std::numeric_limits<int>::max() / 2)));
  for (int d = 0; d < 3; ++d) cells_[d] = static_cast<int>(std::clamp(std::floor(lengths[d] / reach), 1.0, cap));
  const auto count = [&] { return static_cast<double>(cells_[0]) * cells_[1] * cells_[2]; };
  while (count() > cap) {
    auto largest = std::max_element(cells_.begin(), cells_.end());
    *largest = std::max(1, *largest * 3 / 4);
  }
  for (int d = 0; d < 3; ++d) {
    width_[d] = lengths[d] / cells_[d];
    span_[d] = static_cast<int>(std::ceil(reach / width_[d]));  // 1 unless the box is tiny
  }

  // Counting sort: members of a cell stay in ascending particle order.
  const int n = static_cast<int>(wrapped.size());
  const int ncell = cells_[0] * cells_[1] * cells_[2];
  start_.assign(ncell + 1, 0);
  members_.resize(n);
  cell_of_particle_.resize(n);
  x_.resize(n);
  for (int p = 0; p < n; ++p) {
    auto& home = cell_of_particle_[p];
    for (int d = 0; d < 3; ++d) home[d] = std::min(cells_[d] - 1, static_cast<int>(wrapped[p][d] / width_[d]));
    x_[p] = wrapped[p].x();
    ++start_[cell_index(home[0], home[1], home[2]) + 1];
  }
  for (int c = 0; c < ncell; ++c) start_[c + 1] += start_[c];
  std::vector<int> fill(start_.begin(), start_.end() - 1);
  for (int p = 0; p < n; ++p) {
    const auto& home = cell_of_particle_[p];
    members_[fill[cell_index(home[0], home[1], home[2])]++] = p;
  }
}

}  // namespace oobleck
