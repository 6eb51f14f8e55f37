// Measures of the prepared triangle surface.
#include "devfab/prepare.h"

#include <algorithm>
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

}  // namespace devfab
