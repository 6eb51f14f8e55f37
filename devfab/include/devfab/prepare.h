// Input preparation (thesis 4.2.1): turns a polygon soup read by fabcore into a clean,
// manifold, well-shaped triangle surface, repairing what can be repaired and refusing the
// rest with an InputError that names the defect. The result is plain index arrays with the
// connectivity the later stages need (edges, their faces, ordered vertex fans).
//
// TriangleSurface is the flat (index-array) view of a triangle fabcore::HalfedgeMesh, the
// one mesh type of the toolkit: to_triangle_surface and to_halfedge_mesh convert between
// them, so a mesh built or checked with core's tools passes through devfab's stages and
// back without a detour through polygon data.
#pragma once

#include "fabcore/halfedge_mesh.h"
#include "fabcore/mesh_data.h"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace devfab {

using fabcore::Index;
using fabcore::invalid_index;

// A manifold triangle surface (with or without boundary), compact indices, no garbage, no
// isolated vertices. The arrays spell out what a HalfedgeMesh navigates to, laid out for
// the stages' loops over edges and fans.
struct TriangleSurface {
  std::vector<Eigen::Vector3d> positions;
  std::vector<std::array<Index, 3>> triangles;  // counter-clockwise seen from outside

  // Edge e joins edge_vertices[e][0] -> [1]; edge_faces[e][0] is the face that traverses
  // it in that direction, edge_faces[e][1] the other one (invalid_index on the boundary).
  std::vector<std::array<Index, 2>> edge_vertices;
  std::vector<std::array<Index, 2>> edge_faces;
  // face_edges[f][i] is the edge from triangles[f][i] to triangles[f][(i + 1) % 3].
  std::vector<std::array<Index, 3>> face_edges;

  // Fan of vertex v, counter-clockwise: neighbours ring_vertices[k] for k in
  // [ring_offsets[v], ring_offsets[v + 1]); ring_edges[k] is the edge to that neighbour and
  // ring_faces[k] the face between neighbour k and neighbour k + 1 (cyclically). On a
  // boundary vertex the fan starts and ends on the boundary and its last face is invalid_index.
  std::vector<Index> ring_offsets;
  std::vector<Index> ring_vertices;
  std::vector<Index> ring_edges;
  std::vector<Index> ring_faces;
  std::vector<std::uint8_t> vertex_on_boundary;

  std::size_t num_vertices() const { return positions.size(); }
  std::size_t num_faces() const { return triangles.size(); }
  std::size_t num_edges() const { return edge_vertices.size(); }
  bool is_boundary_edge(Index e) const { return edge_faces[e][1] == invalid_index; }

  double mean_edge_length() const;
  double bounding_box_diagonal() const;
  Eigen::Vector3d face_normal(Index f) const;  // unit
  double face_area(Index f) const;
  Eigen::Vector3d face_centroid(Index f) const;
  long euler_characteristic() const;
};

// Triangles over positions, with no topology asked of them.
struct TriangleSoup {
  std::vector<Eigen::Vector3d> positions;
  std::vector<std::array<Index, 3>> triangles;
};

struct PrepareOptions {
  // A triangle is poor when its smallest angle is below poor_angle_degrees; the surface is
  // remeshed when more than poor_fraction of its triangles are poor, or any is a needle.
  double poor_angle_degrees = 15.0;
  double poor_fraction = 0.05;
  double needle_angle_degrees = 2.0;
  // Target edge length of the isotropic remeshing, as a fraction of the bounding-box diagonal.
  double target_edge_fraction = 0.01;
  // The error the later stages may make (emax, a fraction of the diagonal), 0 if none: the
  // remeshing's target edge is then at most this long, since a remeshing of edge L moves
  // the surface by about L^2 / (8 r) at curvature radius r, which stays below L / 8 where the
  // mesh resolves the curvature at all.
  double error_bound = 0.0;
  // Edges whose faces meet at a dihedral angle above this are sharp, and kept by the
  // remeshing where at least minimum_feature_edges of them join into a line (a noisy scan
  // has isolated sharp edges everywhere, which are no features).
  double sharp_angle_degrees = 60.0;
  std::size_t minimum_feature_edges = 4;
  // When more than this fraction of the edges of a mesh that is not coarse (at least
  // minimum_faces faces) is sharp, the surface is noisy (a scan), and its sharp edges are
  // not taken for features. A coarse mesh (a polyhedron) keeps them.
  double noisy_sharp_fraction = 0.05;
  // Surfaces with fewer faces are remeshed too: too coarse for curvature at any scale.
  std::size_t minimum_faces = 500;
  // Iterations of splits, collapses and flips without tangential relaxation; one more with
  // relaxation follows (CGAL 5.5's relaxation can crash on a raw mesh's needles and caps).
  int remesh_iterations = 3;
  bool allow_remesh = true;
  bool force_remesh = false;
  // Several connected components are processed together (each gets its own field); with
  // false they are refused with their count.
  bool allow_components = true;
  // Keep the repaired input (before any remeshing) in the report, for the final distances.
  bool keep_repaired = false;
};

struct PrepareReport {
  std::size_t input_vertices = 0;
  std::size_t input_faces = 0;
  std::size_t components = 0;
  std::size_t poor_triangles = 0;  // before remeshing
  bool remeshed = false;
  double target_edge_length = 0.0;  // when remeshed
  std::size_t sharp_edges = 0;      // detected and kept by the remeshing
  double mean_edge_fraction = 0.0;  // of the input, as a fraction of its diagonal
  // Largest distance between the prepared surface and the repaired input (both ways), 0
  // when it was not remeshed.
  double distance = 0.0;
  std::vector<std::string> repairs;  // one line per repair made
  // The input as repaired, before remeshing, when options.keep_repaired.
  TriangleSoup repaired;
  std::string summary() const;
};

// Builds the surface. `source` names the input (file name) in error messages. Throws
// fabcore::InputError for empty input, non-finite coordinates, non-manifold edges, faces
// that index missing vertices, or (if not allowed) several components; repairs duplicated
// and degenerate faces, non-manifold vertices, inconsistent orientation and poor triangles,
// listing each repair in the report.
TriangleSurface prepare_surface(const fabcore::MeshData& data, const std::string& source,
                                const PrepareOptions& options = {},
                                PrepareReport* report = nullptr);

// The surface of the given triangles (counter-clockwise from outside), with the edges and
// fans laid out as everywhere else: edges in the order faces first reach them, each running
// the way its first face traverses it. For meshes the toolkit builds itself (the refined
// layouts), whose triangles may be thin but must be manifold: throws fabcore::InputError
// naming the first edge with more than two faces or traversed twice the same way, the first
// vertex in no face or whose faces do not form one fan, or a corner index out of range.
TriangleSurface assemble_triangle_surface(std::vector<Eigen::Vector3d> positions,
                                          std::vector<std::array<Index, 3>> triangles);

// The part of the surface where coordinate `axis` (0 x, 1 y, 2 z) is at most `value`,
// clipped by CGAL's PMP::clip at that plane; the vertices the clip makes on the plane get
// exactly `value` for that coordinate (so the half mirrors onto itself there). Throws
// fabcore::InputError naming `source` when nothing or everything lies on the kept side.
TriangleSurface clip_surface(const TriangleSurface& surface, int axis, double value, const std::string& source);

// The surface's feature lines: interior edges whose faces meet at a dihedral angle above
// options.sharp_angle_degrees, in lines of at least options.minimum_feature_edges edges
// (joined at their vertices), as chains of vertices from junction to junction (vertices
// where other than two feature edges meet, or the boundary); a closed chain repeats its
// first vertex at the end. Chains are in the order of their first edge. (Whether the
// creases of a prepared surface are features is the preparation's call: see
// PrepareReport::sharp_edges.)
std::vector<std::vector<Index>> feature_lines(const TriangleSurface& surface, const PrepareOptions& options = {});

// Back to plain mesh data (for writing).
fabcore::MeshData to_mesh_data(const TriangleSurface& surface);

// The flat view of a triangle half-edge mesh, as it is: no repair, no remeshing (for
// polygon data that still needs them, prepare_surface). Vertices, faces and their corner
// order are kept; edge e is the mesh's edge e. Throws fabcore::InputError naming the first
// face that is not a triangle, or the first vertex in no face.
TriangleSurface to_triangle_surface(const fabcore::HalfedgeMesh& mesh);

// The half-edge mesh of the surface, with the same vertices and faces in the same order
// (face f leaves triangles[f][0]). Throws fabcore::InputError where HalfedgeMesh refuses the
// triangles, e.g. a face of (near) zero area, which preparation does not remove unless it is
// exactly degenerate.
fabcore::HalfedgeMesh to_halfedge_mesh(const TriangleSurface& surface);

}  // namespace devfab
