// The constrained triangulation of one face that curves cross (refinement.cpp asks, and
// face_triangulation.cpp, the one translation unit with CGAL's 2D triangulation headers,
// answers). Coordinates are in the face's own plane.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

namespace devfab::internal {

struct FaceTriangulationInput {
  // Local points: the face's corners and the points on its edges, in counter-clockwise
  // order along the boundary (`boundary` lists them), and points inside.
  std::vector<Eigen::Vector2d> points;
  std::vector<int> boundary;
  // Curve pieces between two local points; they may cross each other.
  std::vector<std::array<int, 2>> segments;
};

struct FaceTriangulation {
  // Points made where segments cross: local index points.size() + k.
  std::vector<Eigen::Vector2d> crossings;
  // Counter-clockwise triangles over local indices, inside the boundary.
  std::vector<std::array<int, 3>> triangles;
  // Per input segment, its vertices from its first point to its second, crossings included.
  std::vector<std::vector<int>> segment_vertices;
  // alias[k]: the local point that stands for point k (itself, unless two coincide).
  std::vector<int> alias;
};

FaceTriangulation triangulate_face(const FaceTriangulationInput& input);

}  // namespace devfab::internal
