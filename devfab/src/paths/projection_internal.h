// The closest-point walk of projection.cpp with the caller's buffer, for the smoothing
// loop, which projects every point of a path at every step.
#pragma once

#include "devfab/prepare.h"

#include <Eigen/Core>
#include <vector>

namespace devfab::internal {

// closest_point_near (paths.h) with `reached` as the buffer for the faces reached (kept in
// the order they are reached, so ties go to the first, whatever the thread).
Eigen::Vector3d closest_point_near(const TriangleSurface& surface, const Eigen::Vector3d& point,
                                   const Eigen::Vector3d& on_surface, Index& face, std::vector<Index>& reached);

}  // namespace devfab::internal
