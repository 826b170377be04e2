// Random bidisperse packings: species counts, exact volume fraction, no overlap (checked over
// all pairs by brute force), the requested minimum gap, box shapes, determinism, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "oobleck/geometry/packing.hpp"

using namespace oobleck;

namespace {
PackingOptions options_for(int n, double phi, unsigned seed = 1) {
  PackingOptions o;
  o.n = n;
  o.phi = phi;
  o.seed = seed;
  return o;
}

// Smallest surface gap over all pairs with the periodic minimum image, independent of the
// generator's cell list.
double brute_force_min_gap(const Configuration& c) {
  double h = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < c.size(); ++i)
    for (std::size_t j = i + 1; j < c.size(); ++j)
      h = std::min(h, c.box.minimum_image(c.positions[j] - c.positions[i], 0.0).norm() - c.radii[i] - c.radii[j]);
  return h;
}

void expect_inside_box(const Configuration& c) {
  const Vec3 l = c.box.lengths();
  for (const Vec3& x : c.positions)
    for (int d = 0; d < 3; ++d) {
      EXPECT_GE(x[d], 0.0);
      EXPECT_LT(x[d], l[d]);
    }
}
}  // namespace

TEST(Packing, species_counts_match_lf_dem_for_512_at_ratio_1_4) {
  PackingReport report;
  const Configuration c = generate_packing(options_for(512, 0.3), &report);
  EXPECT_EQ(report.small_count, 375);
  EXPECT_EQ(report.large_count, 137);
  ASSERT_EQ(c.size(), 512u);
  int small = 0, large = 0;
  for (double a : c.radii) {
    if (a == 1.0) ++small;
    if (a == 1.4) ++large;
  }
  EXPECT_EQ(small, 375);
  EXPECT_EQ(large, 137);
}

TEST(Packing, species_have_equal_volume_fractions_to_one_particle) {
  for (double ratio : {1.0, 1.4, 2.0}) {
    PackingOptions o = options_for(300, 0.3);
    o.size_ratio = ratio;
    PackingReport report;
    generate_packing(o, &report);
    const double v_small = report.small_count, v_large = report.large_count * ratio * ratio * ratio;
    EXPECT_LE(std::abs(v_small - v_large), 0.5 * (1 + ratio * ratio * ratio)) << "ratio " << ratio;
  }
}

TEST(Packing, achieved_volume_fraction_equals_request_to_roundoff) {
  for (double phi : {0.1, 0.45, 0.58}) {
    PackingReport report;
    const Configuration c = generate_packing(options_for(200, phi), &report);
    EXPECT_NEAR(c.volume_fraction(), phi, 1e-12);
    EXPECT_NEAR(report.phi, phi, 1e-12);
  }
}

TEST(Packing, no_overlap_over_all_pairs_at_phi_0_45_and_0_58) {
  for (double phi : {0.45, 0.58}) {
    for (int n : {128, 256}) {
      PackingReport report;
      const Configuration c = generate_packing(options_for(n, phi, 7), &report);
      const double h = brute_force_min_gap(c);
      EXPECT_GE(h, 0.0) << "n " << n << " phi " << phi;
      EXPECT_NEAR(report.min_gap, h, 1e-12);
      EXPECT_EQ(c.strain, 0.0);
      expect_inside_box(c);
    }
  }
}

TEST(Packing, no_overlap_at_phi_0_60_in_small_and_slab_boxes) {
  for (BoxShape shape : {BoxShape::cubic, BoxShape::slab}) {
    for (int n : {16, 64, 256}) {
      PackingOptions o = options_for(n, 0.60, 3);
      o.box = shape;
      const Configuration c = generate_packing(o);
      EXPECT_GE(brute_force_min_gap(c), 0.0) << box_shape_name(shape) << " n " << n;
      expect_inside_box(c);
    }
  }
}

TEST(Packing, requested_min_gap_is_respected) {
  for (double min_gap : {0.01, 0.05}) {
    PackingOptions o = options_for(256, 0.55, 2);
    o.min_gap = min_gap;
    PackingReport report;
    const Configuration c = generate_packing(o, &report);
    const double h = brute_force_min_gap(c);
    EXPECT_GE(h, min_gap);
    EXPECT_NEAR(report.min_gap, h, 1e-12);
  }
}

TEST(Packing, slab_box_has_square_shear_plane_and_half_depth) {
  PackingOptions o = options_for(256, 0.5);
  o.box = BoxShape::slab;
  const Configuration c = generate_packing(o);
  EXPECT_DOUBLE_EQ(c.box.lx(), c.box.lz());
  EXPECT_DOUBLE_EQ(c.box.ly(), c.box.lx() / 2);
  EXPECT_NEAR(c.volume_fraction(), 0.5, 1e-12);
  const Configuration cubic = generate_packing(options_for(256, 0.5));
  EXPECT_DOUBLE_EQ(cubic.box.lx(), cubic.box.ly());
  EXPECT_DOUBLE_EQ(cubic.box.lx(), cubic.box.lz());
}

TEST(Packing, same_seed_gives_bitwise_identical_configuration_and_different_seeds_differ) {
  const Configuration a = generate_packing(options_for(200, 0.58, 11));
  const Configuration b = generate_packing(options_for(200, 0.58, 11));
  const Configuration other = generate_packing(options_for(200, 0.58, 12));
  ASSERT_EQ(a.size(), b.size());
  bool identical = true, differs = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    identical = identical && a.positions[i] == b.positions[i] && a.radii[i] == b.radii[i];
    differs = differs || a.positions[i] != other.positions[i];
  }
  EXPECT_TRUE(identical);
  EXPECT_TRUE(differs);
}

TEST(Packing, bad_arguments_throw_invalid_argument) {
  EXPECT_THROW(generate_packing(options_for(1, 0.5)), std::invalid_argument);
  EXPECT_THROW(generate_packing(options_for(100, 0.0)), std::invalid_argument);
  EXPECT_THROW(generate_packing(options_for(100, -0.1)), std::invalid_argument);
  EXPECT_THROW(generate_packing(options_for(100, 0.65)), std::invalid_argument);
  EXPECT_THROW(generate_packing(options_for(100, std::nan(""))), std::invalid_argument);
  PackingOptions o = options_for(100, 0.5);
  o.size_ratio = 0.9;
  EXPECT_THROW(generate_packing(o), std::invalid_argument);
  o = options_for(100, 0.5);
  o.min_gap = -0.1;
  EXPECT_THROW(generate_packing(o), std::invalid_argument);
}

TEST(Packing, box_shape_names_parse_and_unknown_names_list_both) {
  EXPECT_EQ(parse_box_shape("cubic"), BoxShape::cubic);
  EXPECT_EQ(parse_box_shape("slab"), BoxShape::slab);
  EXPECT_EQ(parse_box_shape(box_shape_name(BoxShape::slab)), BoxShape::slab);
  try {
    parse_box_shape("cube");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("cubic"), std::string::npos);
    EXPECT_NE(message.find("slab"), std::string::npos);
  }
}

TEST(Packing, infeasible_request_fails_with_runtime_error_at_the_time_limit) {
  // min_gap 0.2 at φ = 0.6 means spheres of effective φ ≈ 0.6·1.1³ ≈ 0.8: impossible.
  PackingOptions o = options_for(64, 0.60);
  o.min_gap = 0.2;
  o.time_limit_seconds = 0.2;
  EXPECT_THROW(generate_packing(o), std::runtime_error);
}

// In a box below twice a contact distance a pair touches at several periodic images; the
// generator must separate all of them, not only the minimum image (checked by trying every
// image in a wide range, independent of the generator's cell list).
TEST(Packing, tiny_boxes_have_no_overlap_at_any_periodic_image) {
  for (int n : {2, 3, 4, 6}) {
    for (unsigned seed : {1u, 2u, 3u}) {
      PackingOptions o = options_for(n, 0.4, seed);
      o.min_gap = 0.01;
      const Configuration c = generate_packing(o);
      const double l_min = c.box.lengths().minCoeff();
      ASSERT_LT(l_min, 2 * (2 * c.max_radius() + o.min_gap)) << "box must hold a pair at two images";
      const int k_max = static_cast<int>(2 * (2 * c.max_radius() + o.min_gap) / l_min) + 1;
      double h = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < c.size(); ++i)
        for (std::size_t j = i; j < c.size(); ++j)
          for (int kx = -k_max; kx <= k_max; ++kx)
            for (int ky = -k_max; ky <= k_max; ++ky)
              for (int kz = -k_max; kz <= k_max; ++kz) {
                if (i == j && kx == 0 && ky == 0 && kz == 0) continue;
                const Vec3 r = c.positions[j] - c.positions[i] + c.box.image_offset(Vec3i(kx, ky, kz), 0.0);
                h = std::min(h, r.norm() - c.radii[i] - c.radii[j]);
              }
      EXPECT_GE(h, o.min_gap) << "n = " << n << " seed " << seed;
    }
  }
}
