// Variational Shape Approximation as devfab's baseline (see compare.h): the one translation
// unit with CGAL's Surface_mesh_approximation headers.
#include "devfab/compare.h"

#include "patches/parametrisation_internal.h"

#include "fabcore/error.h"
#include "fabcore/stage_timer.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_approximation/approximate_triangle_mesh.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>

namespace devfab {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
namespace VSA = CGAL::Surface_mesh_approximation;

// One region of faces cut out as its own triangle set, flattened when it is a disk.
VsaRegion flatten_region(const TriangleSurface& surface, std::vector<Index> faces) {
  VsaRegion region;
  std::unordered_map<Index, Index> local;
  std::vector<Eigen::Vector3d> positions;
  std::vector<std::array<Index, 3>> triangles;
  for (Index f : faces) {
    std::array<Index, 3> t{};
    for (int k = 0; k < 3; ++k) {
      const Index v = surface.triangles[f][k];
      const auto found = local.emplace(v, static_cast<Index>(positions.size()));
      if (found.second) positions.push_back(surface.positions[v]);
      t[k] = found.first->second;
    }
    triangles.push_back(t);
  }
  auto edge = [](Index a, Index b) { return std::make_pair(std::min(a, b), std::max(a, b)); };
  std::map<std::pair<Index, Index>, int> uses;
  for (const auto& t : triangles)
    for (int k = 0; k < 3; ++k) ++uses[edge(t[k], t[(k + 1) % 3])];
  std::map<Index, Index> next;  // along the boundary, the region on the left
  for (const auto& t : triangles)
    for (int k = 0; k < 3; ++k)
      if (uses[edge(t[k], t[(k + 1) % 3])] == 1) next[t[k]] = t[(k + 1) % 3];
  std::size_t loops = 0;
  std::vector<Index> first_loop;
  std::map<Index, bool> seen;
  for (const auto& entry : next) {
    if (seen[entry.first]) continue;
    ++loops;
    std::vector<Index> loop;
    for (Index v = entry.first; !seen[v]; v = next[v]) {
      seen[v] = true;
      loop.push_back(v);
      if (next.count(v) == 0) break;
    }
    if (first_loop.empty()) first_loop = loop;
  }
  const long euler =
      static_cast<long>(positions.size()) - static_cast<long>(uses.size()) + static_cast<long>(triangles.size());
  region.faces = std::move(faces);
  region.disk = loops == 1 && euler == 1;
  if (!region.disk) return region;
  std::vector<Eigen::Vector2d> uv;
  if (!internal::conformal_map(positions, triangles, uv)) return region;
  internal::as_rigid_as_possible(positions, triangles, uv, 12);
  std::vector<Eigen::Vector2d> outline;
  for (Index v : first_loop) outline.push_back(uv[v]);
  region.simple = internal::is_simple_polygon(outline);
  double total = 0.0, weight = 0.0;
  for (const auto& entry : uses) {
    const auto [a, b] = entry.first;
    const double l3 = (positions[a] - positions[b]).norm();
    if (!(l3 > 0.0)) continue;
    const double strain = std::abs((uv[a] - uv[b]).norm() - l3) / l3;
    region.strain_max = std::max(region.strain_max, strain);
    total += strain * l3;
    weight += l3;
  }
  region.strain_mean = weight > 0.0 ? total / weight : 0.0;
  return region;
}

}  // namespace

VsaResult approximate_vsa(const TriangleSurface& surface, std::size_t proxies) {
  const fabcore::Clock::time_point start = fabcore::Clock::now();
  Mesh mesh;
  std::vector<Mesh::Vertex_index> vertices;
  for (const auto& p : surface.positions) vertices.push_back(mesh.add_vertex(Point(p.x(), p.y(), p.z())));
  for (const auto& t : surface.triangles) mesh.add_face(vertices[t[0]], vertices[t[1]], vertices[t[2]]);
  auto proxy = mesh.add_property_map<Mesh::Face_index, std::size_t>("f:proxy", 0).first;
  std::vector<Point> anchors;
  std::vector<std::array<std::size_t, 3>> triangles;
  // The result tells whether the approximating mesh is 2-manifold; one that is not still has
  // its anchors and triangles, which is all the distance needs.
  VSA::approximate_triangle_mesh(mesh, CGAL::parameters::max_number_of_proxies(std::max<std::size_t>(proxies, 1))
                                           .number_of_iterations(30)
                                           .face_proxy_map(proxy)
                                           .anchors(std::back_inserter(anchors))
                                           .triangles(std::back_inserter(triangles)));
  VsaResult result;
  std::vector<std::vector<Index>> region_faces;
  for (Mesh::Face_index f : mesh.faces()) {
    if (proxy[f] >= region_faces.size()) region_faces.resize(proxy[f] + 1);
    region_faces[proxy[f]].push_back(static_cast<Index>(f.idx()));
  }
  for (const Point& p : anchors) result.approximation.positions.emplace_back(p.x(), p.y(), p.z());
  for (const auto& t : triangles)
    result.approximation.triangles.push_back({static_cast<Index>(t[0]), static_cast<Index>(t[1]), static_cast<Index>(t[2])});
  if (result.approximation.triangles.empty())
    throw fabcore::NumericalError("compare: CGAL's shape approximation gave no mesh with " + std::to_string(proxies) +
                                  " proxies");
  for (auto& faces : region_faces) result.regions.push_back(flatten_region(surface, std::move(faces)));
  result.seconds = fabcore::seconds_since(start);
  return result;
}

}  // namespace devfab
