// Per-step neighbour pairs over the current positions (fluid terms and interactions),
// from one KD-tree radius search.
#include "particles/neighbours_internal.h"

#include "fabcore/kd_tree.h"

#include <cstdint>

namespace biofab::detail {

NeighbourTable find_pairs(const Vectors& positions, double radius, int threads) {
  const fabcore::KdTree tree(positions);
  const std::size_t n = positions.size();
  // One query per particle on the engine's own threads (one thread for small scenes);
  // each particle fills its own list, in the tree's order (by distance, ties by index).
  std::vector<std::vector<Index>> lists(n);
  const auto count = static_cast<std::int64_t>(n);
#pragma omp parallel num_threads(threads)
  {
    std::vector<fabcore::Neighbour> found;
#pragma omp for schedule(static)
    for (std::int64_t p = 0; p < count; ++p) {
      const auto i = static_cast<std::size_t>(p);
      tree.radius_search(positions[i], radius, found);
      lists[i].reserve(found.size());
      for (const fabcore::Neighbour& neighbour : found) {
        if (neighbour.index != i) lists[i].push_back(neighbour.index);
      }
    }
  }
  NeighbourTable table;
  table.offsets.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) table.offsets[i + 1] = table.offsets[i] + static_cast<Index>(lists[i].size());
  table.indices.reserve(table.offsets[n]);
  for (const auto& list : lists) table.indices.insert(table.indices.end(), list.begin(), list.end());
  return table;
}

}  // namespace biofab::detail
