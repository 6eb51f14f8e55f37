// Flattening a disk patch: the conformal start (CGAL's LSCM, parametrisation.cpp, the one
// translation unit with CGAL's parametrisation headers), the as-rigid-as-possible steps
// (arap.cpp, on fabcore's SparseCholesky) and the simple-polygon test of the result.
#pragma once

#include "devfab/prepare.h"

#include <Eigen/Core>
#include <array>
#include <vector>

namespace devfab::internal {

// Least-squares conformal map (Lévy et al. 2002) of a triangulated disk, by CGAL's
// LSCM_parameterizer_3 with two far boundary vertices pinned. False when CGAL reports a
// failure (uv is then untouched).
bool conformal_map(const std::vector<Eigen::Vector3d>& positions, const std::vector<std::array<Index, 3>>& triangles,
                   std::vector<Eigen::Vector2d>& uv);

// Local/global as-rigid-as-possible iterations (Liu et al. 2008) from `uv`, one vertex
// pinned; the global step's matrix (cotangent weights of the 3D triangles) is factorised
// once and every iteration reuses it.
void as_rigid_as_possible(const std::vector<Eigen::Vector3d>& positions,
                          const std::vector<std::array<Index, 3>>& triangles, std::vector<Eigen::Vector2d>& uv,
                          int iterations);

// Whether the closed polygon (no repeated last point) does not touch or cross itself
// (CGAL::is_simple_2, exact predicates).
bool is_simple_polygon(const std::vector<Eigen::Vector2d>& polygon);

}  // namespace devfab::internal
