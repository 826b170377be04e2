// Cell list: particles sorted into cells at least `reach` wide, and for each particle the
// candidates j with the periodic image (Lees-Edwards aware, tiny boxes included) they may lie at.
// Not a neighbour list: it measures no distances and keeps no history (see pair_list.hpp).
#pragma once

#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "oobleck/geometry/box.hpp"

namespace oobleck {

class CellList {
 public:
  // `wrapped`: positions in [0, L) per axis (Box::wrap). Cells are at least `reach` wide; while
  // there are more than max_cells, the axis with most cells is coarsened by a quarter (dilute boxes).
  CellList(const Box& box, const std::vector<Vec3>& wrapped, double reach,
           long max_cells = std::numeric_limits<long>::max());

  const std::array<int, 3>& cells_per_axis() const { return cells_; }
  std::size_t size() const { return cell_of_particle_.size(); }

  // Calls visit(j, k) for particles j (j == i included) at periodic images k such that
  // x_j + box.image_offset(k, strain) may lie within reach of x_i: each (j, k) at most once, and
  // every (j, k) closer than reach among them — in a box below 2·reach, several images of one j.
  // Order: image cells by z, then y, then x, and j ascending within a cell.
  template <class Visit>
  void for_each_candidate(int i, double strain, Visit&& visit) const;

 private:
  // Raw (unwrapped) cell index along axis d → periodic image and cell inside the box.
  void split(int raw, int d, int& image, int& cell) const {
    image = raw >= 0 ? raw / cells_[d] : -((-raw + cells_[d] - 1) / cells_[d]);  // floor division
    cell = raw - image * cells_[d];
  }
  int cell_index(int cx, int cy, int cz) const { return (cz * cells_[1] + cy) * cells_[0] + cx; }

  Box box_;
  double reach_ = 0;
  std::array<int, 3> cells_{}, span_{};  // span: cells either side that cover reach
  Vec3 width_;
  std::vector<std::array<int, 3>> cell_of_particle_;
  std::vector<double> x_;             // wrapped x coordinates: the Lees-Edwards rows are searched around them
  std::vector<int> start_, members_;  // members_[start_[c] .. start_[c+1]) are in cell c, ascending
};

template <class Visit>
void CellList::for_each_candidate(int i, double strain, Visit&& visit) const {
  const std::array<int, 3>& home = cell_of_particle_[i];
  const double shift = strain * box_.lz();
  Vec3i image;
  std::array<int, 3> raw{}, cell{};
  for (raw[2] = home[2] - span_[2]; raw[2] <= home[2] + span_[2]; ++raw[2]) {
    split(raw[2], 2, image.z(), cell[2]);
    int x_lo = home[0] - span_[0], x_hi = home[0] + span_[0];
    if (image.z() != 0 && shift != 0) {
      // An image row across z sits image_z·shift ahead in x: search around x_i moved back by it.
      const double x_seen = x_[i] - image.z() * shift;
      x_lo = static_cast<int>(std::floor((x_seen - reach_) / width_[0]));
      x_hi = static_cast<int>(std::floor((x_seen + reach_) / width_[0]));
    }
    for (raw[1] = home[1] - span_[1]; raw[1] <= home[1] + span_[1]; ++raw[1]) {
      split(raw[1], 1, image.y(), cell[1]);
      for (raw[0] = x_lo; raw[0] <= x_hi; ++raw[0]) {
        split(raw[0], 0, image.x(), cell[0]);
        const int c = cell_index(cell[0], cell[1], cell[2]);
        for (int m = start_[c]; m < start_[c + 1]; ++m) visit(members_[m], image);
      }
    }
  }
}

}  // namespace oobleck
