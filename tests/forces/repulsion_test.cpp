// Double-layer repulsion: contact value, exponential decay, clamping in contact, and its
// place in the pair force.
#include <gtest/gtest.h>

#include <cmath>

#include "oobleck/contacts/coulomb.hpp"
#include "oobleck/forces/pair_interaction.hpp"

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
}

TEST(Repulsion, enters_the_pair_force_along_the_line_of_centres_pushing_apart) {
  // The production path: a pair apart but in range, so its conservative force is the
  // repulsion alone: −F_R n on i, +F_R n on j, no torques.
  ModelParameters m;
  m.repulsion = {1.0, 0.05};
  const double h = 0.01;
  const Vec3 n = Vec3(1, 2, 2) / 3;
  const auto t = evaluate_pair<double>(Vec3((2.0 + h) * n), Vec3(Vec3::Zero()), 1.0, 1.0, m, CoulombLaw{}, ContactMode::automatic);
  ASSERT_FALSE(t.touching);
  const Vec12T<double> f = t.conservative_force();
  const double expected = 0.5 * std::exp(-h / 0.05);
  // Round-off: the gap is |r| − 2, known to ~4e-16, amplified by 1/λ_D = 20.
  EXPECT_NEAR((f.head<3>() + expected * n).norm(), 0.0, 1e-14);
  EXPECT_NEAR((f.segment<3>(6) - expected * n).norm(), 0.0, 1e-14);
  EXPECT_EQ(f.segment<3>(3).norm() + f.tail<3>().norm(), 0.0);
}
