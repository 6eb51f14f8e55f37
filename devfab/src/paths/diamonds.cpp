// Diamond corners and edges of the field graph (see diamonds_internal.h).
#include "paths/diamonds_internal.h"

#include <algorithm>

namespace devfab::internal {

Index diamond_corner(const TriangleSurface& surface, Index f, Index w, Index x) {
  for (int i = 0; i < 3; ++i) {
    const Index e = surface.face_edges[f][i];
    const auto& ends = surface.edge_vertices[e];
    if (!((ends[0] == w && ends[1] == x) || (ends[0] == x && ends[1] == w))) continue;
    const Index g = surface.edge_faces[e][0] == f ? surface.edge_faces[e][1] : surface.edge_faces[e][0];
    if (g == invalid_index) return invalid_index;
    for (Index corner : surface.triangles[g])
      if (corner != w && corner != x) return corner;
  }
  return invalid_index;
}

bool diamond_edge(const TriangleSurface& surface, Index v, Index y, Index& w, Index& x) {
  const Index begin = surface.ring_offsets[v], end = surface.ring_offsets[v + 1];
  for (Index k = begin; k < end; ++k)
    if (surface.ring_vertices[k] == y) return false;
  for (Index k = begin; k < end; ++k) {
    const Index f = surface.ring_faces[k];
    if (f == invalid_index) continue;
    const Index next = k + 1 < end ? k + 1 : begin;
    if (diamond_corner(surface, f, surface.ring_vertices[k], surface.ring_vertices[next]) != y) continue;
    w = surface.ring_vertices[std::min(k, next)];
    x = surface.ring_vertices[std::max(k, next)];
    return true;
  }
  return false;
}

}  // namespace devfab::internal
