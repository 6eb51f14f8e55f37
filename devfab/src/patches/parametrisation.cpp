// The conformal start of a patch's flattening and the simple-polygon test (see
// parametrisation_internal.h): a CGAL Surface_mesh of the patch, LSCM_parameterizer_3 on it,
// and CGAL::is_simple_2 with exact predicates.
#include "patches/parametrisation_internal.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2_algorithms.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_parameterization/LSCM_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/parameterize.h>
#include <CGAL/Polygon_mesh_processing/border.h>

namespace devfab::internal {
namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
namespace SMP = CGAL::Surface_mesh_parameterization;

}  // namespace

bool conformal_map(const std::vector<Eigen::Vector3d>& positions, const std::vector<std::array<Index, 3>>& triangles,
                   std::vector<Eigen::Vector2d>& uv) {
  Mesh mesh;
  std::vector<Mesh::Vertex_index> vertices;
  vertices.reserve(positions.size());
  for (const auto& p : positions) vertices.push_back(mesh.add_vertex(Kernel::Point_3(p.x(), p.y(), p.z())));
  for (const auto& t : triangles)
    if (mesh.add_face(vertices[t[0]], vertices[t[1]], vertices[t[2]]) == Mesh::null_face()) return false;
  Mesh::Halfedge_index border = Mesh::null_halfedge();
  for (Mesh::Halfedge_index h : mesh.halfedges())
    if (mesh.is_border(h)) {
      border = h;
      break;
    }
  if (border == Mesh::null_halfedge()) return false;
  auto map = mesh.add_property_map<Mesh::Vertex_index, Kernel::Point_2>("v:uv").first;
  const SMP::Error_code status = SMP::parameterize(mesh, SMP::LSCM_parameterizer_3<Mesh>(), border, map);
  if (status != SMP::OK) return false;
  uv.resize(positions.size());
  for (std::size_t v = 0; v < positions.size(); ++v) {
    const Kernel::Point_2& p = map[vertices[v]];
    uv[v] = Eigen::Vector2d(p.x(), p.y());
    if (!uv[v].allFinite()) return false;
  }
  return true;
}

bool is_simple_polygon(const std::vector<Eigen::Vector2d>& polygon) {
  using Exact = CGAL::Exact_predicates_inexact_constructions_kernel;
  std::vector<Exact::Point_2> points;
  points.reserve(polygon.size());
  for (const auto& p : polygon) points.emplace_back(p.x(), p.y());
  if (points.size() < 3) return false;
  return CGAL::is_simple_2(points.begin(), points.end(), Exact());
}

}  // namespace devfab::internal
