// Candidate paths from sources spread over the surface, traced in parallel, and their
// filter (see paths.h).
#include "devfab/paths.h"

#include "fabcore/constants.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <utility>

namespace devfab {

std::vector<TracedPath> trace_candidates(const FieldGraph& graph, std::size_t count, double maximum_cost) {
  const TriangleSurface& surface = graph.surface();
  std::vector<Index> interior, entering;
  for (Index v = 0; v < surface.num_vertices(); ++v) {
    if (!surface.vertex_on_boundary[v]) interior.push_back(v);
    for (Index d = 0; d < 4; ++d)
      if (graph.enters(4 * v + d)) entering.push_back(4 * v + d);
  }
  std::size_t border_count = entering.empty() ? 0 : std::min(entering.size(), count / 2);
  if (interior.empty()) border_count = std::min(entering.size(), count);
  const std::size_t loop_count = interior.empty() ? 0 : count - border_count;

  std::vector<Index> sources;
  std::vector<std::uint8_t> is_loop;
  // Loops from vertices spread by farthest-point sampling, in both directions (2 and 3 give
  // the same loops reversed); border paths from the entering nodes of spread boundary
  // vertices.
  const std::vector<Index> loop_vertices = farthest_point_sample(surface, interior, (loop_count + 1) / 2);
  for (std::size_t i = 0; i < loop_count && i / 2 < loop_vertices.size(); ++i) {
    sources.push_back(4 * loop_vertices[i / 2] + static_cast<Index>(i % 2));
    is_loop.push_back(1);
  }
  if (border_count > 0) {
    std::vector<Index> entering_vertices;
    for (Index node : entering)
      if (entering_vertices.empty() || entering_vertices.back() != node / 4) entering_vertices.push_back(node / 4);
    const std::vector<Index> spread = farthest_point_sample(surface, entering_vertices, border_count);
    for (std::size_t i = 0; sources.size() < loop_count + border_count && i < 4 * spread.size(); ++i) {
      // Each chosen vertex's entering nodes in turn, the first of each before any second.
      const Index v = spread[i % spread.size()];
      std::size_t seen = 0;
      for (Index d = 0; d < 4; ++d)
        if (graph.enters(4 * v + d) && seen++ == i / spread.size()) {
          sources.push_back(4 * v + d);
          is_loop.push_back(0);
        }
    }
  }

  std::vector<TracedPath> traced(sources.size());
#pragma omp parallel
  {
    TraceWorkspace workspace(graph.num_nodes());
#pragma omp for schedule(dynamic, 4)
    for (long i = 0; i < static_cast<long>(sources.size()); ++i) {
      traced[i] = is_loop[i] ? trace_loop(graph, sources[i], workspace, maximum_cost)
                             : trace_border_path(graph, sources[i], workspace, maximum_cost);
    }
  }
  std::vector<TracedPath> result;
  for (auto& path : traced)
    if (!path.nodes.empty()) result.push_back(std::move(path));
  return result;
}

std::vector<Index> farthest_point_sample(const TriangleSurface& surface, const std::vector<Index>& vertices,
                                         std::size_t count) {
  std::vector<Index> chosen;
  if (vertices.empty() || count == 0) return chosen;
  Eigen::Vector3d low = surface.positions[vertices.front()], high = low;
  for (Index v : vertices) {
    low = low.cwiseMin(surface.positions[v]);
    high = high.cwiseMax(surface.positions[v]);
  }
  const Eigen::Vector3d centre = 0.5 * (low + high);
  std::vector<double> nearest(vertices.size());
  for (std::size_t k = 0; k < vertices.size(); ++k) nearest[k] = (surface.positions[vertices[k]] - centre).squaredNorm();
  count = std::min(count, vertices.size());
  // nearest[k]: squared distance of vertex k to the chosen ones (to the centre before any);
  // the next is the largest, ties to the first in the list.
  for (std::size_t round = 0; round < count; ++round) {
    const std::size_t next = static_cast<std::size_t>(std::max_element(nearest.begin(), nearest.end()) - nearest.begin());
    chosen.push_back(vertices[next]);
    const Eigen::Vector3d p = surface.positions[vertices[next]];
    if (round == 0) std::fill(nearest.begin(), nearest.end(), std::numeric_limits<double>::infinity());
#pragma omp parallel for schedule(static)
    for (long k = 0; k < static_cast<long>(vertices.size()); ++k)
      nearest[k] = std::min(nearest[k], (surface.positions[vertices[k]] - p).squaredNorm());
  }
  return chosen;
}

bool touches_itself(const TracedPath& path) {
  std::vector<Index> vertices;
  const std::size_t count = path.loop && path.nodes.size() > 1 ? path.nodes.size() - 1 : path.nodes.size();
  for (std::size_t i = 0; i < count; ++i) vertices.push_back(path.vertex(i));
  std::sort(vertices.begin(), vertices.end());
  return std::adjacent_find(vertices.begin(), vertices.end()) != vertices.end();
}

std::vector<TracedPath> filter_candidates(const FieldGraph& graph, std::vector<TracedPath> paths,
                                          const CandidateFilter& filter) {
  const double degree = fabcore::pi / 180.0;
  const double shortest = filter.min_length_edges * graph.surface().mean_edge_length();
  std::vector<TracedPath> kept;
  for (auto& path : paths) {
    if (path.mean_deviation > filter.max_mean_deviation_degrees * degree) continue;
    if (path.max_deviation > filter.max_deviation_degrees * degree) continue;
    if (path.length < shortest) continue;
    if (touches_itself(path)) continue;
    kept.push_back(std::move(path));
  }
  return kept;
}

}  // namespace devfab
