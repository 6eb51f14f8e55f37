// Candidate paths from sources spread over the surface, traced in parallel (see paths.h).
#include "devfab/paths.h"

#include <algorithm>
#include <cstdint>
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
  for (std::size_t i = 0; i < loop_count; ++i) {
    // Spread over the vertices; directions 0 and 1 (2 and 3 give the same loops reversed).
    const std::size_t position = (i * interior.size()) / loop_count;
    sources.push_back(4 * interior[position] + static_cast<Index>(i % 2));
    is_loop.push_back(1);
  }
  for (std::size_t i = 0; i < border_count; ++i) {
    sources.push_back(entering[(i * entering.size()) / border_count]);
    is_loop.push_back(0);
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

}  // namespace devfab
