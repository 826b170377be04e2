// The starting limits of a configuration (geometry/starting_configuration.hpp) on configurations
// built in memory: the deepest overlap is found across periodic and Lees-Edwards boundaries.
#include <gtest/gtest.h>

#include "oobleck/geometry/starting_configuration.hpp"
#include "test_support.hpp"

using namespace oobleck;

namespace {

Configuration unit_spheres(std::vector<Vec3> positions, double side, double strain = 0) {
  Configuration c;
  c.box = Box(side, side, side);
  c.radii.assign(positions.size(), 1.0);
  c.positions = std::move(positions);
  c.strain = strain;
  return c;
}

}  // namespace

TEST(StartingLimits, the_deepest_overlap_is_found_across_the_lees_edwards_boundary) {
  // Particle 1 sits just above z = L; its image below is shifted by strain·L = 3 in x: at the
  // strain 0.3 it overlaps particle 0 by 0.5, at strain 0 it is 3 away in x.
  const Configuration sheared = unit_spheres({{4, 4, 0.5}, {7, 4, 9.0}, {5, 8.5, 5}}, 10, 0.3);
  ASSERT_FALSE(starting_problem(sheared));
  const DeepestOverlap o = deepest_overlap(sheared);
  EXPECT_EQ(o.overlapping, 1u);
  EXPECT_EQ(o.i, 0u);
  EXPECT_EQ(o.j, 1u);
  EXPECT_NEAR(o.depth, 0.5, 1e-12);
  EXPECT_NEAR(o.relative, 0.5, 1e-12);
  EXPECT_EQ(deepest_overlap(unit_spheres({{4, 4, 0.5}, {7, 4, 9.0}, {5, 8.5, 5}}, 10, 0.0)).overlapping, 0u);
}

TEST(StartingLimits, a_random_packing_without_overlaps_has_none_and_the_cell_search_matches_all_pairs) {
  const Configuration c = oobleck::testing::random_configuration(300, 0.3, 11);
  ASSERT_FALSE(starting_problem(c));
  EXPECT_EQ(deepest_overlap(c).overlapping, 0u);
  // Inflate every radius by 20 %: the cell search must find the same pairs as all n² of them.
  Configuration inflated = c;
  for (double& a : inflated.radii) a *= 1.2;
  std::size_t expected = 0;
  for (std::size_t i = 0; i < c.size(); ++i)
    for (std::size_t j = i + 1; j < c.size(); ++j)
      if (c.box.minimum_image(c.positions[j] - c.positions[i], 0).norm() < inflated.radii[i] + inflated.radii[j])
        ++expected;
  EXPECT_GT(expected, 0u);
  EXPECT_EQ(deepest_overlap(inflated).overlapping, expected);
}

TEST(StartingLimits, each_limit_names_the_first_particle_that_breaks_it) {
  Configuration c = unit_spheres({{1, 1, 1}, {5, 5, 5}}, 10);
  c.radii[1] = 2000;
  auto problem = starting_problem(c);
  ASSERT_TRUE(problem);
  EXPECT_EQ(problem->particle, 1u);
  c.radii[1] = 1;
  c.positions[0].y() = 20;  // exactly 2 L: just outside [−L, 2L)
  problem = starting_problem(c);
  ASSERT_TRUE(problem);
  EXPECT_EQ(problem->particle, 0u);
  c.positions[0].y() = 19.9;
  EXPECT_FALSE(starting_problem(c));
  c.strain = -2e6;
  EXPECT_TRUE(starting_problem(c));
}

// A box below twice the contact distance (no run accepts it) would make the cell search visit
// (reach / L)³ images (a fuzzer's 1e-3 box with radius 1000: 1e19): the nearest images are used.
TEST(StartingLimits, a_box_smaller_than_the_contact_distance_still_finds_coincident_particles_at_once) {
  Configuration c = unit_spheres({{0, 0, 0}, {0, 0, 0}}, 1e-3);
  c.radii = {1000, 1000};
  ASSERT_FALSE(starting_problem(c));
  const DeepestOverlap o = deepest_overlap(c);
  EXPECT_EQ(o.overlapping, 1u);
  EXPECT_EQ(o.depth, 2000.0);
}
