// Closest points on the surface: CGAL's AABB tree over the surface triangles for a point
// anywhere, and a walk over the faces around a known one for a point that moved a little.
// The one translation unit with the AABB headers.
#include "devfab/paths.h"

#include "paths/projection_internal.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>

namespace devfab {
namespace {
using Kernel = CGAL::Simple_cartesian<double>;
using Triangle = Kernel::Triangle_3;
using Iterator = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, Iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;
Kernel::Point_3 to_cgal(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }
}  // namespace

struct SurfaceProjector::Impl {
  std::vector<Triangle> triangles;
  Tree tree;
};

SurfaceProjector::SurfaceProjector(const TriangleSurface& surface) : impl_(std::make_unique<Impl>()) {
  impl_->triangles.reserve(surface.num_faces());
  for (const auto& t : surface.triangles)
    impl_->triangles.emplace_back(to_cgal(surface.positions[t[0]]), to_cgal(surface.positions[t[1]]),
                                  to_cgal(surface.positions[t[2]]));
  impl_->tree.insert(impl_->triangles.cbegin(), impl_->triangles.cend());
  impl_->tree.build();
  // Built now, so that later const queries from several threads never build it lazily.
  impl_->tree.accelerate_distance_queries();
}

SurfaceProjector::~SurfaceProjector() = default;
SurfaceProjector::SurfaceProjector(SurfaceProjector&&) noexcept = default;
SurfaceProjector& SurfaceProjector::operator=(SurfaceProjector&&) noexcept = default;

Eigen::Vector3d SurfaceProjector::closest_point(const Eigen::Vector3d& point) const {
  const Kernel::Point_3 closest = impl_->tree.closest_point(to_cgal(point));
  return {closest.x(), closest.y(), closest.z()};
}

double SurfaceProjector::distance(const Eigen::Vector3d& point) const {
  return std::sqrt(impl_->tree.squared_distance(to_cgal(point)));
}

std::pair<Eigen::Vector3d, Index> SurfaceProjector::closest_point_and_face(const Eigen::Vector3d& point) const {
  const auto found = impl_->tree.closest_point_and_primitive(to_cgal(point));
  const Index face = static_cast<Index>(found.second - impl_->triangles.cbegin());
  return {Eigen::Vector3d(found.first.x(), found.first.y(), found.first.z()), face};
}

namespace {

// Closest point of triangle (a, b, c) to p by the Voronoi regions of its corners, edges and
// interior (Ericson 2005, Real-Time Collision Detection, 5.1.5).
Eigen::Vector3d closest_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                  const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + (d1 / (d1 - d3)) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denominator = va + vb + vc;
  if (!(denominator > 0.0)) {
    // A degenerate triangle: the nearest of its corners.
    const double da = ap.squaredNorm(), db = bp.squaredNorm(), dc = cp.squaredNorm();
    if (da <= db && da <= dc) return a;
    return db <= dc ? b : c;
  }
  const double v = vb / denominator, w = vc / denominator;
  return a + v * ab + w * ac;
}

Eigen::Vector3d closest_on_face(const TriangleSurface& surface, const Eigen::Vector3d& p, Index f) {
  const auto& t = surface.triangles[f];
  return closest_on_triangle(p, surface.positions[t[0]], surface.positions[t[1]], surface.positions[t[2]]);
}

}  // namespace

namespace internal {

Eigen::Vector3d closest_point_near(const TriangleSurface& surface, const Eigen::Vector3d& point,
                                   const Eigen::Vector3d& on_surface, Index& face, std::vector<Index>& reached) {
  // The closest point is no farther from `point` than `on_surface` is, so it lies on a face
  // that reaches into that ball; those connected to `face` are found across edges from it.
  const double reach = (point - on_surface).squaredNorm() * (1.0 + 1e-9);
  reached.assign(1, face);
  Eigen::Vector3d best = closest_on_face(surface, point, face);
  double best_distance = (best - point).squaredNorm();
  Index best_face = face;
  for (std::size_t k = 0; k < reached.size(); ++k) {
    const Index f = reached[k];
    if (k > 0) {
      const Eigen::Vector3d candidate = closest_on_face(surface, point, f);
      const double distance = (candidate - point).squaredNorm();
      if (distance > reach) continue;
      if (distance < best_distance) {
        best = candidate;
        best_distance = distance;
        best_face = f;
      }
    }
    for (int i = 0; i < 3; ++i) {
      const Index e = surface.face_edges[f][i];
      const Index g = surface.edge_faces[e][0] == f ? surface.edge_faces[e][1] : surface.edge_faces[e][0];
      if (g != invalid_index && std::find(reached.begin(), reached.end(), g) == reached.end()) reached.push_back(g);
    }
  }
  face = best_face;
  return best;
}

}  // namespace internal

Eigen::Vector3d closest_point_near(const TriangleSurface& surface, const Eigen::Vector3d& point,
                                   const Eigen::Vector3d& on_surface, Index& face) {
  std::vector<Index> reached;
  return internal::closest_point_near(surface, point, on_surface, face, reached);
}

}  // namespace devfab
