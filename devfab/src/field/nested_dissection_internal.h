// A nested-dissection elimination order for the sparse Cholesky factorisation of the
// cross-field system (geometric nested dissection, George 1973; Miller, Teng, Thurston,
// Vavasis 1998), computed from the positions of the unknowns.
#pragma once

#include "devfab/prepare.h"

#include <Eigen/Core>
#include <vector>

namespace devfab::internal {

// A permutation of the points 0 .. n - 1 (entry k is the point eliminated k-th), for the
// graph whose neighbours of point i are neighbours[neighbour_offsets[i] ..
// neighbour_offsets[i + 1]). The points are split at the median of their longest extent,
// the points of the first half that touch the second half form the separator, and each
// order is the two halves' orders followed by the separator.
std::vector<int> nested_dissection_order(const std::vector<Eigen::Vector3d>& points,
                                         const std::vector<Index>& neighbour_offsets,
                                         const std::vector<Index>& neighbours);

}  // namespace devfab::internal
