// Double-layer repulsion: contact value, exponential decay and clamping in contact.
#include <gtest/gtest.h>

#include <cmath>

#include "oobleck/forces/repulsion.hpp"

using namespace oobleck;

TEST(Repulsion, contact_value_is_reduced_radius_times_amplitude) {
  const RepulsionParameters p{2.0, 0.05};
  const auto g = make_pair_geometry<double>(Vec3(2.4, 0, 0), 1.0, 1.4);
  EXPECT_NEAR(repulsion_magnitude(g, p), 2.0 * 1.4 / 2.4, 1e-14);
  // Small-small pairs feel F_R*/2 at contact.
  const auto small = make_pair_geometry<double>(Vec3(0, 2.0, 0), 1.0, 1.0);
  EXPECT_NEAR(repulsion_magnitude(small, p), 1.0, 1e-14);
}

TEST(Repulsion, decays_exponentially_with_the_debye_length) {
  const RepulsionParameters p{1.0, 0.05};
  for (double h : {0.01, 0.05, 0.2}) {
    const auto g = make_pair_geometry<double>(Vec3(0, 0, 2.0 + h), 1.0, 1.0);
    EXPECT_NEAR(repulsion_magnitude(g, p), 0.5 * std::exp(-h / 0.05), 1e-14);
  }
}

TEST(Repulsion, is_held_at_its_contact_value_in_overlap_and_pushes_apart) {
  const RepulsionParameters p{1.0, 0.05};
  const auto g = make_pair_geometry<double>(Vec3(1.97, 0, 0), 1.0, 1.0);
  EXPECT_NEAR(repulsion_magnitude(g, p), 0.5, 1e-15);
  EXPECT_LT(repulsion_force(g, p).x(), 0.0);  // on i, away from j
}
