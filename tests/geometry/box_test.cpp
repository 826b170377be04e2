// Periodic box with Lees-Edwards shift: minimum image, wrapping, image offsets.
#include <gtest/gtest.h>

#include <random>

#include "oobleck/geometry/box.hpp"

using namespace oobleck;

TEST(Box, image_across_top_is_shifted_by_strain_times_lz) {
  const Box box(10, 8, 6);
  const Vec3 off = box.image_offset(Vec3i(0, 0, 1), 0.25);
  EXPECT_DOUBLE_EQ(off.x(), 0.25 * 6);
  EXPECT_DOUBLE_EQ(off.z(), 6);
}

TEST(Box, minimum_image_is_the_shortest_lees_edwards_image_within_half_a_side) {
  const Box box(10, 8, 6);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-20, 20);
  for (double strain : {0.0, 0.3, 1.7, -0.4}) {
    for (int t = 0; t < 200; ++t) {
      const Vec3 d(u(rng), u(rng), u(rng));
      Vec3i k;
      const Vec3 m = box.minimum_image(d, strain, &k);
      EXPECT_NEAR((m - (d + box.image_offset(k, strain))).norm(), 0.0, 1e-12);
      double best = 1e300;
      for (int kz = -5; kz <= 5; ++kz)
        for (int kx = -8; kx <= 8; ++kx)
          for (int ky = -5; ky <= 5; ++ky) best = std::min(best, (d + box.image_offset(Vec3i(kx, ky, kz), strain)).norm());
      // Guaranteed for pairs closer than half the smallest side (all the physics needs).
      if (best < 3.0) {
        EXPECT_NEAR(m.norm(), best, 1e-9);
      }
    }
  }
}

TEST(Box, wrap_lands_inside_and_preserves_relative_images) {
  const Box box(10, 8, 6);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-30, 30);
  for (double strain : {0.0, 0.37, 2.1}) {
    for (int t = 0; t < 200; ++t) {
      const Vec3 x(u(rng), u(rng), u(rng)), y(u(rng), u(rng), u(rng));
      const Vec3 wx = box.wrap(x, strain);
      EXPECT_GE(wx.minCoeff(), 0.0);
      EXPECT_LT(wx.x(), 10.0);
      EXPECT_LT(wx.y(), 8.0);
      EXPECT_LT(wx.z(), 6.0);
      const Vec3 a = box.minimum_image(y - x, strain);
      const Vec3 b = box.minimum_image(box.wrap(y, strain) - wx, strain);
      EXPECT_NEAR((a - b).norm(), 0.0, 1e-9);
    }
  }
}
