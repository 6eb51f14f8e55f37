// HalfedgeMesh: a compact index-based half-edge mesh of an oriented 2-manifold (with or
// without boundary), polygons allowed. Half-edges come in pairs: the opposite of h is h ^ 1.
// Connectivity is in parallel arrays of 32-bit indices; per-element attributes are parallel
// arrays the caller keeps (sized num_vertices(), num_faces(), ...).
#pragma once

#include "fabcore/mesh_data.h"

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace fabcore {

class HalfedgeMesh {
public:
  HalfedgeMesh() = default;

  // Builds the connectivity. Throws InputError (with the validation summary) if the
  // polygons are not an oriented manifold: see validate_mesh() for the full report.
  // Edge e joins its lower-index vertex to its higher one: to_vertex(2e) is the higher.
  // face_halfedge(f) leaves the first vertex of polygon f, so to_data() gives the input back.
  static HalfedgeMesh from_data(const MeshData& data);
  // Back to plain data (positions and polygons).
  MeshData to_data() const;

  std::size_t num_vertices() const { return positions_.size(); }
  std::size_t num_halfedges() const { return halfedge_to_vertex_.size(); }
  std::size_t num_edges() const { return halfedge_to_vertex_.size() / 2; }
  std::size_t num_faces() const { return face_halfedge_.size(); }

  // Half-edge navigation.
  Index to_vertex(Index h) const { return halfedge_to_vertex_[h]; }
  Index from_vertex(Index h) const { return halfedge_to_vertex_[h ^ 1u]; }
  Index opposite(Index h) const { return h ^ 1u; }
  Index next(Index h) const { return halfedge_next_[h]; }
  Index prev(Index h) const { return halfedge_prev_[h]; }
  Index face(Index h) const { return halfedge_face_[h]; }  // invalid_index on the boundary
  Index edge(Index h) const { return h >> 1; }
  Index edge_halfedge(Index e) const { return e << 1; }
  bool is_boundary_halfedge(Index h) const { return halfedge_face_[h] == invalid_index; }
  bool is_boundary_edge(Index e) const {
    return is_boundary_halfedge(2 * e) || is_boundary_halfedge(2 * e + 1);
  }

  // An outgoing half-edge of v; a boundary one when v is on the boundary
  // (invalid_index for an isolated vertex).
  Index vertex_halfedge(Index v) const { return vertex_halfedge_[v]; }
  bool is_boundary_vertex(Index v) const;
  bool is_isolated(Index v) const { return vertex_halfedge_[v] == invalid_index; }
  Index face_halfedge(Index f) const { return face_halfedge_[f]; }

  std::size_t face_degree(Index f) const;
  std::size_t vertex_valence(Index v) const;
  std::vector<Index> face_vertices(Index f) const;
  // One-ring, counter-clockwise seen from the side the face normals point to. On a
  // boundary vertex the first and the last neighbours are its two boundary neighbours.
  std::vector<Index> vertex_neighbours(Index v) const;
  // The next outgoing half-edge of from_vertex(h), counter-clockwise.
  Index rotate_ccw(Index h) const { return opposite(prev(h)); }

  const std::vector<Eigen::Vector3d>& positions() const { return positions_; }
  std::vector<Eigen::Vector3d>& positions() { return positions_; }
  const Eigen::Vector3d& position(Index v) const { return positions_[v]; }

private:
  std::vector<Eigen::Vector3d> positions_;
  std::vector<Index> vertex_halfedge_;
  std::vector<Index> halfedge_to_vertex_;
  std::vector<Index> halfedge_next_;
  std::vector<Index> halfedge_prev_;
  std::vector<Index> halfedge_face_;
  std::vector<Index> face_halfedge_;
};

// What is wrong with a polygon soup, defect by defect (a report, not an abort). Offenders
// are listed in increasing order; edges as (lower vertex, higher vertex). Each defect is
// reported at its cause: faces that index a missing vertex, repeat a vertex or repeat an
// earlier face are left out of the edge and vertex checks, so a duplicated face shows as a
// duplicate only, not also as non-manifold edges.
struct MeshReport {
  std::vector<Index> non_finite_vertices;
  std::vector<Index> out_of_range_faces;       // faces that index a missing vertex
  std::vector<Index> degenerate_faces;         // repeated vertex or (near) zero area
  std::vector<Index> duplicate_faces;          // same vertex set as an earlier face
  std::vector<std::pair<Index, Index>> non_manifold_edges;  // edges in > 2 faces
  // Vertices whose faces fall into several fans that share no edge (e.g. the tip where two
  // cones touch); a vertex on a non-manifold edge is listed with the edge, not here.
  std::vector<Index> non_manifold_vertices;
  std::vector<std::pair<Index, Index>> inconsistent_edges;  // two faces traverse it the same way
  std::vector<Index> isolated_vertices;        // in no face
  // Connected chains of boundary edges (edges in one face); on a manifold, the boundary loops.
  std::size_t boundary_loops = 0;

  // True when HalfedgeMesh::from_data can take the mesh (isolated vertices and boundary
  // loops are allowed).
  bool is_valid_manifold() const;
  // One line per kind of defect with its count and the first few offenders.
  std::string summary() const;
};

// A face is degenerate when it repeats a vertex, has fewer than 3, or when the norm of its
// vector area is at most relative_area_tolerance times the sum of its squared edge lengths.
inline constexpr double default_relative_area_tolerance = 1e-12;
// Never throws on bad indices or offsets (they are reported); throws InputError only for a
// mesh too large for 32-bit indices.
MeshReport validate_mesh(const MeshData& data);
MeshReport validate_mesh(const MeshData& data, double relative_area_tolerance);

// Measures.
struct BoundingBox {
  Eigen::Vector3d min, max;
  Eigen::Vector3d extent() const { return max - min; }
  double diagonal() const { return (max - min).norm(); }
};
BoundingBox bounding_box(const std::vector<Eigen::Vector3d>& points);  // InputError if empty
double surface_area(const HalfedgeMesh& mesh);    // polygons fanned from their first vertex
// Divergence theorem over the fanned polygons; positive for outward normals. Meaningful
// for closed meshes only (otherwise it depends on the origin).
double signed_volume(const HalfedgeMesh& mesh);
long euler_characteristic(const HalfedgeMesh& mesh);  // V - E + F (isolated vertices excluded)
std::size_t boundary_loop_count(const HalfedgeMesh& mesh);
// Component id per vertex (isolated vertices get their own); returns the component count.
std::size_t connected_components(const HalfedgeMesh& mesh, std::vector<Index>* vertex_component = nullptr);
// Genus of a mesh with one component: (2 - chi - boundary loops) / 2. Isolated vertices
// are ignored; InputError for a mesh without faces or with several components.
long genus(const HalfedgeMesh& mesh);

}  // namespace fabcore
