// Smoothing on the embedded network (see embedding.h): each arc between its fixed nodes,
// by λ|μ Laplacian steps with arc-length weights, each point re-projected onto the surface
// over the faces around its last one.
#include "devfab/embedding.h"

#include "paths/projection_internal.h"

namespace devfab {

std::vector<SurfacePoint> smooth_surface_curve(const TriangleSurface& surface, const std::vector<SurfacePoint>& points,
                                               bool closed, const NetworkSmoothingOptions& options) {
  const std::size_t count = points.size();
  if (count < 3) return points;
  std::vector<Eigen::Vector3d> position(count), moved(count);
  std::vector<Index> face(count), moved_face(count), reached;
  for (std::size_t i = 0; i < count; ++i) {
    position[i] = point_position(surface, points[i]);
    face[i] = points[i].face;
  }
  const double steps[2] = {options.step, -options.step};
  for (int iteration = 0; iteration < options.iterations; ++iteration) {
    for (double step : steps) {
      for (std::size_t i = 0; i < count; ++i) {
        moved[i] = position[i];
        moved_face[i] = face[i];
        const bool end = !closed && (i == 0 || i + 1 == count);
        if (end) continue;
        const Eigen::Vector3d& before = position[(i + count - 1) % count];
        const Eigen::Vector3d& after = position[(i + 1) % count];
        const double to_before = (position[i] - before).norm(), to_after = (after - position[i]).norm();
        if (!(to_before + to_after > 0.0)) continue;
        // The point of the chord at the point's own share of the arc length: moving towards
        // it changes the curve's shape, not where along it the point sits.
        const Eigen::Vector3d chord = (to_after * before + to_before * after) / (to_before + to_after);
        moved[i] = internal::closest_point_near(surface, position[i] + step * (chord - position[i]), position[i],
                                                moved_face[i], reached);
      }
      position.swap(moved);
      face.swap(moved_face);
    }
  }
  std::vector<SurfacePoint> result(count);
  for (std::size_t i = 0; i < count; ++i) {
    const bool end = !closed && (i == 0 || i + 1 == count);
    result[i] = end ? points[i] : face_point(surface, face[i], position[i]);
  }
  return result;
}

std::vector<SurfaceCurve> smooth_network(const TriangleSurface& surface, const Embedding& raw,
                                         const std::vector<std::uint8_t>& active,
                                         const NetworkSmoothingOptions& options) {
  std::vector<std::size_t> kept;
  for (std::size_t a = 0; a < raw.arcs.size(); ++a)
    if (active.empty() || active[a]) kept.push_back(a);
  std::vector<SurfaceCurve> curves(kept.size());
#pragma omp parallel for schedule(dynamic, 4)
  for (long k = 0; k < static_cast<long>(kept.size()); ++k) {
    const EmbeddedArc& arc = raw.arcs[kept[k]];
    SurfaceCurve& curve = curves[k];
    curve.path = arc.path;
    curve.closed = arc.closed;
    const std::size_t count = arc.closed ? arc.vertices.size() - 1 : arc.vertices.size();
    curve.points.reserve(count);
    for (std::size_t i = 0; i < count; ++i) curve.points.push_back(raw.vertex_origin[arc.vertices[i]]);
    curve.points = smooth_surface_curve(surface, curve.points, arc.closed, options);
  }
  return curves;
}

}  // namespace devfab
