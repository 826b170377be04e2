// The cell list offers every periodic image of every particle within reach, each once: in
// sheared boxes (Lees-Edwards shifts that are not a multiple of the cell width) and in boxes
// smaller than the reach, where one particle lies within reach at several images.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <tuple>
#include <vector>

#include "oobleck/geometry/cell_list.hpp"

using namespace oobleck;

namespace {
using Candidate = std::tuple<int, int, int, int>;  // j, image x, y, z

std::vector<Vec3> random_wrapped(const Box& box, int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec3> x(n);
  for (Vec3& p : x) p = Vec3(u(rng) * box.lx(), u(rng) * box.ly(), u(rng) * box.lz());
  return x;
}

// Every (j, k) with |x_j + image_offset(k) − x_i| < reach, by trying all images in a wide range.
std::set<Candidate> all_images_within(const Box& box, const std::vector<Vec3>& x, int i, double reach, double strain) {
  std::set<Candidate> within;
  const int kz_max = static_cast<int>(reach / box.lz()) + 2, ky_max = static_cast<int>(reach / box.ly()) + 2;
  const int kx_max = static_cast<int>((reach + kz_max * std::abs(strain) * box.lz()) / box.lx()) + 2;
  for (int j = 0; j < static_cast<int>(x.size()); ++j)
    for (int kz = -kz_max; kz <= kz_max; ++kz)
      for (int ky = -ky_max; ky <= ky_max; ++ky)
        for (int kx = -kx_max; kx <= kx_max; ++kx)
          if ((x[j] + box.image_offset(Vec3i(kx, ky, kz), strain) - x[i]).norm() < reach)
            within.insert({j, kx, ky, kz});
  return within;
}

// Checks, for every particle, that the candidates hold no (j, k) twice and every (j, k) within reach.
void expect_candidates_cover_all_images(const Box& box, const std::vector<Vec3>& x, double reach, double strain,
                                        long max_cells = std::numeric_limits<long>::max()) {
  const CellList cells(box, x, reach, max_cells);
  for (int i = 0; i < static_cast<int>(x.size()); ++i) {
    std::vector<Candidate> offered;
    cells.for_each_candidate(i, strain, [&](int j, const Vec3i& k) { offered.emplace_back(j, k.x(), k.y(), k.z()); });
    const std::set<Candidate> unique(offered.begin(), offered.end());
    EXPECT_EQ(unique.size(), offered.size()) << "particle " << i << " strain " << strain;
    for (const Candidate& c : all_images_within(box, x, i, reach, strain))
      EXPECT_TRUE(unique.count(c)) << "particle " << i << " misses j = " << std::get<0>(c) << " at image ("
                                   << std::get<1>(c) << ", " << std::get<2>(c) << ", " << std::get<3>(c)
                                   << ") at strain " << strain;
  }
}
}  // namespace

TEST(CellList, sheared_box_offers_every_image_within_reach_once) {
  const Box box(9.1, 7.3, 8.2);
  const std::vector<Vec3> x = random_wrapped(box, 120, 3);
  // Cell width in x is 9.1/4 = 2.275: shifts 0.17·8.2 and 0.61·8.2 are not multiples of it,
  // 2.275/8.2 is exactly one cell, and −1.3 crosses several box lengths backwards.
  for (double strain : {0.0, 0.17, 0.61, 2.275 / 8.2, 1.0, -1.3, 7.9})
    expect_candidates_cover_all_images(box, x, 2.2, strain);
}

TEST(CellList, box_smaller_than_reach_offers_every_image_of_every_pair) {
  const Box box(2.0, 1.3, 1.7);  // below the reach on every axis: several images per particle
  const std::vector<Vec3> x = random_wrapped(box, 5, 11);
  for (double strain : {0.0, 0.3, 1.45}) expect_candidates_cover_all_images(box, x, 2.2, strain);
}

TEST(CellList, coarsened_cells_of_a_dilute_box_still_cover_the_reach) {
  const Box box(21.0, 17.0, 23.0);
  const std::vector<Vec3> x = random_wrapped(box, 12, 5);
  const CellList cells(box, x, 2.0, 4L * 12 + 27);  // the packing's cap
  const auto& nc = cells.cells_per_axis();
  EXPECT_LE(static_cast<long>(nc[0]) * nc[1] * nc[2], 4L * 12 + 27);
  expect_candidates_cover_all_images(box, x, 2.0, 0.0, 4L * 12 + 27);
  expect_candidates_cover_all_images(box, x, 2.0, 0.45, 4L * 12 + 27);
}

TEST(CellList, neighbour_across_the_periodic_face_is_offered_once_at_the_next_image) {
  const Box box(6.0, 6.0, 6.0);
  const std::vector<Vec3> x = {Vec3(std::nextafter(6.0, 0.0), 0.0, 3.0), Vec3(0.1, 0.0, 3.0)};
  const CellList cells(box, x, 2.0);
  std::vector<Candidate> offered;
  cells.for_each_candidate(0, 0.0, [&](int j, const Vec3i& k) { offered.emplace_back(j, k.x(), k.y(), k.z()); });
  EXPECT_EQ(std::count(offered.begin(), offered.end(), Candidate{1, 1, 0, 0}), 1);
}

// A box far longer than the reach (an LF_DEM header with lx = 1e200, or three sides of 1e9 whose
// cell product passes LONG_MAX) gets capped cells, not an overflowed count (found by lfdem_fuzz).
TEST(CellList, a_box_past_the_int_range_in_reach_units_caps_its_cells_without_overflow) {
  for (const Box& box : {Box(1e200, 10.0, 10.0), Box(1e9, 1e9, 1e9)}) {
    const std::vector<Vec3> x = {Vec3(1.0, 1.0, 1.0), Vec3(1.5, 1.0, 1.0), Vec3(0.5 * box.lx(), 5.0, 5.0)};
    const CellList cells(box, x, 2.0, 64);
    const auto& nc = cells.cells_per_axis();
    EXPECT_LE(static_cast<double>(nc[0]) * nc[1] * nc[2], 64.0);
    std::vector<int> near_first;
    cells.for_each_candidate(0, 0.0, [&](int j, const Vec3i& k) {
      if ((x[j] + box.image_offset(k, 0.0) - x[0]).norm() < 2.0) near_first.push_back(j);
    });
    EXPECT_EQ(std::count(near_first.begin(), near_first.end(), 1), 1);
  }
}
