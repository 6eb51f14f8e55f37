// The landmark table of the field graph (Goldberg and Harrelson 2005, "ALT"): graph
// distances from and to the four nodes of a few vertices far apart, which bound a loop's
// way back from below (see search.cpp).
#include "devfab/paths.h"

#include <algorithm>
#include <limits>
#include <utility>

namespace devfab {
namespace {

// Plain Dijkstra over all nodes from `source`, along the arcs or (reverse) against them.
std::vector<double> all_distances(std::size_t nodes, const std::vector<Index>& offsets, const std::vector<Index>& targets,
                                  const std::vector<double>& costs, Index source) {
  std::vector<double> distance(nodes, std::numeric_limits<double>::infinity());
  using Item = std::pair<double, Index>;
  std::vector<Item> heap;
  distance[source] = 0.0;
  heap.emplace_back(0.0, source);
  const auto later = [](const Item& a, const Item& b) { return a > b; };
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), later);
    const Item item = heap.back();
    heap.pop_back();
    if (item.first > distance[item.second]) continue;
    for (Index a = offsets[item.second]; a < offsets[item.second + 1]; ++a) {
      const double candidate = item.first + costs[a];
      if (candidate < distance[targets[a]]) {
        distance[targets[a]] = candidate;
        heap.emplace_back(candidate, targets[a]);
        std::push_heap(heap.begin(), heap.end(), later);
      }
    }
  }
  return distance;
}

// `count` vertices spread by farthest-point sampling in space, starting from the vertex
// farthest from the centroid; fewer when the surface has fewer distinct positions.
std::vector<Index> spread_vertices(const TriangleSurface& surface, std::size_t count) {
  const std::size_t vertex_count = surface.num_vertices();
  std::vector<Index> chosen;
  std::vector<double> nearest(vertex_count, std::numeric_limits<double>::infinity());
  Index next = 0;
  {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (const auto& p : surface.positions) centre += p;
    centre /= static_cast<double>(vertex_count);
    double farthest = -1.0;
    for (Index v = 0; v < vertex_count; ++v) {
      const double d = (surface.positions[v] - centre).squaredNorm();
      if (d > farthest) farthest = d, next = v;
    }
  }
  while (chosen.size() < std::min(count, vertex_count)) {
    chosen.push_back(next);
    double farthest = -1.0;
    for (Index v = 0; v < vertex_count; ++v) {
      nearest[v] = std::min(nearest[v], (surface.positions[v] - surface.positions[chosen.back()]).squaredNorm());
      if (nearest[v] > farthest) farthest = nearest[v], next = v;
    }
    if (!(farthest > 0.0)) break;
  }
  return chosen;
}

}  // namespace

// Landmarks: the four nodes of each of `count` spread vertices, and the distances from and
// to each, one search per landmark and direction.
void FieldGraph::compute_landmarks(std::size_t count) {
  const TriangleSurface& surface = *surface_;
  landmark_nodes_.clear();
  landmark_table_.clear();
  if (count == 0 || surface.num_vertices() == 0) return;
  for (Index v : spread_vertices(surface, count))
    for (Index d = 0; d < 4; ++d) landmark_nodes_.push_back(4 * v + d);

  const std::size_t nodes = num_nodes();
  const std::size_t landmarks = landmark_nodes_.size();
  // The arcs reversed, for the distances to a landmark.
  std::vector<Index> reverse_offsets(nodes + 1, 0), reverse_targets(arc_targets_.size());
  std::vector<double> reverse_costs(arc_targets_.size());
  for (Index t : arc_targets_) ++reverse_offsets[t + 1];
  for (std::size_t x = 0; x < nodes; ++x) reverse_offsets[x + 1] += reverse_offsets[x];
  {
    std::vector<Index> fill(reverse_offsets.begin(), reverse_offsets.end() - 1);
    for (Index x = 0; x < nodes; ++x)
      for (Index a = arc_offsets_[x]; a < arc_offsets_[x + 1]; ++a) {
        const Index k = fill[arc_targets_[a]]++;
        reverse_targets[k] = x;
        reverse_costs[k] = arc_costs_[a];
      }
  }
  // One column per landmark and direction, then gathered node by node.
  std::vector<std::vector<float>> columns(2 * landmarks);
#pragma omp parallel for schedule(dynamic, 1)
  for (long job = 0; job < static_cast<long>(2 * landmarks); ++job) {
    const std::size_t l = static_cast<std::size_t>(job) / 2;
    const std::vector<double> distance =
        job % 2 == 0 ? all_distances(nodes, arc_offsets_, arc_targets_, arc_costs_, landmark_nodes_[l])
                     : all_distances(nodes, reverse_offsets, reverse_targets, reverse_costs, landmark_nodes_[l]);
    columns[job].assign(distance.begin(), distance.end());
  }
  landmark_table_.resize(nodes * landmarks * 2);
#pragma omp parallel for schedule(static)
  for (long x = 0; x < static_cast<long>(nodes); ++x)
    for (std::size_t j = 0; j < 2 * landmarks; ++j)
      landmark_table_[static_cast<std::size_t>(x) * 2 * landmarks + j] = columns[j][static_cast<std::size_t>(x)];
}

}  // namespace devfab
