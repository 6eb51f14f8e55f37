// Shared helpers of the devfab tests: a one-call pipeline over procedural meshes and
// reference geometry (brute-force point-triangle distance).
#pragma once

#include "devfab/embedding.h"
#include "devfab/field.h"
#include "devfab/prepare.h"
#include "devfab/procedural.h"

#include "fabcore/constants.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

namespace devfab_test {

struct Pipeline {
  devfab::TriangleSurface surface;
  devfab::Curvature curvature;
  devfab::CrossField field;
};

inline Pipeline run_pipeline(const fabcore::MeshData& mesh, const devfab::FieldOptions& options = {}) {
  Pipeline p;
  devfab::PrepareOptions prepare;
  prepare.allow_remesh = false;
  p.surface = devfab::prepare_surface(mesh, "test mesh", prepare);
  p.curvature = devfab::compute_curvature(p.surface);
  p.field = devfab::compute_cross_field(p.surface, p.curvature, options);
  return p;
}

// Distance from p to triangle (a, b, c), by projection on the plane or else on the edges.
inline double point_triangle_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                      const Eigen::Vector3d& c) {
  const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
  const Eigen::Vector3d q = p - (p - a).dot(n) * n;
  auto inside = [&](const Eigen::Vector3d& u, const Eigen::Vector3d& v) { return (v - u).cross(q - u).dot(n) >= 0.0; };
  if (inside(a, b) && inside(b, c) && inside(c, a)) return std::abs((p - a).dot(n));
  auto segment = [&](const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
    const double t = std::clamp((p - u).dot(v - u) / (v - u).squaredNorm(), 0.0, 1.0);
    return (p - (u + t * (v - u))).norm();
  };
  return std::min({segment(a, b), segment(b, c), segment(c, a)});
}

inline double distance_to_surface(const devfab::TriangleSurface& s, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& t : s.triangles)
    best = std::min(best, point_triangle_distance(p, s.positions[t[0]], s.positions[t[1]], s.positions[t[2]]));
  return best;
}

// The surface point closest to p, by brute force over all faces.
inline devfab::SurfacePoint locate(const devfab::TriangleSurface& s, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  devfab::Index best_face = 0;
  for (devfab::Index f = 0; f < s.num_faces(); ++f) {
    const auto& t = s.triangles[f];
    const double d = point_triangle_distance(p, s.positions[t[0]], s.positions[t[1]], s.positions[t[2]]);
    if (d < best) {
      best = d;
      best_face = f;
    }
  }
  return devfab::face_point(s, best_face, p);
}

// A curve through `count` points evenly spaced from a to b (straight in space), each put
// on the surface by locate().
inline devfab::SurfaceCurve straight_curve(const devfab::TriangleSurface& s, const Eigen::Vector3d& a,
                                           const Eigen::Vector3d& b, int count, devfab::Index path) {
  devfab::SurfaceCurve curve;
  curve.path = path;
  for (int i = 0; i < count; ++i) curve.points.push_back(locate(s, a + (b - a) * (static_cast<double>(i) / (count - 1))));
  return curve;
}

}  // namespace devfab_test
