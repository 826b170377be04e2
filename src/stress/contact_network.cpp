#include "oobleck/stress/contact_network.hpp"

#include <cmath>
#include <numeric>
#include <queue>

namespace oobleck {

ContactClusters contact_clusters(std::size_t n, const std::vector<ContactBond>& bonds, const Vec3& box) {
  ContactClusters out;
  std::vector<std::vector<std::pair<int, Vec3>>> adjacent(n);
  for (const auto& b : bonds) {
    adjacent[b.i].push_back({b.j, b.r});
    adjacent[b.j].push_back({b.i, -b.r});
  }
  // Breadth-first search assigns unwrapped positions; a conflict reveals a wrapping loop.
  std::vector<int> label(n, -1);
  std::vector<Vec3> unwrapped(n, Vec3::Zero());
  for (std::size_t start = 0; start < n; ++start) {
    if (label[start] >= 0 || adjacent[start].empty()) continue;
    const int id = out.count++;
    int size = 0;
    std::array<bool, 3> wraps{};
    std::queue<int> queue;
    queue.push(static_cast<int>(start));
    label[start] = id;
    while (!queue.empty()) {
      const int p = queue.front();
      queue.pop();
      ++size;
      for (const auto& [q, r] : adjacent[p]) {
        const Vec3 x = unwrapped[p] + r;
        if (label[q] < 0) {
          label[q] = id;
          unwrapped[q] = x;
          queue.push(q);
        } else {
          const Vec3 d = x - unwrapped[q];
          for (int k = 0; k < 3; ++k)
            if (std::abs(d[k]) > 0.5 * box[k]) wraps[k] = true;
        }
      }
    }
    if (size > out.largest) {
      out.largest = size;
      out.percolates = wraps;
    }
  }
  return out;
}

}  // namespace oobleck
