// The contact-law history of the touching pairs, by persistent pair id, with its size H
// per pair: what a checkpoint stores and a restart or resume restores. Not the state
// vector (state_layout.hpp) nor the law that gives the values a meaning (contacts/).
#pragma once

#include <cstddef>
#include <vector>

#include "oobleck/geometry/pair_list.hpp"

namespace oobleck {

struct ContactHistory {
  std::size_t size = 3;        // H values per pair
  std::vector<PairId> ids;     // one per pair
  std::vector<double> values;  // H per pair, in the order of ids

  std::size_t pairs() const { return ids.size(); }
  const double* of(std::size_t k) const { return values.data() + size * k; }
  void add(PairId id, const double* history) {
    ids.push_back(id);
    values.insert(values.end(), history, history + size);
  }
};

}  // namespace oobleck
