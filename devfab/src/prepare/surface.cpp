// Measures of the prepared triangle surface.
#include "devfab/prepare.h"

#include "fabcore/constants.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace devfab {

double TriangleSurface::mean_edge_length() const {
  if (edge_vertices.empty()) return 0.0;
  double total = 0.0;
  for (const auto& e : edge_vertices) total += (positions[e[1]] - positions[e[0]]).norm();
  return total / static_cast<double>(edge_vertices.size());
}

double TriangleSurface::bounding_box_diagonal() const {
  if (positions.empty()) return 0.0;
  Eigen::Vector3d low = positions.front(), high = positions.front();
  for (const auto& p : positions) {
    low = low.cwiseMin(p);
    high = high.cwiseMax(p);
  }
  return (high - low).norm();
}

Eigen::Vector3d TriangleSurface::face_normal(Index f) const {
  const auto& t = triangles[f];
  const Eigen::Vector3d n = (positions[t[1]] - positions[t[0]]).cross(positions[t[2]] - positions[t[0]]);
  const double length = n.norm();
  return length > 0.0 ? Eigen::Vector3d(n / length) : Eigen::Vector3d::UnitZ();
}

double TriangleSurface::face_area(Index f) const {
  const auto& t = triangles[f];
  return 0.5 * (positions[t[1]] - positions[t[0]]).cross(positions[t[2]] - positions[t[0]]).norm();
}

Eigen::Vector3d TriangleSurface::face_centroid(Index f) const {
  const auto& t = triangles[f];
  return (positions[t[0]] + positions[t[1]] + positions[t[2]]) / 3.0;
}

long TriangleSurface::euler_characteristic() const {
  return static_cast<long>(num_vertices()) - static_cast<long>(num_edges()) + static_cast<long>(num_faces());
}

std::vector<std::vector<Index>> feature_lines(const TriangleSurface& surface, const PrepareOptions& options) {
  const double cos_sharp = std::cos(options.sharp_angle_degrees * fabcore::pi / 180.0);
  const std::size_t edge_count = surface.num_edges();
  std::vector<std::uint8_t> sharp(edge_count, 0);
  std::size_t sharp_count = 0;
  for (Index e = 0; e < edge_count; ++e) {
    const auto& faces = surface.edge_faces[e];
    if (faces[0] == invalid_index || faces[1] == invalid_index) continue;
    if (surface.face_normal(faces[0]).dot(surface.face_normal(faces[1])) < cos_sharp) {
      sharp[e] = 1;
      ++sharp_count;
    }
  }
  std::vector<std::vector<Index>> chains;
  if (sharp_count == 0) return chains;
  // Lines of too few edges (joined at their vertices) are no features.
  std::vector<Index> parent(surface.num_vertices());
  for (Index v = 0; v < parent.size(); ++v) parent[v] = v;
  auto root = [&](Index v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (Index e = 0; e < edge_count; ++e)
    if (sharp[e]) {
      const Index a = root(surface.edge_vertices[e][0]), b = root(surface.edge_vertices[e][1]);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  std::vector<std::size_t> size(surface.num_vertices(), 0);
  for (Index e = 0; e < edge_count; ++e)
    if (sharp[e]) ++size[root(surface.edge_vertices[e][0])];
  std::vector<Index> valence(surface.num_vertices(), 0);
  for (Index e = 0; e < edge_count; ++e) {
    if (sharp[e] && size[root(surface.edge_vertices[e][0])] < options.minimum_feature_edges) sharp[e] = 0;
    if (sharp[e]) {
      ++valence[surface.edge_vertices[e][0]];
      ++valence[surface.edge_vertices[e][1]];
    }
  }
  auto junction = [&](Index v) { return valence[v] != 2 || surface.vertex_on_boundary[v] != 0; };
  std::vector<std::uint8_t> used(edge_count, 0);
  // From vertex v along feature edge e until a junction (or back at the start).
  auto walk = [&](Index v, Index e) {
    std::vector<Index> chain{v};
    while (!used[e]) {
      used[e] = 1;
      const auto& ends = surface.edge_vertices[e];
      v = ends[0] == v ? ends[1] : ends[0];
      chain.push_back(v);
      if (junction(v)) break;
      Index next = invalid_index;
      for (Index k = surface.ring_offsets[v]; k < surface.ring_offsets[v + 1]; ++k)
        if (sharp[surface.ring_edges[k]] && !used[surface.ring_edges[k]]) next = surface.ring_edges[k];
      if (next == invalid_index) break;
      e = next;
    }
    chains.push_back(std::move(chain));
  };
  for (Index e = 0; e < edge_count; ++e) {
    if (!sharp[e] || used[e]) continue;
    const auto& ends = surface.edge_vertices[e];
    if (junction(ends[0])) walk(ends[0], e);
    else if (junction(ends[1])) walk(ends[1], e);
  }
  for (Index e = 0; e < edge_count; ++e)  // what is left are closed lines
    if (sharp[e] && !used[e]) walk(surface.edge_vertices[e][0], e);
  return chains;
}

}  // namespace devfab
