// Points in space of a traced path (see paths.h).
#include "devfab/paths.h"

#include "paths/diamonds_internal.h"

#include <algorithm>

namespace devfab {

std::vector<Eigen::Vector3d> path_points(const TriangleSurface& surface, const TracedPath& path) {
  std::vector<Eigen::Vector3d> points;
  points.reserve(2 * path.nodes.size());
  for (std::size_t i = 0; i < path.nodes.size(); ++i) {
    const Index v = path.vertex(i);
    if (i > 0) {
      // A diamond step passes through the middle edge: add the point where it crosses it
      // (the closest point of that edge to the chord), so the polyline stays on the surface.
      Index w = invalid_index, x = invalid_index;
      const Index u = path.vertex(i - 1);
      if (internal::diamond_edge(surface, u, v, w, x)) {
        const Eigen::Vector3d a = surface.positions[u], b = surface.positions[v];
        const Eigen::Vector3d p = surface.positions[w], q = surface.positions[x];
        const Eigen::Vector3d chord = b - a, side = q - p, gap = p - a;
        const double cc = chord.dot(chord), cs = chord.dot(side), ss = side.dot(side);
        const double denominator = cc * ss - cs * cs;
        double t = 0.5;
        if (denominator > 1e-300) t = (cs * chord.dot(gap) - cc * side.dot(gap)) / denominator;
        points.push_back(p + std::clamp(t, 0.0, 1.0) * side);
      }
    }
    points.push_back(surface.positions[v]);
  }
  return points;
}

}  // namespace devfab
