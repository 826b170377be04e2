// Verlet pair list built with a cell list: every pair within interaction range + skin,
// each with the periodic image it was found at. Not the pair physics (see pairs/).
#pragma once

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "oobleck/geometry/configuration.hpp"

namespace oobleck {

// Persistent identity of a pair across rebuilds: particle indices never change.
using PairId = std::uint64_t;
inline PairId pair_id(int i, int j, std::size_t n) { return static_cast<PairId>(i) * n + j; }

struct PairSlot {
  int i = 0, j = 0;  // i < j
  Vec3i image;       // r = x_j − x_i + box.image_offset(image, strain)
};

// Interaction range of a pair: centre distance below which the pair interacts
// (lubrication, contact and repulsion all share it: reduced gap ξ < max_gap).
inline double interaction_distance(double ai, double aj, double max_gap) {
  return (ai + aj) * (1.0 + 0.5 * max_gap);
}

class PairList {
 public:
  PairList() = default;
  // Pairs of `positions` (any periodic images, e.g. unwrapped) within interaction_distance
  // + skin at the given strain; each slot's image refers to the positions as given.
  PairList(const std::vector<Vec3>& positions, const std::vector<double>& radii, const Box& box,
           double strain, double max_gap, double skin);

  const std::vector<PairSlot>& slots() const { return slots_; }
  std::size_t size() const { return slots_.size(); }
  const PairSlot& operator[](std::size_t s) const { return slots_[s]; }
  // Slot index of pair (i, j), or −1 when it is not in the list.
  int find(int i, int j) const;
  PairId id(std::size_t s) const { return pair_id(slots_[s].i, slots_[s].j, n_); }
  std::size_t particle_count() const { return n_; }
  double skin() const { return skin_; }
  double max_gap() const { return max_gap_; }
  // Largest list distance (interaction + skin) over species: what the cell size must cover.
  double list_distance(double ai, double aj) const { return interaction_distance(ai, aj, max_gap_) + skin_; }

 private:
  void build_brute_force(const std::vector<Vec3>& x, const std::vector<double>& radii, const Box& box,
                         double strain);
  void build_cells(const std::vector<Vec3>& x, const std::vector<double>& radii, const Box& box,
                   double strain, double cell_min);
  void add_if_close(int i, int j, const std::vector<Vec3>& x, const std::vector<double>& radii,
                    const Box& box, double strain);

  const std::vector<Vec3>* original_ = nullptr;  // positions as given, during the build only
  std::vector<PairSlot> slots_;
  std::unordered_map<PairId, int> index_;
  std::size_t n_ = 0;
  double max_gap_ = 0.5, skin_ = 0.5;
};

}  // namespace oobleck
