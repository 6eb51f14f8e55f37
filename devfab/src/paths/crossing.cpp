// The tangential-crossing test and the greedy selection of compatible paths (see paths.h).
#include "devfab/paths.h"

#include <algorithm>
#include <cstdint>
#include <unordered_map>
#include <unordered_set>
#include <utility>

namespace devfab {

bool cross_tangentially(const TracedPath& a, const TracedPath& b) {
  std::unordered_map<Index, unsigned> parities;  // vertex -> bit mask of direction parities used
  std::unordered_set<std::uint64_t> edges;
  auto edge_key = [](Index u, Index v) {
    return (static_cast<std::uint64_t>(std::min(u, v)) << 32) | static_cast<std::uint64_t>(std::max(u, v));
  };
  for (std::size_t i = 0; i < a.nodes.size(); ++i) {
    parities[a.vertex(i)] |= 1u << (a.nodes[i] % 2);
    if (i + 1 < a.nodes.size()) edges.insert(edge_key(a.vertex(i), a.vertex(i + 1)));
  }
  for (std::size_t i = 0; i < b.nodes.size(); ++i) {
    const auto found = parities.find(b.vertex(i));
    if (found != parities.end() && (found->second & (1u << (b.nodes[i] % 2))) != 0) return true;
    if (i + 1 < b.nodes.size() && edges.count(edge_key(b.vertex(i), b.vertex(i + 1))) != 0) return true;
  }
  return false;
}

std::vector<TracedPath> select_compatible_paths(std::vector<TracedPath> paths) {
  std::vector<TracedPath> kept;
  for (auto& path : paths) {
    bool crossing = false;
    for (const auto& other : kept)
      if (cross_tangentially(path, other)) {
        crossing = true;
        break;
      }
    if (!crossing) kept.push_back(std::move(path));
  }
  return kept;
}

}  // namespace devfab
