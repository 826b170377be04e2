// Contact clusters: sizes, and percolation detected through periodic images.
#include <gtest/gtest.h>

#include "oobleck/stress/contact_network.hpp"

using namespace oobleck;

TEST(ContactNetwork, largest_cluster_counts_connected_particles) {
  const Vec3 box(10, 10, 10);
  const std::vector<ContactBond> bonds = {{0, 1, Vec3(2, 0, 0)}, {1, 2, Vec3(2, 0, 0)}, {4, 5, Vec3(0, 2, 0)}};
  const ContactClusters c = contact_clusters(7, bonds, box);
  EXPECT_EQ(c.largest, 3);
  EXPECT_EQ(c.count, 2);
  EXPECT_FALSE(c.percolates[0]);
}

TEST(ContactNetwork, a_chain_around_the_box_percolates_along_its_axis_only) {
  const Vec3 box(10, 10, 10);
  std::vector<ContactBond> bonds;
  for (int k = 0; k < 5; ++k) bonds.push_back({k, (k + 1) % 5, Vec3(2, 0, 0)});  // closes through +x
  const ContactClusters c = contact_clusters(5, bonds, box);
  EXPECT_EQ(c.largest, 5);
  EXPECT_TRUE(c.percolates[0]);
  EXPECT_FALSE(c.percolates[1]);
  EXPECT_FALSE(c.percolates[2]);
}
