#include "oobleck/geometry/pair_list.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "oobleck/geometry/cell_list.hpp"

namespace oobleck {

PairList::PairList(const std::vector<Vec3>& positions, const std::vector<double>& radii, const Box& box,
                   double strain, double max_gap, double skin)
    : n_(positions.size()), max_gap_(max_gap), skin_(skin) {
  if (positions.size() != radii.size()) throw std::invalid_argument("PairList: positions/radii size mismatch");
  std::vector<Vec3> x(positions.size());
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = box.wrap(positions[i], strain);
  const double amax = radii.empty() ? 1.0 : *std::max_element(radii.begin(), radii.end());
  const double cell_min = list_distance(amax, amax);
  // The minimum image is unique only if no list distance reaches half a box side.
  if (2 * cell_min > std::min({box.lx(), box.ly(), box.lz()}))
    throw std::invalid_argument("box too small for the pair range: a side is below twice the list distance");
  const bool cells_fit = box.lx() >= 3 * cell_min && box.ly() >= 3 * cell_min && box.lz() >= 3 * cell_min;
  // Cells use wrapped coordinates; images are computed for the positions as given.
  original_ = &positions;
  if (cells_fit && positions.size() > 64)
    build_cells(x, radii, box, strain, cell_min);
  else
    build_brute_force(x, radii, box, strain);
  original_ = nullptr;
  // Sorted slots make the matrix pattern and the output order independent of the build path.
  std::sort(slots_.begin(), slots_.end(),
            [](const PairSlot& a, const PairSlot& b) { return a.i != b.i ? a.i < b.i : a.j < b.j; });
  // A pair met through two images of one cell (round-off at the cell reach) is listed once.
  slots_.erase(std::unique(slots_.begin(), slots_.end(),
                           [](const PairSlot& a, const PairSlot& b) { return a.i == b.i && a.j == b.j; }),
               slots_.end());
  index_.reserve(slots_.size());
  for (std::size_t s = 0; s < slots_.size(); ++s) index_[pair_id(slots_[s].i, slots_[s].j, n_)] = static_cast<int>(s);
}

int PairList::find(int i, int j) const {
  if (i > j) std::swap(i, j);
  auto it = index_.find(pair_id(i, j, n_));
  return it == index_.end() ? -1 : it->second;
}

void PairList::add_if_close(int i, int j, const std::vector<Vec3>&, const std::vector<double>& radii,
                            const Box& box, double strain) {
  const std::vector<Vec3>& x = *original_;
  Vec3i k;
  const Vec3 r = box.minimum_image(x[j] - x[i], strain, &k);
  const double cutoff = list_distance(radii[i], radii[j]);
  if (r.squaredNorm() < cutoff * cutoff) slots_.push_back({i, j, k});
}

void PairList::build_brute_force(const std::vector<Vec3>& x, const std::vector<double>& radii, const Box& box,
                                 double strain) {
  const int n = static_cast<int>(x.size());
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) add_if_close(i, j, x, radii, box, strain);
}

void PairList::build_cells(const std::vector<Vec3>& x, const std::vector<double>& radii, const Box& box,
                           double strain, double cell_min) {
  // At most one cell per particle: a dilute box (side 1e5, 100 spheres) asked for 3e13 cells (SIGSEGV).
  const CellList cells(box, x, cell_min, std::max<long>(27, static_cast<long>(x.size())));
  const int n = static_cast<int>(x.size());
  for (int i = 0; i < n; ++i)
    cells.for_each_candidate(i, strain, [&](int j, const Vec3i&) {
      if (j > i) add_if_close(i, j, x, radii, box, strain);
    });
}

}  // namespace oobleck
