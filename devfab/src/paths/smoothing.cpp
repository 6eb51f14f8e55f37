// Laplacian smoothing of traced paths with re-projection onto the surface after each
// step (see paths.h).
#include "devfab/paths.h"

#include "paths/projection_internal.h"

namespace devfab {

Polyline smooth_path(const TriangleSurface& surface, const SurfaceProjector& projector, const TracedPath& path,
                     const SmoothingOptions& options) {
  std::vector<Eigen::Vector3d> points = path_points(surface, path);
  if (path.loop && points.size() > 1) points.pop_back();
  const std::size_t count = points.size();
  if (count < 3) {
    if (path.loop && !points.empty()) points.push_back(points.front());
    return points;
  }
  // The face of each point, followed by the local searches below. Each point of the path
  // lies on a face around the path vertex before it, and every face around that vertex is
  // within the distance between the two: the search from the previous point's face finds it.
  std::vector<Index> faces(count), moved_faces(count);
  std::vector<Index> reached;
  faces[0] = invalid_index;
  const Index first = path.vertex(0);
  for (Index k = surface.ring_offsets[first]; k < surface.ring_offsets[first + 1] && faces[0] == invalid_index; ++k)
    faces[0] = surface.ring_faces[k];
  if (faces[0] == invalid_index) faces[0] = projector.closest_point_and_face(points[0]).second;
  for (std::size_t i = 1; i < count; ++i) {
    faces[i] = faces[i - 1];
    internal::closest_point_near(surface, points[i], points[i - 1], faces[i], reached);
  }
  std::vector<Eigen::Vector3d> moved(count);
  for (int iteration = 0; iteration < options.iterations; ++iteration) {
    for (std::size_t i = 0; i < count; ++i) {
      const bool end = !path.loop && (i == 0 || i + 1 == count);
      moved_faces[i] = faces[i];
      if (end) {
        moved[i] = points[i];
        continue;
      }
      const Eigen::Vector3d& before = points[(i + count - 1) % count];
      const Eigen::Vector3d& after = points[(i + 1) % count];
      // The point before the move lies on the surface, on faces[i], close to the answer.
      moved[i] = internal::closest_point_near(surface, points[i] + options.step * (0.5 * (before + after) - points[i]),
                                    points[i], moved_faces[i], reached);
    }
    points.swap(moved);
    faces.swap(moved_faces);
  }
  if (path.loop) points.push_back(points.front());
  return points;
}

std::vector<Polyline> smooth_paths(const TriangleSurface& surface, const SurfaceProjector& projector,
                                   const std::vector<TracedPath>& paths, const SmoothingOptions& options) {
  std::vector<Polyline> polylines(paths.size());
#pragma omp parallel for schedule(dynamic, 8)
  for (long i = 0; i < static_cast<long>(paths.size()); ++i)
    polylines[i] = smooth_path(surface, projector, paths[i], options);
  return polylines;
}

}  // namespace devfab
