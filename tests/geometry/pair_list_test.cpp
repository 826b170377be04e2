// The cell-list pair list finds exactly the pairs a brute-force search finds.
#include <gtest/gtest.h>

#include <random>
#include <vector>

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

namespace {
// Brute-force reference: every pair within the list distance at its minimum image, sorted.
std::vector<PairSlot> brute_force_slots(const std::vector<Vec3>& x, const std::vector<double>& radii, const Box& box,
                                        double strain, double max_gap, double skin) {
  std::vector<PairSlot> slots;
  for (int i = 0; i < static_cast<int>(x.size()); ++i)
    for (int j = i + 1; j < static_cast<int>(x.size()); ++j) {
      Vec3i k;
      const double d = box.minimum_image(x[j] - x[i], strain, &k).norm();
      if (d < interaction_distance(radii[i], radii[j], max_gap) + skin) slots.push_back({i, j, k});
    }
  return slots;
}
}  // namespace

TEST(PairList, cell_list_slots_equal_brute_force_slots_and_images_on_random_sheared_configurations) {
  // Non-cubic box, list distance 2·1.4·1.25 + 0.5 = 4: five cells of 4.1 along x (more than the
  // three a row spans, so a wrong shift misses pairs), and the shifts 0.1·15.7 and 0.37·15.7 are
  // not multiples of the cell width; 4.1/15.7 is one cell exactly.
  const Box box(20.5, 13.1, 15.7);
  for (unsigned seed : {1u, 2u, 3u}) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::uniform_int_distribution<int> image(-2, 2);
    std::vector<Vec3> x(400);
    std::vector<double> radii(x.size());
    for (std::size_t p = 0; p < x.size(); ++p) {
      radii[p] = p % 3 == 0 ? 1.4 : 1.0;
      // Positions as an integrator leaves them: unwrapped by a few box lengths in x, y and z.
      x[p] = Vec3((u(rng) + image(rng)) * box.lx(), (u(rng) + image(rng)) * box.ly(), (u(rng) + image(rng)) * box.lz());
    }
    for (double strain : {0.0, 0.1, 0.37, 4.1 / 15.7, 0.5, 1.0, -0.83, 3.3}) {
      const PairList list(x, radii, box, strain, 0.5, 0.5);
      const std::vector<PairSlot> expected = brute_force_slots(x, radii, box, strain, 0.5, 0.5);
      ASSERT_EQ(list.size(), expected.size()) << "seed " << seed << " strain " << strain;
      ASSERT_GT(list.size(), 0u);
      for (std::size_t s = 0; s < expected.size(); ++s) {
        EXPECT_EQ(list[s].i, expected[s].i) << "slot " << s << " strain " << strain;
        EXPECT_EQ(list[s].j, expected[s].j) << "slot " << s << " strain " << strain;
        EXPECT_EQ(list[s].image, expected[s].image) << "slot " << s << " strain " << strain;
      }
    }
  }
}
