// Closest-point projection with CGAL's AABB tree over the surface triangles, and the
// smoothing loop. The one translation unit with the AABB headers.
#include "devfab/path_smoothing.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

namespace devfab {
namespace {
using Kernel = CGAL::Simple_cartesian<double>;
using Triangle = Kernel::Triangle_3;
using Iterator = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, Iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;
Kernel::Point_3 to_cgal(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }
}  // namespace

struct SurfaceProjector::Impl {
  std::vector<Triangle> triangles;
  Tree tree;
};

SurfaceProjector::SurfaceProjector(const TriangleSurface& surface) : impl_(std::make_unique<Impl>()) {
  impl_->triangles.reserve(surface.num_faces());
  for (const auto& t : surface.triangles)
    impl_->triangles.emplace_back(to_cgal(surface.positions[t[0]]), to_cgal(surface.positions[t[1]]),
                                  to_cgal(surface.positions[t[2]]));
  impl_->tree.insert(impl_->triangles.cbegin(), impl_->triangles.cend());
  impl_->tree.build();
  // Built now, so that later const queries from several threads never build it lazily.
  impl_->tree.accelerate_distance_queries();
}

SurfaceProjector::~SurfaceProjector() = default;
SurfaceProjector::SurfaceProjector(SurfaceProjector&&) noexcept = default;
SurfaceProjector& SurfaceProjector::operator=(SurfaceProjector&&) noexcept = default;

Eigen::Vector3d SurfaceProjector::closest_point(const Eigen::Vector3d& point) const {
  const Kernel::Point_3 closest = impl_->tree.closest_point(to_cgal(point));
  return {closest.x(), closest.y(), closest.z()};
}

Eigen::Vector3d SurfaceProjector::closest_point(const Eigen::Vector3d& point, const Eigen::Vector3d& hint) const {
  const Kernel::Point_3 closest = impl_->tree.closest_point(to_cgal(point), to_cgal(hint));
  return {closest.x(), closest.y(), closest.z()};
}

double SurfaceProjector::distance(const Eigen::Vector3d& point) const {
  return std::sqrt(impl_->tree.squared_distance(to_cgal(point)));
}

std::vector<Eigen::Vector3d> smooth_path(const TriangleSurface& surface, const SurfaceProjector& projector,
                                         const TracedPath& path, const SmoothingOptions& options) {
  std::vector<Eigen::Vector3d> points = path_points(surface, path);
  if (path.loop && points.size() > 1) points.pop_back();
  const std::size_t count = points.size();
  if (count < 3) {
    if (path.loop && !points.empty()) points.push_back(points.front());
    return points;
  }
  std::vector<Eigen::Vector3d> moved(count);
  for (int iteration = 0; iteration < options.iterations; ++iteration) {
    for (std::size_t i = 0; i < count; ++i) {
      const bool end = !path.loop && (i == 0 || i + 1 == count);
      if (end) {
        moved[i] = points[i];
        continue;
      }
      const Eigen::Vector3d& before = points[(i + count - 1) % count];
      const Eigen::Vector3d& after = points[(i + 1) % count];
      // The point before the move lies on the surface and close to the answer.
      moved[i] = projector.closest_point(points[i] + options.step * (0.5 * (before + after) - points[i]), points[i]);
    }
    points.swap(moved);
  }
  if (path.loop) points.push_back(points.front());
  return points;
}

std::vector<std::vector<Eigen::Vector3d>> smooth_paths(const TriangleSurface& surface,
                                                        const SurfaceProjector& projector,
                                                        const std::vector<TracedPath>& paths,
                                                        const SmoothingOptions& options) {
  std::vector<std::vector<Eigen::Vector3d>> polylines(paths.size());
#pragma omp parallel for schedule(dynamic, 8)
  for (long i = 0; i < static_cast<long>(paths.size()); ++i)
    polylines[i] = smooth_path(surface, projector, paths[i], options);
  return polylines;
}

}  // namespace devfab
