// The paths stage (thesis 4.2.4): field-aligned paths traced on the surface, kept when
// they do not cross an earlier one tangentially, then smoothed on it.
//
// Tracing (after Nuvoli et al. 2019 and Pietroni et al. 2021): a directed graph with four
// nodes per vertex (node 4 v + d follows the d-th quarter turn of the vertex cross), arcs to
// the one-ring neighbours and to the far corners of the diamonds around the vertex (two faces
// sharing an opposite edge) that lie ahead in that direction, and costs that grow with the
// deviation from the field. Loops and border-to-border paths are shortest paths, searched by
// A*; a loop's lower bound of the way back comes from landmark distances (Goldberg and
// Harrelson 2005, "ALT") besides the straight line. Two paths cross tangentially when they
// share an edge or meet at a vertex in non-orthogonal directions.
//
// Smoothing: traced paths run along mesh edges and zig-zag; a few steps of extrinsic
// Laplacian smoothing, each followed by re-projection onto the surface (closest point through
// a CGAL AABB tree for the start, then over the faces around each point's last one),
// straighten them while keeping them on it.
#pragma once

#include "devfab/field.h"
#include "devfab/prepare.h"

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

namespace devfab {

// A path as points in space; a loop repeats its first point at the end.
using Polyline = std::vector<Eigen::Vector3d>;

struct GraphOptions {
  // An arc is made when the edge lies within this angle of the node's direction.
  double maximum_angle_degrees = 50.0;
  // Arc cost = length * (1 + deviation_penalty * (angle / maximum angle)^2).
  double deviation_penalty = 4.0;
  // Vertices whose four nodes serve as landmarks: the graph distances to and from them
  // bound the rest of a loop's way from below, which keeps its search near the loop.
  // 0 leaves the straight-line bound alone. At most 16.
  std::size_t landmarks = 3;
};

struct TracedPath {
  std::vector<Index> nodes;  // node 4 v + d; a loop repeats its first node at the end
  bool loop = false;
  double cost = 0.0;
  // Angle between each step and the field direction it follows (radians): the mean over
  // the steps, weighted by their length, and the largest.
  double mean_deviation = 0.0;
  double max_deviation = 0.0;
  double length = 0.0;  // in space, along the steps
  Index vertex(std::size_t i) const { return nodes[i] / 4; }
};

class FieldGraph {
public:
  FieldGraph(const TriangleSurface& surface, const CrossField& field, const GraphOptions& options = {});

  std::size_t num_nodes() const { return direction_.size(); }
  const Eigen::Vector3d& direction(Index node) const { return direction_[node]; }
  // Arcs leaving `node`: targets and costs in [arc_offsets[node], arc_offsets[node + 1]).
  const std::vector<Index>& arc_offsets() const { return arc_offsets_; }
  const std::vector<Index>& arc_targets() const { return arc_targets_; }
  const std::vector<double>& arc_costs() const { return arc_costs_; }
  // Angle between each arc's step and its node's direction (radians), and its length.
  const std::vector<float>& arc_angles() const { return arc_angles_; }
  const std::vector<float>& arc_lengths() const { return arc_lengths_; }
  // Boundary nodes whose direction points into the surface / out of it.
  bool enters(Index node) const { return role_[node] == 1; }
  bool exits(Index node) const { return role_[node] == 2; }
  const TriangleSurface& surface() const { return *surface_; }
  // Straight-line distance from vertex v to the nearest boundary vertex (0 without boundary).
  double boundary_distance(Index v) const { return boundary_distance_[v]; }
  // Landmark nodes and, for node x and landmark l, the graph distances from l to x and
  // from x to l (rounded to float; infinity where there is no path).
  std::size_t num_landmarks() const { return landmark_nodes_.size(); }
  float distance_from_landmark(std::size_t l, Index x) const { return landmark_table_[(x * num_landmarks() + l) * 2]; }
  float distance_to_landmark(std::size_t l, Index x) const { return landmark_table_[(x * num_landmarks() + l) * 2 + 1]; }
  // The table itself: node x's row of 2 num_landmarks() floats starts at x * 2 num_landmarks().
  const float& distance_row(std::size_t offset) const { return landmark_table_[offset]; }

private:
  void compute_landmarks(std::size_t count);
  const TriangleSurface* surface_;
  std::vector<Eigen::Vector3d> direction_;
  std::vector<Index> arc_offsets_;
  std::vector<Index> arc_targets_;
  std::vector<double> arc_costs_;
  std::vector<float> arc_angles_, arc_lengths_;
  std::vector<std::uint8_t> role_;
  std::vector<double> boundary_distance_;
  std::vector<Index> landmark_nodes_;
  std::vector<float> landmark_table_;  // node-major: per node, per landmark (from, to)
};

// Reusable search buffers (one per thread): a node's label counts only when its stamp is
// the current search's, so a new search clears nothing, and the heap keeps its capacity.
// A node's distance, parent and stamp sit together, one cache line per visit.
class TraceWorkspace {
public:
  explicit TraceWorkspace(std::size_t nodes = 0);
  void reset(std::size_t nodes);

private:
  friend struct TraceAccess;
  struct Label {
    double distance;
    double priority;  // distance + lower bound of the rest, as last pushed
    Index parent;
    Index stamp;
  };
  struct Entry {
    double priority;
    Index node;
  };
  std::vector<Label> labels_;
  std::vector<Entry> heap_;
  Index current_ = 0;
};

// Shortest path from `source` back to itself. Empty nodes when there is none within
// `maximum_cost` (0: no limit). Nodes with blocked[node] != 0 are not entered (when
// `blocked` is given): blocking the nodes of paths already laid out, in their directions,
// traces a path that crosses them only orthogonally.
TracedPath trace_loop(const FieldGraph& graph, Index source, TraceWorkspace& workspace, double maximum_cost = 0.0,
                      const std::vector<std::uint8_t>* blocked = nullptr);
// Shortest path from an entering boundary node to any exiting boundary node of another vertex.
TracedPath trace_border_path(const FieldGraph& graph, Index source, TraceWorkspace& workspace,
                             double maximum_cost = 0.0, const std::vector<std::uint8_t>* blocked = nullptr);

// `count` candidate paths from sources spread over the surface by farthest-point sampling
// (each source the vertex farthest in space from those chosen before it, starting from the
// one farthest from the centre of the bounding box): loops from interior vertices in both
// directions and border paths from entering boundary nodes, in proportion to their numbers.
// Runs in parallel; the result does not depend on the thread count.
std::vector<TracedPath> trace_candidates(const FieldGraph& graph, std::size_t count, double maximum_cost = 0.0);

// `count` of the given vertices by farthest-point sampling (see trace_candidates), in the
// order they are chosen.
std::vector<Index> farthest_point_sample(const TriangleSurface& surface, const std::vector<Index>& vertices,
                                         std::size_t count);

// True when the two paths share an edge, or meet at a vertex in directions that are not
// orthogonal (the same direction parity), which a patch layout cannot take.
bool cross_tangentially(const TracedPath& a, const TracedPath& b);
// True when the path passes a vertex twice (a loop's return to its start aside): a loop that
// touches itself makes a patch that touches itself.
bool touches_itself(const TracedPath& path);

struct CandidateFilter {
  // Paths that stray from the field more than this on average, or in one step, follow no
  // curvature direction (they run through singular regions).
  double max_mean_deviation_degrees = 20.0;
  double max_deviation_degrees = 45.0;
  // Shorter paths (in mean edge lengths of the surface) make slivers, not patches.
  double min_length_edges = 6.0;
};

// The candidates that pass the filter and do not touch themselves, in their order.
std::vector<TracedPath> filter_candidates(const FieldGraph& graph, std::vector<TracedPath> paths,
                                          const CandidateFilter& filter = {});

// Greedy selection in order: keeps each path that does not cross a kept one tangentially.
std::vector<TracedPath> select_compatible_paths(std::vector<TracedPath> paths);

// Points of the path on the surface: its vertices, and where a diamond step crosses the
// edge between them.
std::vector<Eigen::Vector3d> path_points(const TriangleSurface& surface, const TracedPath& path);

// Closest points on a triangle surface. Queries are const and may run in parallel.
class SurfaceProjector {
public:
  explicit SurfaceProjector(const TriangleSurface& surface);
  ~SurfaceProjector();
  SurfaceProjector(SurfaceProjector&&) noexcept;
  SurfaceProjector& operator=(SurfaceProjector&&) noexcept;

  Eigen::Vector3d closest_point(const Eigen::Vector3d& point) const;
  double distance(const Eigen::Vector3d& point) const;
  // The closest point and the face it lies on.
  std::pair<Eigen::Vector3d, Index> closest_point_and_face(const Eigen::Vector3d& point) const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The closest point to `point` among the faces connected to `face` (a face that
// `on_surface` lies on) within the distance from `point` to `on_surface`, where the closest
// point of the whole surface lies unless another sheet of it comes that near; `face`
// becomes the face of the answer. Costs a few triangles for a point that moved a little
// from `on_surface`, instead of a tree search.
Eigen::Vector3d closest_point_near(const TriangleSurface& surface, const Eigen::Vector3d& point,
                                   const Eigen::Vector3d& on_surface, Index& face);

struct SmoothingOptions {
  int iterations = 10;
  double step = 0.5;  // fraction of the move to the neighbours' midpoint per iteration
};

// The smoothed polyline (a loop repeats its first point at the end). The ends of an open
// path stay where they are, on the boundary.
Polyline smooth_path(const TriangleSurface& surface, const SurfaceProjector& projector, const TracedPath& path,
                     const SmoothingOptions& options = {});
// smooth_path of each path, in parallel; entry i belongs to paths[i] whatever the thread
// count.
std::vector<Polyline> smooth_paths(const TriangleSurface& surface, const SurfaceProjector& projector,
                                   const std::vector<TracedPath>& paths, const SmoothingOptions& options = {});

}  // namespace devfab
