// Measures of a HalfedgeMesh: bounding box, area, signed volume, and the topological
// invariants (Euler characteristic, boundary loops, components, genus).
#include "fabcore/error.h"
#include "fabcore/halfedge_mesh.h"

#include <Eigen/Geometry>
#include <numeric>
#include <string>
#include <utility>

namespace fabcore {

namespace {

// Union-find over vertices with path halving; the root of a set is its lowest vertex,
// which makes the component numbering follow the vertex order.
Index find_root(std::vector<Index>& parent, Index x) {
  while (parent[x] != x) {
    parent[x] = parent[parent[x]];
    x = parent[x];
  }
  return x;
}

std::vector<Index> component_roots(const HalfedgeMesh& mesh) {
  std::vector<Index> parent(mesh.num_vertices());
  std::iota(parent.begin(), parent.end(), Index{0});
  for (Index e = 0; e < mesh.num_edges(); ++e) {
    const Index h = mesh.edge_halfedge(e);
    Index a = find_root(parent, mesh.from_vertex(h));
    Index b = find_root(parent, mesh.to_vertex(h));
    if (a == b) continue;
    if (a < b) std::swap(a, b);
    parent[a] = b;
  }
  for (Index v = 0; v < mesh.num_vertices(); ++v) parent[v] = find_root(parent, v);
  return parent;
}

}  // namespace

BoundingBox bounding_box(const std::vector<Eigen::Vector3d>& points) {
  if (points.empty()) throw InputError("bounding_box: no points (the mesh or point set is empty)");
  BoundingBox box{points.front(), points.front()};
  for (const Eigen::Vector3d& p : points) {
    box.min = box.min.cwiseMin(p);
    box.max = box.max.cwiseMax(p);
  }
  return box;
}

// The half-sums are halved (and the volume's sixth taken) once at the end, so a mesh with
// integer coordinates gets its exact value.
namespace {

// Calls visit(origin, a, b) for each triangle of every face fanned from its first vertex.
template <typename Visit>
void for_each_fan_triangle(const HalfedgeMesh& mesh, Visit&& visit) {
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    const Index first = mesh.face_halfedge(f);
    const Eigen::Vector3d& origin = mesh.position(mesh.from_vertex(first));
    for (Index h = mesh.next(first); mesh.to_vertex(h) != mesh.from_vertex(first); h = mesh.next(h))
      visit(origin, mesh.position(mesh.from_vertex(h)), mesh.position(mesh.to_vertex(h)));
  }
}

}  // namespace

double surface_area(const HalfedgeMesh& mesh) {
  double twice_area = 0.0;
  for_each_fan_triangle(mesh, [&](const Eigen::Vector3d& origin, const Eigen::Vector3d& a,
                                  const Eigen::Vector3d& b) {
    twice_area += (a - origin).cross(b - origin).norm();
  });
  return 0.5 * twice_area;
}

double signed_volume(const HalfedgeMesh& mesh) {
  double six_volume = 0.0;
  for_each_fan_triangle(mesh, [&](const Eigen::Vector3d& origin, const Eigen::Vector3d& a,
                                  const Eigen::Vector3d& b) { six_volume += origin.dot(a.cross(b)); });
  return six_volume / 6.0;
}

long euler_characteristic(const HalfedgeMesh& mesh) {
  long vertices = 0;
  for (Index v = 0; v < mesh.num_vertices(); ++v)
    if (!mesh.is_isolated(v)) ++vertices;
  return vertices - static_cast<long>(mesh.num_edges()) + static_cast<long>(mesh.num_faces());
}

std::size_t boundary_loop_count(const HalfedgeMesh& mesh) {
  std::vector<char> visited(mesh.num_halfedges(), 0);
  std::size_t loops = 0;
  for (Index start = 0; start < mesh.num_halfedges(); ++start) {
    if (visited[start] || !mesh.is_boundary_halfedge(start)) continue;
    ++loops;
    // Bounded walk: a loop has at most num_halfedges() half-edges.
    Index h = start;
    for (std::size_t step = 0; step < mesh.num_halfedges() && !visited[h]; ++step) {
      visited[h] = 1;
      h = mesh.next(h);
    }
  }
  return loops;
}

std::size_t connected_components(const HalfedgeMesh& mesh, std::vector<Index>* vertex_component) {
  const std::vector<Index> roots = component_roots(mesh);
  std::vector<Index> component(mesh.num_vertices(), invalid_index);
  Index count = 0;
  for (Index v = 0; v < mesh.num_vertices(); ++v) {
    // Roots are the lowest vertex of their set, so they are numbered before their members.
    if (roots[v] == v) component[v] = count++;
    component[v] = component[roots[v]];
  }
  if (vertex_component != nullptr) *vertex_component = std::move(component);
  return count;
}

long genus(const HalfedgeMesh& mesh) {
  if (mesh.num_faces() == 0) throw InputError("genus: the mesh has no faces");
  const std::vector<Index> roots = component_roots(mesh);
  std::size_t components = 0;
  for (Index v = 0; v < mesh.num_vertices(); ++v)
    if (roots[v] == v && !mesh.is_isolated(v)) ++components;
  if (components != 1)
    throw InputError("genus: the mesh has " + std::to_string(components) +
                     " connected components; take the genus of each component separately");
  const long twice_genus =
      2 - euler_characteristic(mesh) - static_cast<long>(boundary_loop_count(mesh));
  return twice_genus / 2;
}

}  // namespace fabcore
