// Paths embedded in the surface (thesis 4.2.2 and 4.2.4, figure 4.6 a): curves given as
// points on the surface (a face and barycentric weights) refine the triangle surface so that
// every curve runs along edges of the refined one. Where curves meet (at a vertex, on an
// edge, or inside a face, as two diamond steps of the field graph do), the meeting point is
// one vertex of the refined surface, in every curve through it: a network node. Nodes are
// crossings and curve ends (a path ending on the boundary); the pieces of curves between
// nodes are the network's arcs, the sides of the patches.
//
// The refinement is exact on the input: every refined vertex lies on an input face and
// every refined face inside one (a constrained Delaunay triangulation of each face that a
// curve touches, CGAL Constrained_triangulation_plus_2 with exact constructions, so that
// curves crossing inside a face meet at one computed point). Points within `snap` (in
// barycentric weight) of an edge or a vertex are moved onto it first, which keeps the
// refined triangles away from slivers.
//
// Smoothing (thesis 4.2.4, "path smoothing") works on the embedded network: the raw
// curves are embedded, split at their nodes, and each arc is smoothed with its two nodes
// fixed, on the input surface, then the smoothed arcs are embedded again. The smoothing is
// a λ|μ (Taubin 1995) pair of Laplacian steps per iteration with arc-length weights: the
// weights keep every point at its relative arc length (no sliding along the curve), and
// the pair with μ = -λ cancels the first-order shrinking that would make a curve of
// geodesic curvature (a ring of a cone) creep towards its short side.
#pragma once

#include "devfab/paths.h"
#include "devfab/prepare.h"

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace devfab {

// A point on a triangle surface: a face and the barycentric weights of its three corners
// (in the order of triangles[face]), non-negative and summing to one.
struct SurfacePoint {
  Index face = invalid_index;
  Eigen::Vector3d weights = Eigen::Vector3d(1.0, 0.0, 0.0);
};

Eigen::Vector3d point_position(const TriangleSurface& surface, const SurfacePoint& point);
// The vertex as a point of one of its faces.
SurfacePoint vertex_point(const TriangleSurface& surface, Index vertex);
// The point at parameter t of edge e, from edge_vertices[e][0] (t = 0) to [1] (t = 1).
SurfacePoint edge_point(const TriangleSurface& surface, Index edge, double t);
// The point of face `face` closest to `position` (its weights clamped to the triangle).
SurfacePoint face_point(const TriangleSurface& surface, Index face, const Eigen::Vector3d& position);

// The points of a traced path as surface points: its vertices and where its diamond steps
// cross an edge (path_points in space). A loop's first point is not repeated.
std::vector<SurfacePoint> path_surface_points(const TriangleSurface& surface, const TracedPath& path);

// A curve on the surface: consecutive points are joined by the shortest way on the surface
// between them (straight inside a face; consecutive points more than a face apart are
// joined through the points in between, found by projection).
struct SurfaceCurve {
  std::vector<SurfacePoint> points;
  bool closed = false;  // the last point joins the first
  Index path = 0;       // the id the curve's edges carry
};

struct EmbeddingOptions {
  // A point whose weight of a corner is below `snap` moves onto the edge opposite it (onto a
  // vertex when two are); edge points closer than `snap` (of the edge) merge.
  double snap = 0.08;
};

struct EmbeddedArc {
  Index path = 0;
  // Refined vertices from node to node; a closed arc (a closed curve without node) repeats
  // its first vertex at the end.
  std::vector<Index> vertices;
  bool closed = false;
  Index curve = 0;  // the input curve it belongs to
};

struct Embedding {
  TriangleSurface surface;                 // the refined surface
  std::vector<SurfacePoint> vertex_origin;  // where each refined vertex lies on the input surface
  std::vector<Index> face_origin;          // the input face each refined face lies in
  std::vector<Index> edge_path;            // path id of each refined edge, invalid_index if none
  std::vector<std::uint8_t> vertex_is_node;
  std::vector<Index> nodes;                // the nodes, in increasing vertex order
  std::vector<EmbeddedArc> arcs;           // curve by curve, along each curve
  // Each input curve as its chain of refined vertices (a closed one repeats its first).
  std::vector<std::vector<Index>> curve_vertices;
};

// Refines `surface` along the curves. The first input vertices keep their indices in the
// refined surface. Throws fabcore::InputError for a curve point off the surface (a face out
// of range, weights that are not finite) and fabcore::NumericalError naming the curve when
// consecutive points cannot be joined on the surface.
Embedding embed_curves(const TriangleSurface& surface, const std::vector<SurfaceCurve>& curves,
                       const EmbeddingOptions& options = {});

struct NetworkSmoothingOptions {
  int iterations = 10;  // λ|μ pairs
  double step = 0.5;    // λ; μ = -λ
};

// The arcs of `raw` smoothed on `surface` (the surface `raw` refines) with their nodes
// fixed: one open curve per arc from node to node, a closed curve per closed arc, carrying
// the arc's path id. Arcs with active[a] == 0 are left out (all are kept when `active` is
// empty). Entry order follows raw.arcs; runs in parallel, the result does not depend on the
// thread count.
std::vector<SurfaceCurve> smooth_network(const TriangleSurface& surface, const Embedding& raw,
                                         const std::vector<std::uint8_t>& active = {},
                                         const NetworkSmoothingOptions& options = {});

// The same smoothing for one curve on `surface`; an open curve keeps its two ends.
std::vector<SurfacePoint> smooth_surface_curve(const TriangleSurface& surface, const std::vector<SurfacePoint>& points,
                                               bool closed, const NetworkSmoothingOptions& options = {});

// Traced paths (of the field graph on `surface`) as curves carrying their index as path id.
std::vector<SurfaceCurve> path_curves(const TriangleSurface& surface, const std::vector<TracedPath>& paths);

}  // namespace devfab
