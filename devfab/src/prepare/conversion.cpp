// Conversions of the triangle surface to and from core's mesh types (see prepare.h).
#include "devfab/prepare.h"

#include "fabcore/error.h"

#include <string>

namespace devfab {

fabcore::MeshData to_mesh_data(const TriangleSurface& surface) {
  fabcore::MeshData data;
  data.positions = surface.positions;
  for (const auto& t : surface.triangles) data.add_face({t[0], t[1], t[2]});
  return data;
}

TriangleSurface to_triangle_surface(const fabcore::HalfedgeMesh& mesh) {
  const std::size_t vertex_count = mesh.num_vertices();
  const std::size_t face_count = mesh.num_faces();
  for (Index f = 0; f < face_count; ++f)
    if (mesh.face_degree(f) != 3)
      throw fabcore::InputError("face " + std::to_string(f) + " (counted from 0) has " +
                                std::to_string(mesh.face_degree(f)) +
                                " vertices: a TriangleSurface holds triangles only; triangulate the mesh or "
                                "pass its data through prepare_surface");
  // An isolated vertex has no fan, and the stages would read its empty one as a cone point.
  for (Index v = 0; v < vertex_count; ++v)
    if (mesh.is_isolated(v))
      throw fabcore::InputError("vertex " + std::to_string(v) +
                                " (counted from 0) is in no face: a TriangleSurface has no isolated vertices; "
                                "remove it or pass the mesh data through prepare_surface");

  TriangleSurface surface;
  surface.positions = mesh.positions();

  // An edge runs the way its face traverses it; a boundary edge the way its one face does.
  surface.edge_vertices.resize(mesh.num_edges());
  surface.edge_faces.resize(mesh.num_edges());
  for (Index e = 0; e < mesh.num_edges(); ++e) {
    Index h = mesh.edge_halfedge(e);
    if (mesh.is_boundary_halfedge(h)) h = mesh.opposite(h);
    surface.edge_vertices[e] = {mesh.from_vertex(h), mesh.to_vertex(h)};
    surface.edge_faces[e] = {mesh.face(h), mesh.face(mesh.opposite(h))};
  }

  surface.triangles.resize(face_count);
  surface.face_edges.resize(face_count);
  for (Index f = 0; f < face_count; ++f) {
    Index h = mesh.face_halfedge(f);
    for (int i = 0; i < 3; ++i) {
      surface.triangles[f][i] = mesh.from_vertex(h);
      surface.face_edges[f][i] = mesh.edge(h);
      h = mesh.next(h);
    }
  }

  // Fans counter-clockwise; a boundary fan starts on the outgoing half-edge with the
  // boundary on its right and ends on the boundary half-edge, so it is one open sweep.
  surface.ring_offsets.assign(vertex_count + 1, 0);
  surface.vertex_on_boundary.assign(vertex_count, 0);
  for (Index v = 0; v < vertex_count; ++v) {
    Index start = mesh.vertex_halfedge(v);
    if (mesh.is_boundary_halfedge(start)) {
      surface.vertex_on_boundary[v] = 1;
      start = mesh.rotate_ccw(start);
    }
    Index h = start;
    do {
      surface.ring_vertices.push_back(mesh.to_vertex(h));
      surface.ring_edges.push_back(mesh.edge(h));
      if (mesh.is_boundary_halfedge(h)) {
        surface.ring_faces.push_back(invalid_index);
        break;
      }
      surface.ring_faces.push_back(mesh.face(h));
      h = mesh.rotate_ccw(h);
    } while (h != start);
    surface.ring_offsets[v + 1] = static_cast<Index>(surface.ring_vertices.size());
  }
  return surface;
}

fabcore::HalfedgeMesh to_halfedge_mesh(const TriangleSurface& surface) {
  return fabcore::HalfedgeMesh::from_data(to_mesh_data(surface));
}

}  // namespace devfab
