// The one definition of the state vector: displacements since the last pair-list rebuild
// (3 per particle), the contact law's history (H per pair slot: the tangential stretch,
// and whatever else the law carries), and, under stress control (where the independent variable
// is time), the strain.
// Nothing else computes offsets by hand. Not the values themselves.
#pragma once

#include <cstddef>

namespace oobleck {

class StateLayout {
 public:
  StateLayout() = default;
  StateLayout(std::size_t particles, std::size_t slots, std::size_t history_size, bool with_strain)
      : particles_(particles), slots_(slots), history_size_(history_size), with_strain_(with_strain) {}

  std::size_t particles() const { return particles_; }
  std::size_t slots() const { return slots_; }
  std::size_t history_size() const { return history_size_; }  // H, from the contact law
  bool has_strain() const { return with_strain_; }
  std::size_t size() const { return 3 * particles_ + history_size_ * slots_ + (with_strain_ ? 1 : 0); }

  std::size_t displacement(std::size_t p) const { return 3 * p; }
  std::size_t history(std::size_t s) const { return 3 * particles_ + history_size_ * s; }
  std::size_t history_begin() const { return 3 * particles_; }
  std::size_t strain() const { return 3 * particles_ + history_size_ * slots_; }  // only if has_strain()

 private:
  std::size_t particles_ = 0, slots_ = 0, history_size_ = 3;
  bool with_strain_ = false;
};

}  // namespace oobleck
