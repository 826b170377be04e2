#include "oobleck/geometry/pair_list.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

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
  const std::array<int, 3> nc = {static_cast<int>(box.lx() / cell_min), static_cast<int>(box.ly() / cell_min),
                                 static_cast<int>(box.lz() / cell_min)};
  const Vec3 width(box.lx() / nc[0], box.ly() / nc[1], box.lz() / nc[2]);
  auto cell_of = [&](int cx, int cy, int cz) { return (cz * nc[1] + cy) * nc[0] + cx; };
  auto wrap_index = [](int c, int m) { return ((c % m) + m) % m; };

  // Counting sort of particles into cells.
  const int ncell = nc[0] * nc[1] * nc[2];
  std::vector<int> start(ncell + 1, 0), members(x.size());
  std::vector<std::array<int, 3>> cell_index(x.size());
  for (std::size_t p = 0; p < x.size(); ++p) {
    for (int d = 0; d < 3; ++d) cell_index[p][d] = std::min(nc[d] - 1, static_cast<int>(x[p][d] / width[d]));
    ++start[cell_of(cell_index[p][0], cell_index[p][1], cell_index[p][2]) + 1];
  }
  for (int c = 0; c < ncell; ++c) start[c + 1] += start[c];
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (std::size_t p = 0; p < x.size(); ++p)
    members[fill[cell_of(cell_index[p][0], cell_index[p][1], cell_index[p][2])]++] = static_cast<int>(p);

  const double shift = std::fmod(strain * box.lz(), box.lx());
  for (std::size_t pi = 0; pi < x.size(); ++pi) {
    const int i = static_cast<int>(pi);
    const auto& ci = cell_index[pi];
    for (int dz = -1; dz <= 1; ++dz) {
      const int cz_raw = ci[2] + dz;
      // Across +z the images sit ahead by the shift in x; across −z behind it.
      const double xshift = cz_raw >= nc[2] ? -shift : (cz_raw < 0 ? shift : 0.0);
      const int cz = wrap_index(cz_raw, nc[2]);
      const int cx_lo = static_cast<int>(std::floor((x[pi].x() + xshift - cell_min) / width[0]));
      const int cx_hi = static_cast<int>(std::floor((x[pi].x() + xshift + cell_min) / width[0]));
      for (int dy = -1; dy <= 1; ++dy) {
        const int cy = wrap_index(ci[1] + dy, nc[1]);
        for (int cxr = cx_lo; cxr <= cx_hi && cxr < cx_lo + nc[0]; ++cxr) {
          const int c = cell_of(wrap_index(cxr, nc[0]), cy, cz);
          for (int m = start[c]; m < start[c + 1]; ++m) {
            const int j = members[m];
            if (j > i) add_if_close(i, j, x, radii, box, strain);
          }
        }
      }
    }
  }
}

}  // namespace oobleck
