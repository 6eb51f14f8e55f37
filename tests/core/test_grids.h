// A jittered triangulated unit square for the sparse-solver tests: (cells+1)^2 vertices in
// the z = 0 plane, interior ones moved by up to `amplitude` cells, cells split along
// alternating diagonals, boundary vertices flagged.
#pragma once

#include <Eigen/Core>

#include <array>
#include <random>
#include <vector>

namespace fabcore::test_grids {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> positions;
  std::vector<std::array<int, 3>> triangles;
  std::vector<bool> boundary;
};

inline TriangleMesh jittered_grid(int cells, unsigned seed, double amplitude = 0.2) {
  TriangleMesh mesh;
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> jitter(-amplitude, amplitude);
  const double spacing = 1.0 / cells;
  for (int j = 0; j <= cells; ++j) {
    for (int i = 0; i <= cells; ++i) {
      const bool on_boundary = i == 0 || j == 0 || i == cells || j == cells;
      Eigen::Vector3d position(i * spacing, j * spacing, 0.0);
      if (!on_boundary) {
        position.x() += jitter(generator) * spacing;
        position.y() += jitter(generator) * spacing;
      }
      mesh.positions.push_back(position);
      mesh.boundary.push_back(on_boundary);
    }
  }
  const auto vertex = [cells](int i, int j) { return j * (cells + 1) + i; };
  for (int j = 0; j < cells; ++j) {
    for (int i = 0; i < cells; ++i) {
      const int a = vertex(i, j), b = vertex(i + 1, j), c = vertex(i + 1, j + 1), d = vertex(i, j + 1);
      if ((i + j) % 2 == 0) {
        mesh.triangles.push_back({a, b, c});
        mesh.triangles.push_back({a, c, d});
      } else {
        mesh.triangles.push_back({a, b, d});
        mesh.triangles.push_back({b, c, d});
      }
    }
  }
  return mesh;
}

}  // namespace fabcore::test_grids
