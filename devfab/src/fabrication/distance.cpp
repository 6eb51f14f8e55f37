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

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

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
  auto distance = [&](const Eigen::Vector3d& p) {
    const Point q(p.x(), p.y(), p.z());
    return std::sqrt(CGAL::to_double(tree.squared_distance(q)));
  };
  const std::size_t count = from.triangles.size();
  std::vector<double> weighted(count, 0.0), areas(count, 0.0);
  // The tree is built (build and accelerate_distance_queries) before the loop and only queried in it;
  // the sums are taken in triangle order after it, whatever the threads.
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < count; ++k) {
    const auto& t = from.triangles[k];
    const Eigen::Vector3d& a = from.positions[t[0]];
    const Eigen::Vector3d& b = from.positions[t[1]];
    const Eigen::Vector3d& c = from.positions[t[2]];
    const double s = 0.5 * (b - a).cross(c - a).norm();
    if (!(s > 0.0)) continue;
    const double corners = distance(a) + distance(b) + distance(c);
    const double middles = distance(0.5 * (a + b)) + distance(0.5 * (b + c)) + distance(0.5 * (c + a));
    const double centre = distance((a + b + c) / 3.0);
    weighted[k] = s * (corners * 3.0 + middles * 8.0 + centre * 27.0) / 60.0;
    areas[k] = s;
  }
  double total = 0.0, area = 0.0;
  for (std::size_t k = 0; k < count; ++k) total += weighted[k], area += areas[k];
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

namespace {

// The triangles k of `soup` with keep(k), with their own copy of the points they use.
template <typename Keep>
TriangleSoup select_triangles(const TriangleSoup& soup, Keep&& keep) {
  TriangleSoup chosen;
  std::vector<Index> position(soup.positions.size(), invalid_index);
  for (std::size_t k = 0; k < soup.triangles.size(); ++k) {
    if (!keep(k)) continue;
    std::array<Index, 3> copy{};
    for (int i = 0; i < 3; ++i) {
      const Index v = soup.triangles[k][i];
      if (position[v] == invalid_index) {
        position[v] = static_cast<Index>(chosen.positions.size());
        chosen.positions.push_back(soup.positions[v]);
      }
      copy[i] = position[v];
    }
    chosen.triangles.push_back(copy);
  }
  return chosen;
}

double one_sided(const TriangleSoup& from, const Mesh& to, double error) {
  if (from.triangles.empty()) return 0.0;
  return PMP::bounded_error_Hausdorff_distance<CGAL::Sequential_tag>(to_mesh(from), to, error);
}

}  // namespace

PartDistances part_distances(const std::vector<TriangleSoup>& parts, const TriangleSoup& to, double bound,
                             double error) {
  constexpr std::size_t runs = 8;
  TriangleSoup all;
  for (const auto& part : parts) {
    const Index base = static_cast<Index>(all.positions.size());
    all.positions.insert(all.positions.end(), part.positions.begin(), part.positions.end());
    for (const auto& t : part.triangles) all.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  }
  const Mesh all_mesh = to_mesh(all), to_whole = to_mesh(to);
  PartDistances out;
  out.away.assign(parts.size(), 0.0);
  std::vector<double> toward(runs, 0.0);
  const std::size_t tasks = runs + parts.size();
  // Each task one CGAL distance on meshes of its own; the meshes above are only read.
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t task = 0; task < tasks; ++task) {
    if (task < runs) {
      const std::size_t n = to.triangles.size();
      const std::size_t first = n * task / runs, last = n * (task + 1) / runs;
      const auto run = select_triangles(to, [&](std::size_t k) { return k >= first && k < last; });
      toward[task] = all.triangles.empty() ? 0.0 : one_sided(run, all_mesh, error);
      continue;
    }
    const std::size_t p = task - runs;
    const TriangleSoup& part = parts[p];
    if (part.triangles.empty()) continue;
    Eigen::AlignedBox3d box;
    for (const auto& t : part.triangles)
      for (Index v : t) box.extend(part.positions[v]);
    const double reach = bound + error;
    box.min().array() -= reach;
    box.max().array() += reach;
    // The triangles of `to` whose bounding boxes meet the part's, widened by the reach.
    const TriangleSoup near = select_triangles(to, [&](std::size_t k) {
      const auto& t = to.triangles[k];
      Eigen::AlignedBox3d bounds(to.positions[t[0]]);
      bounds.extend(to.positions[t[1]]).extend(to.positions[t[2]]);
      return bounds.intersects(box);
    });
    double distance = near.triangles.empty() ? std::numeric_limits<double>::infinity()
                                             : one_sided(part, to_mesh(near), error);
    // Beyond bound + error the nearby triangles may not hold the nearest point: measure again
    // against all of `to`.
    if (!(distance <= reach)) distance = one_sided(part, to_whole, error);
    out.away[p] = distance;
  }
  out.total.hausdorff = 0.0;
  for (double d : toward) out.total.hausdorff = std::max(out.total.hausdorff, d);
  for (double d : out.away) out.total.hausdorff = std::max(out.total.hausdorff, d);
  Tree tree_all(faces(all_mesh).first, faces(all_mesh).second, all_mesh);
  Tree tree_to(faces(to_whole).first, faces(to_whole).second, to_whole);
  // CGAL builds a tree at its first query unless told before: build both here, since the
  // queries that follow run in parallel.
  for (Tree* tree : {&tree_all, &tree_to}) {
    tree->build();
    tree->accelerate_distance_queries();
  }
  out.total.mean = 0.5 * (mean_distance(all, tree_to) + mean_distance(to, tree_all));
  return out;
}

}  // namespace devfab
