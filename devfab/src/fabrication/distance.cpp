// Distances between the strips and the input (see fabrication.h): CGAL's bounded-error
// Hausdorff distance (Polygon Mesh Processing) and a sampled mean distance on CGAL's AABB
// tree. The one translation unit of the fabrication stage with CGAL's distance headers.
#include "devfab/fabrication.h"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/distance.h>
#include <CGAL/Surface_mesh.h>

#include <cmath>

namespace devfab {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
using Primitive = CGAL::AABB_face_graph_triangle_primitive<Mesh>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;
namespace PMP = CGAL::Polygon_mesh_processing;

// The soup as a mesh; a triangle that would make it non-manifold gets its own corners.
Mesh to_mesh(const TriangleSoup& soup) {
  Mesh mesh;
  std::vector<Mesh::Vertex_index> vertices;
  vertices.reserve(soup.positions.size());
  auto point = [](const Eigen::Vector3d& p) { return Point(p.x(), p.y(), p.z()); };
  for (const auto& p : soup.positions) vertices.push_back(mesh.add_vertex(point(p)));
  for (const auto& t : soup.triangles) {
    if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) continue;
    if (mesh.add_face(vertices[t[0]], vertices[t[1]], vertices[t[2]]) != Mesh::null_face()) continue;
    mesh.add_face(mesh.add_vertex(point(soup.positions[t[0]])), mesh.add_vertex(point(soup.positions[t[1]])),
                  mesh.add_vertex(point(soup.positions[t[2]])));
  }
  return mesh;
}

// Area-weighted mean distance from `from` to the surface of `tree`: seven samples per
// triangle, the corners, edge midpoints and centroid with weights 3, 8 and 27 out of 60
// (the seven-point rule, exact for cubic integrands over a triangle).
double mean_distance(const TriangleSoup& from, const Tree& tree) {
  double total = 0.0, area = 0.0;
  auto distance = [&](const Eigen::Vector3d& p) {
    const Point q(p.x(), p.y(), p.z());
    return std::sqrt(CGAL::to_double(tree.squared_distance(q)));
  };
  for (const auto& t : from.triangles) {
    const Eigen::Vector3d& a = from.positions[t[0]];
    const Eigen::Vector3d& b = from.positions[t[1]];
    const Eigen::Vector3d& c = from.positions[t[2]];
    const double s = 0.5 * (b - a).cross(c - a).norm();
    if (!(s > 0.0)) continue;
    const double corners = distance(a) + distance(b) + distance(c);
    const double middles = distance(0.5 * (a + b)) + distance(0.5 * (b + c)) + distance(0.5 * (c + a));
    const double centre = distance((a + b + c) / 3.0);
    total += s * (corners * 3.0 + middles * 8.0 + centre * 27.0) / 60.0;
    area += s;
  }
  return area > 0.0 ? total / area : 0.0;
}

}  // namespace

SurfaceDistance surface_distance(const TriangleSoup& a, const TriangleSoup& b, double error) {
  const Mesh ma = to_mesh(a), mb = to_mesh(b);
  SurfaceDistance out;
  out.hausdorff = PMP::bounded_error_symmetric_Hausdorff_distance<CGAL::Sequential_tag>(ma, mb, error);
  Tree tree_a(faces(ma).first, faces(ma).second, ma), tree_b(faces(mb).first, faces(mb).second, mb);
  tree_a.accelerate_distance_queries();
  tree_b.accelerate_distance_queries();
  out.mean = 0.5 * (mean_distance(a, tree_b) + mean_distance(b, tree_a));
  return out;
}

std::vector<double> one_sided_distances(const std::vector<TriangleSoup>& parts, const TriangleSoup& to, double error) {
  const Mesh target = to_mesh(to);
  std::vector<double> out;
  out.reserve(parts.size());
  for (const auto& part : parts)
    out.push_back(PMP::bounded_error_Hausdorff_distance<CGAL::Sequential_tag>(to_mesh(part), target, error));
  return out;
}

}  // namespace devfab
