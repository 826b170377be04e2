// The one definition of the state vector: displacements since the last pair-list rebuild
// (3 per particle), tangential stretches (3 per pair slot), and, under stress control,
// the elapsed time. Nothing else computes offsets by hand. Not the values themselves.
#pragma once

#include <cstddef>

namespace oobleck {

class StateLayout {
 public:
  StateLayout() = default;
  StateLayout(std::size_t particles, std::size_t slots, bool with_time)
      : particles_(particles), slots_(slots), with_time_(with_time) {}

  std::size_t particles() const { return particles_; }
  std::size_t slots() const { return slots_; }
  bool has_time() const { return with_time_; }
  std::size_t size() const { return 3 * particles_ + 3 * slots_ + (with_time_ ? 1 : 0); }

  std::size_t displacement(std::size_t p) const { return 3 * p; }
  std::size_t stretch(std::size_t s) const { return 3 * particles_ + 3 * s; }
  std::size_t stretch_begin() const { return 3 * particles_; }
  std::size_t time() const { return 3 * particles_ + 3 * slots_; }  // only if has_time()

 private:
  std::size_t particles_ = 0, slots_ = 0;
  bool with_time_ = false;
};

}  // namespace oobleck
