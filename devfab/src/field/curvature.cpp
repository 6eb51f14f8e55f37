// Jet-fitted principal curvatures (Cazals and Pouget 2005 through CGAL's
// Monge_via_jet_fitting) at a scale set by the neighbourhood radius, and their per-face
// tensor average. The one translation unit with the jet-fitting headers.
#include "devfab/field.h"

#include "fabcore/error.h"

#include <CGAL/Eigen_matrix.h>
#include <CGAL/Eigen_vector.h>
#include <CGAL/Monge_via_jet_fitting.h>
#include <CGAL/Simple_cartesian.h>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace devfab {
namespace {

// The least-squares solve of the jet fit by a column-pivoting Householder QR rather than
// CGAL's default Jacobi SVD: the same solution for the full-rank systems the fit builds
// (it gathers more points than coefficients), at a fraction of the cost. The condition
// number it reports is the ratio of the extreme diagonal entries of R, an estimate.
struct QrLeastSquares {
  using FT = double;
  using Vector = CGAL::Eigen_vector<FT>;
  using Matrix = CGAL::Eigen_matrix<FT>;
  static FT solve(const Matrix& M, Vector& B) {
    const Eigen::ColPivHouseholderQR<Matrix::EigenType> qr(M.eigen_object());
    B.eigen_object() = qr.solve(Vector::EigenType(B.eigen_object()));
    const auto diagonal = qr.matrixR().diagonal().cwiseAbs();
    const double smallest = diagonal.minCoeff();
    return smallest > 0.0 ? diagonal.maxCoeff() / smallest : std::numeric_limits<double>::infinity();
  }
};

using Kernel = CGAL::Simple_cartesian<double>;
using Fitting = CGAL::Monge_via_jet_fitting<Kernel, Kernel, QrLeastSquares>;

Eigen::Vector3d to_eigen(const Kernel::Vector_3& v) { return {v.x(), v.y(), v.z()}; }

// Vertices of the neighbourhood of `center`: whole rings are added until a ring brings no
// vertex within `radius` and enough points are gathered; those inside the radius are kept,
// topped up to `minimum` with the nearest others. The centre comes first because the
// jet fit places its origin at the first point.
void gather_neighbourhood(const TriangleSurface& surface, Index center, double radius, std::size_t minimum,
                          std::vector<Index>& stamp, Index stamp_value, std::vector<Index>& ring,
                          std::vector<Index>& next, std::vector<std::pair<double, Index>>& candidates) {
  candidates.clear();
  ring.assign(1, center);
  stamp[center] = stamp_value;
  candidates.emplace_back(0.0, center);
  const Eigen::Vector3d& origin = surface.positions[center];
  while (!ring.empty()) {
    next.clear();
    bool ring_inside = false;
    for (Index v : ring) {
      for (Index k = surface.ring_offsets[v]; k < surface.ring_offsets[v + 1]; ++k) {
        const Index w = surface.ring_vertices[k];
        if (stamp[w] == stamp_value) continue;
        stamp[w] = stamp_value;
        const double distance = (surface.positions[w] - origin).norm();
        candidates.emplace_back(distance, w);
        next.push_back(w);
        if (distance <= radius) ring_inside = true;
      }
    }
    // Enough points: those inside, topped up with the nearest of the rings gathered so far.
    if (!ring_inside && candidates.size() >= minimum) break;
    ring.swap(next);
  }
  std::sort(candidates.begin() + 1, candidates.end());
  std::size_t keep = 1;
  while (keep < candidates.size() && (candidates[keep].first <= radius || keep < minimum)) ++keep;
  candidates.resize(keep);
}

// Per vertex: the jet fit over its neighbourhood, the principal curvatures ordered by
// magnitude. Fills result's vertex arrays and returns the minor directions, which the face
// tensors need.
std::vector<Eigen::Vector3d> fit_vertex_curvatures(const TriangleSurface& surface, const CurvatureOptions& options,
                                                   Curvature& result) {
  const std::size_t vertex_count = surface.num_vertices();
  result.vertex_major_direction.assign(vertex_count, Eigen::Vector3d::Zero());
  result.vertex_major_curvature.assign(vertex_count, 0.0);
  result.vertex_minor_curvature.assign(vertex_count, 0.0);
  const int degree = std::clamp(options.jet_degree, 2, 4);
  const std::size_t coefficients = static_cast<std::size_t>((degree + 1) * (degree + 2) / 2);
  const std::size_t minimum = std::max(options.minimum_points, coefficients + 2);

  std::vector<Eigen::Vector3d> minor_direction(vertex_count, Eigen::Vector3d::Zero());
  std::vector<std::uint8_t> unfitted(vertex_count, 0);

#pragma omp parallel
  {
    std::vector<Index> stamp(vertex_count, invalid_index);
    std::vector<Index> ring, next;
    std::vector<std::pair<double, Index>> candidates;
    std::vector<Kernel::Point_3> points;
    Fitting fitting;
#pragma omp for schedule(static)
    for (long v = 0; v < static_cast<long>(vertex_count); ++v) {
      gather_neighbourhood(surface, static_cast<Index>(v), result.radius, minimum, stamp, static_cast<Index>(v),
                           ring, next, candidates);
      // A one-sided neighbourhood (at the boundary) cannot hold a high-degree jet: the
      // extrapolated terms swamp the curvature, so such vertices take a quadric; so do
      // vertices of tiny components, and those with fewer than 6 points stay unfitted (flat).
      std::size_t vertex_degree = static_cast<std::size_t>(degree);
      for (const auto& candidate : candidates)
        if (surface.vertex_on_boundary[candidate.second]) vertex_degree = 2;
      if (candidates.size() < coefficients) vertex_degree = 2;
      if (candidates.size() < 6) {
        unfitted[v] = 1;
        result.vertex_major_direction[v] = result.vertex_normal[v].unitOrthogonal();
        minor_direction[v] = result.vertex_normal[v].cross(result.vertex_major_direction[v]);
        continue;
      }
      points.clear();
      for (const auto& [distance, w] : candidates) {
        const Eigen::Vector3d& p = surface.positions[w];
        points.emplace_back(p.x(), p.y(), p.z());
      }
      Fitting::Monge_form form = fitting(points.begin(), points.end(), vertex_degree, 2);
      const Eigen::Vector3d& n = result.vertex_normal[v];
      form.comply_wrt_given_normal(Kernel::Vector_3(n.x(), n.y(), n.z()));
      // CGAL measures curvature towards the normal; convex is positive here.
      double k1 = -form.principal_curvatures(0);
      double k2 = -form.principal_curvatures(1);
      Eigen::Vector3d d1 = to_eigen(form.maximal_principal_direction());
      Eigen::Vector3d d2 = to_eigen(form.minimal_principal_direction());
      if (std::abs(k2) > std::abs(k1)) {
        std::swap(k1, k2);
        std::swap(d1, d2);
      }
      // Into the tangent plane of the mesh normal, for a consistent tensor below.
      d1 = (d1 - d1.dot(n) * n).normalized();
      result.vertex_major_direction[v] = d1;
      minor_direction[v] = n.cross(d1);
      result.vertex_major_curvature[v] = k1;
      result.vertex_minor_curvature[v] = k2;
    }
  }
  for (std::uint8_t u : unfitted) result.unfitted_vertices += u;
  return minor_direction;
}

// Per face: the mean of its corners' curvature tensors, diagonalised in the face plane,
// and the anisotropy, zero where the surface is flat at the scale of the bounding box.
void average_face_curvatures(const TriangleSurface& surface, const CurvatureOptions& options,
                             const std::vector<Eigen::Vector3d>& minor_direction, Curvature& result) {
  const std::size_t face_count = surface.num_faces();
  const double flat = options.flat_threshold / std::max(surface.bounding_box_diagonal(), 1e-300);
  result.face_major_direction.resize(face_count);
  result.face_minor_direction.resize(face_count);
  result.face_major_curvature.resize(face_count);
  result.face_minor_curvature.resize(face_count);
  result.face_anisotropy.resize(face_count);
#pragma omp parallel for schedule(static)
  for (long f = 0; f < static_cast<long>(face_count); ++f) {
    const auto& t = surface.triangles[f];
    Eigen::Matrix3d tensor = Eigen::Matrix3d::Zero();
    for (Index v : t) {
      const Eigen::Vector3d& d1 = result.vertex_major_direction[v];
      const Eigen::Vector3d& d2 = minor_direction[v];
      tensor += result.vertex_major_curvature[v] * d1 * d1.transpose() +
                result.vertex_minor_curvature[v] * d2 * d2.transpose();
    }
    tensor /= 3.0;
    const Eigen::Vector3d normal = surface.face_normal(static_cast<Index>(f));
    const Eigen::Vector3d e1 = (surface.positions[t[1]] - surface.positions[t[0]]).normalized();
    const Eigen::Vector3d e2 = normal.cross(e1);
    Eigen::Matrix2d planar;
    planar << e1.dot(tensor * e1), e1.dot(tensor * e2), e2.dot(tensor * e1), e2.dot(tensor * e2);
    planar = 0.5 * (planar + planar.transpose()).eval();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(planar);
    int major = std::abs(eigen.eigenvalues()(1)) >= std::abs(eigen.eigenvalues()(0)) ? 1 : 0;
    const double k_major = eigen.eigenvalues()(major);
    const double k_minor = eigen.eigenvalues()(1 - major);
    const Eigen::Vector2d local = eigen.eigenvectors().col(major);
    const Eigen::Vector3d direction = (local.x() * e1 + local.y() * e2).normalized();
    result.face_major_direction[f] = direction;
    result.face_minor_direction[f] = normal.cross(direction);
    result.face_major_curvature[f] = k_major;
    result.face_minor_curvature[f] = k_minor;
    result.face_anisotropy[f] = std::abs(k_major) > flat ? 1.0 - std::abs(k_minor) / std::abs(k_major) : 0.0;
  }
}

}  // namespace

std::vector<Eigen::Vector3d> vertex_normals(const TriangleSurface& surface) {
  std::vector<Eigen::Vector3d> normals(surface.num_vertices(), Eigen::Vector3d::Zero());
  for (Index f = 0; f < surface.num_faces(); ++f) {
    const auto& t = surface.triangles[f];
    const Eigen::Vector3d weighted =
        (surface.positions[t[1]] - surface.positions[t[0]]).cross(surface.positions[t[2]] - surface.positions[t[0]]);
    for (Index v : t) normals[v] += weighted;
  }
  for (auto& n : normals) {
    const double length = n.norm();
    n = length > 0.0 ? Eigen::Vector3d(n / length) : Eigen::Vector3d::UnitZ();
  }
  return normals;
}

Curvature compute_curvature(const TriangleSurface& surface, const CurvatureOptions& options) {
  Curvature result;
  result.radius = options.radius_factor * surface.mean_edge_length();
  result.vertex_normal = vertex_normals(surface);
  const std::vector<Eigen::Vector3d> minor_direction = fit_vertex_curvatures(surface, options, result);
  average_face_curvatures(surface, options, minor_direction, result);
  return result;
}

}  // namespace devfab
