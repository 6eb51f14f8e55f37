// As-rigid-as-possible flattening (Liu, Zhang, Xu, Gotsman and Gortler 2008, "A local/global
// approach to mesh parameterization"): each triangle's best rotation of its own isometric
// 2D copy (local step), then the positions that fit all rotated copies best (global step,
// a cotangent Laplacian system that does not change between iterations).
#include "patches/parametrisation_internal.h"

#include "fabcore/sparse_cholesky.h"

#include <algorithm>
#include <cmath>

namespace devfab::internal {
namespace {

// Cotangent weights kept positive and bounded: an obtuse angle contributes nothing, a
// needle no more than a 1000:1 weight, so the matrix stays definite on any refined patch.
double bounded_cotangent(const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
  const double cross = std::abs(u.x() * v.y() - u.y() * v.x());
  const double dot = u.dot(v);
  if (!(cross > 0.0)) return 1e3;
  return std::clamp(dot / cross, 1e-3, 1e3);
}

}  // namespace

void as_rigid_as_possible(const std::vector<Eigen::Vector3d>& positions,
                          const std::vector<std::array<Index, 3>>& triangles, std::vector<Eigen::Vector2d>& uv,
                          int iterations) {
  const std::size_t vertex_count = positions.size();
  const std::size_t triangle_count = triangles.size();
  if (vertex_count < 3 || triangle_count == 0 || iterations <= 0) return;
  // Each triangle's isometric copy in its own plane, and the weight of each of its edges
  // (edge i from corner i to i + 1, weighted by the cotangent of the angle opposite it).
  std::vector<std::array<Eigen::Vector2d, 3>> rest(triangle_count);
  std::vector<std::array<double, 3>> weight(triangle_count);
  for (std::size_t t = 0; t < triangle_count; ++t) {
    const Eigen::Vector3d& a = positions[triangles[t][0]];
    const Eigen::Vector3d e1 = positions[triangles[t][1]] - a, e2 = positions[triangles[t][2]] - a;
    const double length = e1.norm();
    const Eigen::Vector3d x = length > 0.0 ? Eigen::Vector3d(e1 / length) : Eigen::Vector3d::UnitX();
    const Eigen::Vector3d n = e1.cross(e2);
    const Eigen::Vector3d y = n.norm() > 0.0 ? Eigen::Vector3d(n.normalized().cross(x)) : Eigen::Vector3d::UnitY();
    rest[t] = {Eigen::Vector2d::Zero(), Eigen::Vector2d(length, 0.0), Eigen::Vector2d(e2.dot(x), e2.dot(y))};
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector2d& opposite = rest[t][(i + 2) % 3];
      weight[t][i] = bounded_cotangent(rest[t][i] - opposite, rest[t][(i + 1) % 3] - opposite);
    }
  }
  // Vertex 0 is pinned: the energy does not see translations.
  constexpr Index pinned = 0;
  auto free_index = [](Index v) { return static_cast<int>(v > pinned ? v - 1 : v); };
  const int free_count = static_cast<int>(vertex_count - 1);
  std::vector<Eigen::Triplet<double, int>> entries;
  for (std::size_t t = 0; t < triangle_count; ++t)
    for (int i = 0; i < 3; ++i) {
      const Index a = triangles[t][i], b = triangles[t][(i + 1) % 3];
      const double w = weight[t][i];
      if (a != pinned) entries.emplace_back(free_index(a), free_index(a), w);
      if (b != pinned) entries.emplace_back(free_index(b), free_index(b), w);
      if (a != pinned && b != pinned) {
        entries.emplace_back(std::max(free_index(a), free_index(b)), std::min(free_index(a), free_index(b)), -w);
      }
    }
  fabcore::SparseMatrix matrix(free_count, free_count);
  matrix.setFromTriplets(entries.begin(), entries.end());
  // Patches are modelled in parallel, and CHOLMOD's supernodal factorisation and solves
  // call the BLAS: the same run on a cube (six faces flattened together) once passed and
  // once stopped with "not positive definite", a matrix that is a Laplacian with positive
  // weights and one vertex pinned. One thread at a time factorises or solves; the local
  // steps stay parallel.
  fabcore::SparseCholesky solver;
#pragma omp critical(devfab_cholmod)
  solver.compute(matrix);

  std::vector<Eigen::Matrix2d> rotation(triangle_count);
  Eigen::MatrixXd rhs(free_count, 2);
  for (int iteration = 0; iteration < iterations; ++iteration) {
    for (std::size_t t = 0; t < triangle_count; ++t) {
      Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
      for (int i = 0; i < 3; ++i) {
        const Index a = triangles[t][i], b = triangles[t][(i + 1) % 3];
        covariance += weight[t][i] * (uv[a] - uv[b]) * (rest[t][i] - rest[t][(i + 1) % 3]).transpose();
      }
      // The rotation closest to the covariance (its polar factor, kept a rotation).
      const double angle = std::atan2(covariance(1, 0) - covariance(0, 1), covariance(0, 0) + covariance(1, 1));
      rotation[t] << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
    }
    rhs.setZero();
    for (std::size_t t = 0; t < triangle_count; ++t)
      for (int i = 0; i < 3; ++i) {
        const Index a = triangles[t][i], b = triangles[t][(i + 1) % 3];
        const Eigen::Vector2d target = weight[t][i] * (rotation[t] * (rest[t][i] - rest[t][(i + 1) % 3]));
        if (a != pinned) rhs.row(free_index(a)) += target.transpose();
        if (b != pinned) rhs.row(free_index(b)) -= target.transpose();
        // The pinned vertex's known position moves to the right-hand side.
        if (a == pinned && b != pinned) rhs.row(free_index(b)) += weight[t][i] * uv[pinned].transpose();
        if (b == pinned && a != pinned) rhs.row(free_index(a)) += weight[t][i] * uv[pinned].transpose();
      }
    Eigen::MatrixXd solution;
#pragma omp critical(devfab_cholmod)
    solution = solver.solve(rhs);
    for (Index v = 0; v < vertex_count; ++v)
      if (v != pinned) uv[v] = solution.row(free_index(v)).transpose();
  }
}

}  // namespace devfab::internal
