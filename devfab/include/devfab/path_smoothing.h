// Path smoothing (thesis 4.2.4): traced paths run along mesh edges and zig-zag; a few
// steps of extrinsic Laplacian smoothing, each followed by re-projection onto the surface
// (closest point through a CGAL AABB tree for the start, then over the faces around each
// point's last one), straighten them while keeping them on it.
#pragma once

#include "devfab/field_graph.h"
#include "devfab/surface.h"

#include <Eigen/Core>
#include <memory>
#include <utility>
#include <vector>

namespace devfab {

// Closest points on a triangle surface. Queries are const and may run in parallel.
class SurfaceProjector {
public:
  explicit SurfaceProjector(const TriangleSurface& surface);
  ~SurfaceProjector();
  SurfaceProjector(SurfaceProjector&&) noexcept;
  SurfaceProjector& operator=(SurfaceProjector&&) noexcept;

  Eigen::Vector3d closest_point(const Eigen::Vector3d& point) const;
  double distance(const Eigen::Vector3d& point) const;
  // The closest point and the face it lies on.
  std::pair<Eigen::Vector3d, Index> closest_point_and_face(const Eigen::Vector3d& point) const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The closest point to `point` among the faces connected to `face` (a face that
// `on_surface` lies on) within the distance from `point` to `on_surface`, where the closest
// point of the whole surface lies unless another sheet of it comes that near; `face`
// becomes the face of the answer. Costs a few triangles for a point that moved a little
// from `on_surface`, instead of a tree search.
Eigen::Vector3d closest_point_near(const TriangleSurface& surface, const Eigen::Vector3d& point,
                                   const Eigen::Vector3d& on_surface, Index& face);

struct SmoothingOptions {
  int iterations = 10;
  double step = 0.5;  // fraction of the move to the neighbours' midpoint per iteration
};

// The smoothed polyline (a loop repeats its first point at the end). The ends of an open
// path stay where they are, on the boundary.
std::vector<Eigen::Vector3d> smooth_path(const TriangleSurface& surface, const SurfaceProjector& projector,
                                         const TracedPath& path, const SmoothingOptions& options = {});
// smooth_path of each path, in parallel; entry i belongs to paths[i] whatever the thread
// count.
std::vector<std::vector<Eigen::Vector3d>> smooth_paths(const TriangleSurface& surface,
                                                        const SurfaceProjector& projector,
                                                        const std::vector<TracedPath>& paths,
                                                        const SmoothingOptions& options = {});

}  // namespace devfab
