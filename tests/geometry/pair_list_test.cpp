// The cell-list pair list finds exactly the pairs a brute-force search finds.
#include <gtest/gtest.h>

#include "oobleck/geometry/pair_list.hpp"
#include "test_support.hpp"

using namespace oobleck;

TEST(PairList, cell_list_matches_brute_force_at_several_strains) {
  const Configuration c = oobleck::testing::random_configuration(400, 0.3, 9);
  for (double strain : {0.0, 0.13, 0.5, 1.77}) {
    const PairList list(c.positions, c.radii, c.box, strain, 0.5, 0.5);
    int expected = 0;
    for (std::size_t i = 0; i < c.size(); ++i)
      for (std::size_t j = i + 1; j < c.size(); ++j) {
        const double d = c.box.minimum_image(c.positions[j] - c.positions[i], strain).norm();
        const bool close = d < interaction_distance(c.radii[i], c.radii[j], 0.5) + 0.5;
        expected += close;
        EXPECT_EQ(list.find(static_cast<int>(i), static_cast<int>(j)) >= 0, close) << i << " " << j;
      }
    EXPECT_EQ(static_cast<int>(list.size()), expected);
  }
}

TEST(PairList, slot_images_give_the_minimum_image_separation) {
  const Configuration c = oobleck::testing::random_configuration(300, 0.3, 4);
  const double strain = 0.31;
  const PairList list(c.positions, c.radii, c.box, strain, 0.5, 0.5);
  for (const auto& s : list.slots()) {
    const Vec3 r = c.positions[s.j] - c.positions[s.i] + c.box.image_offset(s.image, strain);
    EXPECT_NEAR((r - c.box.minimum_image(c.positions[s.j] - c.positions[s.i], strain)).norm(), 0.0, 1e-12);
  }
}
