// Field graph, A* tracing and the tangential-crossing test (see paths.h).
#include "devfab/paths.h"

#include "fabcore/error.h"
#include "fabcore/kd_tree.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>
#include <unordered_set>

namespace devfab {

constexpr double pi = 3.14159265358979323846;

struct TraceAccess {
  using Entry = TraceWorkspace::Entry;
  using Label = TraceWorkspace::Label;
  static std::vector<Entry>& heap(TraceWorkspace& w) { return w.heap_; }
  static void start(TraceWorkspace& w, std::size_t nodes) {
    if (w.labels_.size() != nodes) w.reset(nodes);
    ++w.current_;
    if (w.current_ == invalid_index) {
      for (Label& label : w.labels_) label.stamp = 0;
      w.current_ = 1;
    }
    w.heap_.clear();
  }
  static double distance(const TraceWorkspace& w, Index node) {
    const Label& label = w.labels_[node];
    return label.stamp == w.current_ ? label.distance : std::numeric_limits<double>::infinity();
  }
  static const Label& label(const TraceWorkspace& w, Index node) { return w.labels_[node]; }
  static void set(TraceWorkspace& w, Index node, double distance, double priority, Index parent) {
    w.labels_[node] = {distance, priority, parent, w.current_};
  }
  static Index parent(const TraceWorkspace& w, Index node) { return w.labels_[node].parent; }
};

namespace {

// The vertex of the face across edge (w, x) from face f, or invalid_index on the boundary.
Index diamond_corner(const TriangleSurface& surface, Index f, Index w, Index x) {
  for (int i = 0; i < 3; ++i) {
    const Index e = surface.face_edges[f][i];
    const auto& ends = surface.edge_vertices[e];
    if (!((ends[0] == w && ends[1] == x) || (ends[0] == x && ends[1] == w))) continue;
    const Index g = surface.edge_faces[e][0] == f ? surface.edge_faces[e][1] : surface.edge_faces[e][0];
    if (g == invalid_index) return invalid_index;
    for (Index corner : surface.triangles[g])
      if (corner != w && corner != x) return corner;
  }
  return invalid_index;
}

// The edge of the diamond that a step between non-adjacent v and y crosses: the edge (w, x)
// opposite v in a face around v whose neighbour across it has y as third corner (the way
// the diamond arcs are made). Common neighbours of v and y alone can name a pair that is no
// edge, where a vertex has few neighbours. w and x come in the order of v's fan. Returns
// false when v and y are adjacent or no diamond joins them.
bool diamond_edge(const TriangleSurface& surface, Index v, Index y, Index& w, Index& x) {
  const Index begin = surface.ring_offsets[v], end = surface.ring_offsets[v + 1];
  for (Index k = begin; k < end; ++k)
    if (surface.ring_vertices[k] == y) return false;
  for (Index k = begin; k < end; ++k) {
    const Index f = surface.ring_faces[k];
    if (f == invalid_index) continue;
    const Index next = k + 1 < end ? k + 1 : begin;
    if (diamond_corner(surface, f, surface.ring_vertices[k], surface.ring_vertices[next]) != y) continue;
    w = surface.ring_vertices[std::min(k, next)];
    x = surface.ring_vertices[std::max(k, next)];
    return true;
  }
  return false;
}

}  // namespace

namespace {

// Plain Dijkstra over all nodes from `source`, along the arcs or (reverse) against them.
std::vector<double> all_distances(std::size_t nodes, const std::vector<Index>& offsets, const std::vector<Index>& targets,
                                  const std::vector<double>& costs, Index source) {
  std::vector<double> distance(nodes, std::numeric_limits<double>::infinity());
  using Item = std::pair<double, Index>;
  std::vector<Item> heap;
  distance[source] = 0.0;
  heap.emplace_back(0.0, source);
  const auto later = [](const Item& a, const Item& b) { return a > b; };
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), later);
    const Item item = heap.back();
    heap.pop_back();
    if (item.first > distance[item.second]) continue;
    for (Index a = offsets[item.second]; a < offsets[item.second + 1]; ++a) {
      const double candidate = item.first + costs[a];
      if (candidate < distance[targets[a]]) {
        distance[targets[a]] = candidate;
        heap.emplace_back(candidate, targets[a]);
        std::push_heap(heap.begin(), heap.end(), later);
      }
    }
  }
  return distance;
}

}  // namespace

// Landmarks: the four nodes of each of `count` vertices spread by farthest-point sampling
// (in space), and the distances from and to each, one search per landmark and direction.
void FieldGraph::compute_landmarks(std::size_t count) {
  FieldGraph& graph = *this;
  const TriangleSurface& surface = *graph.surface_;
  const std::size_t vertex_count = surface.num_vertices();
  graph.landmark_nodes_.clear();
  graph.landmark_table_.clear();
  if (count == 0 || vertex_count == 0) return;
  std::vector<Index> chosen;
  std::vector<double> nearest(vertex_count, std::numeric_limits<double>::infinity());
  Index next = 0;
  {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (const auto& p : surface.positions) centre += p;
    centre /= static_cast<double>(vertex_count);
    double farthest = -1.0;
    for (Index v = 0; v < vertex_count; ++v) {
      const double d = (surface.positions[v] - centre).squaredNorm();
      if (d > farthest) farthest = d, next = v;
    }
  }
  while (chosen.size() < std::min(count, vertex_count)) {
    chosen.push_back(next);
    double farthest = -1.0;
    for (Index v = 0; v < vertex_count; ++v) {
      nearest[v] = std::min(nearest[v], (surface.positions[v] - surface.positions[chosen.back()]).squaredNorm());
      if (nearest[v] > farthest) farthest = nearest[v], next = v;
    }
    if (!(farthest > 0.0)) break;
  }
  for (Index v : chosen)
    for (Index d = 0; d < 4; ++d) graph.landmark_nodes_.push_back(4 * v + d);

  const std::size_t nodes = graph.num_nodes();
  const std::size_t landmarks = graph.landmark_nodes_.size();
  // The arcs reversed, for the distances to a landmark.
  std::vector<Index> reverse_offsets(nodes + 1, 0), reverse_targets(graph.arc_targets_.size());
  std::vector<double> reverse_costs(graph.arc_targets_.size());
  for (Index t : graph.arc_targets_) ++reverse_offsets[t + 1];
  for (std::size_t x = 0; x < nodes; ++x) reverse_offsets[x + 1] += reverse_offsets[x];
  {
    std::vector<Index> fill(reverse_offsets.begin(), reverse_offsets.end() - 1);
    for (Index x = 0; x < nodes; ++x)
      for (Index a = graph.arc_offsets_[x]; a < graph.arc_offsets_[x + 1]; ++a) {
        const Index k = fill[graph.arc_targets_[a]]++;
        reverse_targets[k] = x;
        reverse_costs[k] = graph.arc_costs_[a];
      }
  }
  // One column per landmark and direction, then gathered node by node.
  std::vector<std::vector<float>> columns(2 * landmarks);
#pragma omp parallel for schedule(dynamic, 1)
  for (long job = 0; job < static_cast<long>(2 * landmarks); ++job) {
    const std::size_t l = static_cast<std::size_t>(job) / 2;
    const std::vector<double> distance =
        job % 2 == 0
            ? all_distances(nodes, graph.arc_offsets_, graph.arc_targets_, graph.arc_costs_, graph.landmark_nodes_[l])
            : all_distances(nodes, reverse_offsets, reverse_targets, reverse_costs, graph.landmark_nodes_[l]);
    columns[job].assign(distance.begin(), distance.end());
  }
  graph.landmark_table_.resize(nodes * landmarks * 2);
#pragma omp parallel for schedule(static)
  for (long x = 0; x < static_cast<long>(nodes); ++x)
    for (std::size_t j = 0; j < 2 * landmarks; ++j)
      graph.landmark_table_[static_cast<std::size_t>(x) * 2 * landmarks + j] = columns[j][static_cast<std::size_t>(x)];
}

TraceWorkspace::TraceWorkspace(std::size_t nodes) { reset(nodes); }

void TraceWorkspace::reset(std::size_t nodes) {
  labels_.assign(nodes, Label{0.0, 0.0, invalid_index, 0});
  heap_.clear();
  current_ = 0;
}

FieldGraph::FieldGraph(const TriangleSurface& surface, const CrossField& field, const GraphOptions& options)
    : surface_(&surface) {
  const std::size_t vertex_count = surface.num_vertices();
  if (field.vertex_direction.size() != vertex_count)
    throw fabcore::InputError("field graph: the cross-field does not belong to this surface");
  direction_.resize(4 * vertex_count);
  for (Index v = 0; v < vertex_count; ++v) {
    const Eigen::Vector3d& d = field.vertex_direction[v];
    const Eigen::Vector3d q = field.vertex_normal[v].cross(d);
    direction_[4 * v] = d;
    direction_[4 * v + 1] = q;
    direction_[4 * v + 2] = -d;
    direction_[4 * v + 3] = -q;
  }
  const double maximum_angle = options.maximum_angle_degrees * pi / 180.0;
  const double cos_maximum = std::cos(maximum_angle);

  // Candidate steps from each vertex: its one-ring neighbours, and the far corners of the
  // diamonds across its opposite edges. The diamond steps give the graph directions between
  // the edges, so a path can run straight where the mesh edges zig-zag.
  std::vector<Index> step_offsets(vertex_count + 1, 0);
  std::vector<Index> steps;
  for (Index v = 0; v < vertex_count; ++v) {
    for (Index k = surface.ring_offsets[v]; k < surface.ring_offsets[v + 1]; ++k) {
      steps.push_back(surface.ring_vertices[k]);
      const Index f = surface.ring_faces[k];
      if (f == invalid_index) continue;
      const Index next = k + 1 < surface.ring_offsets[v + 1] ? k + 1 : surface.ring_offsets[v];
      const Index w = surface.ring_vertices[k], x = surface.ring_vertices[next];
      const Index far = diamond_corner(surface, f, w, x);
      if (far != invalid_index && far != v) steps.push_back(far);
    }
    step_offsets[v + 1] = static_cast<Index>(steps.size());
  }

  arc_offsets_.assign(4 * vertex_count + 1, 0);
  for (Index v = 0; v < vertex_count; ++v) {
    const Eigen::Vector3d& n = field.vertex_normal[v];
    for (int d = 0; d < 4; ++d) {
      const Index node = 4 * v + static_cast<Index>(d);
      const Eigen::Vector3d& heading = direction_[node];
      for (Index k = step_offsets[v]; k < step_offsets[v + 1]; ++k) {
        const Index w = steps[k];
        const Eigen::Vector3d edge = surface.positions[w] - surface.positions[v];
        Eigen::Vector3d tangent = edge - edge.dot(n) * n;
        const double tangent_length = tangent.norm();
        if (tangent_length <= 0.0) continue;
        tangent /= tangent_length;
        const double cosine = std::clamp(tangent.dot(heading), -1.0, 1.0);
        if (cosine < cos_maximum) continue;
        const double angle = std::acos(cosine);
        int best = 0;
        for (int e = 1; e < 4; ++e)
          if (direction_[4 * w + e].dot(heading) > direction_[4 * w + best].dot(heading)) best = e;
        const double ratio = angle / maximum_angle;
        arc_targets_.push_back(4 * w + static_cast<Index>(best));
        arc_costs_.push_back(edge.norm() * (1.0 + options.deviation_penalty * ratio * ratio));
      }
      arc_offsets_[node + 1] = static_cast<Index>(arc_targets_.size());
    }
  }

  // Straight-line distance to the boundary: a lower bound of what a border path still has
  // to go, which lets its search aim at the boundary.
  boundary_distance_.assign(vertex_count, 0.0);
  std::vector<Eigen::Vector3d> boundary_points;
  for (Index v = 0; v < vertex_count; ++v)
    if (surface.vertex_on_boundary[v]) boundary_points.push_back(surface.positions[v]);
  if (!boundary_points.empty()) {
    const fabcore::KdTree tree(boundary_points);
    const std::vector<Index> nearest = tree.knn_all(surface.positions, 1);
    for (Index v = 0; v < vertex_count; ++v)
      boundary_distance_[v] = (surface.positions[v] - boundary_points[nearest[v]]).norm();
  }

  role_.assign(4 * vertex_count, 0);
  const double cos_role = std::cos(pi / 4.0);
  for (Index v = 0; v < vertex_count; ++v) {
    if (!surface.vertex_on_boundary[v]) continue;
    const Index first = surface.ring_vertices[surface.ring_offsets[v]];
    const Index last = surface.ring_vertices[surface.ring_offsets[v + 1] - 1];
    const Eigen::Vector3d inward =
        field.vertex_normal[v].cross(surface.positions[first] - surface.positions[last]).normalized();
    for (int d = 0; d < 4; ++d) {
      const double c = direction_[4 * v + d].dot(inward);
      if (c > cos_role) role_[4 * v + d] = 1;
      if (c < -cos_role) role_[4 * v + d] = 2;
    }
  }
  compute_landmarks(std::min<std::size_t>(options.landmarks, 16));
}

namespace {

using Entry = TraceAccess::Entry;

// Min-heap order on the priority, ties broken by the node, so that the settling order, and
// with it the path, is fully determined (any correct heap pops the same sequence).
inline bool before(const Entry& a, const Entry& b) {
  return a.priority < b.priority || (a.priority == b.priority && a.node < b.node);
}

struct Later {
  bool operator()(const Entry& a, const Entry& b) const { return before(b, a); }
};
// A binary min-heap over the workspace's buffer.
struct SearchHeap {
  std::vector<Entry>& slots;
  bool empty() const { return slots.empty(); }
  void push(const Entry& entry) {
    slots.push_back(entry);
    std::push_heap(slots.begin(), slots.end(), Later{});
  }
  Entry pop() {
    std::pop_heap(slots.begin(), slots.end(), Later{});
    const Entry top = slots.back();
    slots.pop_back();
    return top;
  }
};

// Shortest path from the arcs of `source` until `is_target` accepts a settled node, as A*
// with the lower bound `remaining(node)` of the cost still to go (zero gives Dijkstra). A
// bound that never exceeds the straight-line distance is consistent here, because no arc
// costs less than its chord. An entry is stale when its node was pushed again since with a
// lower priority (the bound of a node is fixed, so a lower priority is a lower distance).
template <class IsTarget, class Remaining>
TracedPath run_search(const FieldGraph& graph, Index source, TraceWorkspace& workspace, double maximum_cost,
                      IsTarget is_target, Remaining remaining, bool loop) {
  TracedPath path;
  path.loop = loop;
  if (source >= graph.num_nodes()) return path;
  const double limit = maximum_cost > 0.0 ? maximum_cost : std::numeric_limits<double>::infinity();
  TraceAccess::start(workspace, graph.num_nodes());
  const Index* offsets = graph.arc_offsets().data();
  const Index* targets = graph.arc_targets().data();
  const double* costs = graph.arc_costs().data();
  SearchHeap heap{TraceAccess::heap(workspace)};
  auto relax = [&](Index t, double candidate, Index parent) {
    if (candidate < TraceAccess::distance(workspace, t)) {
      const double priority = candidate + remaining(t);
      // A node that cannot reach a target (an infinite bound) is left out.
      if (!(priority <= limit)) return;
      TraceAccess::set(workspace, t, candidate, priority, parent);
      heap.push({priority, t});
    }
  };
  // The source is left unsettled so that a loop can arrive back at it.
  for (Index a = offsets[source]; a < offsets[source + 1]; ++a)
    if (targets[a] != source) relax(targets[a], costs[a], source);
  Index found = invalid_index;
  while (!heap.empty()) {
    const Entry entry = heap.pop();
    if (entry.priority > limit) break;
    const auto& label = TraceAccess::label(workspace, entry.node);
    if (entry.priority > label.priority) continue;
    if (is_target(entry.node)) {
      found = entry.node;
      break;
    }
    const double cost = label.distance;
    for (Index a = offsets[entry.node]; a < offsets[entry.node + 1]; ++a) relax(targets[a], cost + costs[a], entry.node);
  }
  if (found == invalid_index) return path;
  path.cost = TraceAccess::distance(workspace, found);
  path.nodes.push_back(found);
  Index current = TraceAccess::parent(workspace, found);
  while (current != source) {
    path.nodes.push_back(current);
    current = TraceAccess::parent(workspace, current);
  }
  path.nodes.push_back(source);
  std::reverse(path.nodes.begin(), path.nodes.end());
  return path;
}

}  // namespace

namespace {

// Lower bound of the way from a node back to the loop's source: the straight line, and by
// the triangle inequality for each landmark l, d(x, s) >= d(x, l) - d(s, l) and
// d(x, s) >= d(l, s) - d(l, x) (Goldberg and Harrelson 2005). The float table is exact to
// 2^-24 relative, hence the small reduction that keeps each bound below the true one.
// Infinity means the node cannot get back at all.
class LoopBound {
public:
  LoopBound(const FieldGraph& graph, Index source)
      : positions_(graph.surface().positions.data()), origin_(graph.surface().positions[source / 4]) {
    const std::size_t landmarks = graph.num_landmarks();
    for (std::size_t l = 0; l < landmarks; ++l) {
      const float to = graph.distance_to_landmark(l, source);
      const float from = graph.distance_from_landmark(l, source);
      if (std::isfinite(to)) to_.push_back({2 * l + 1, static_cast<double>(to)});
      if (std::isfinite(from)) from_.push_back({2 * l, static_cast<double>(from)});
    }
    if (landmarks > 0) table_ = &graph.distance_row(0);
    stride_ = 2 * landmarks;
  }

  double operator()(Index node) const {
    double bound = (positions_[node / 4] - origin_).norm();
    if (table_ == nullptr) return bound;
    const float* row = table_ + static_cast<std::size_t>(node) * stride_;
    for (const Term& term : to_) {
      const double to = row[term.slot];
      if (!std::isfinite(to)) return std::numeric_limits<double>::infinity();
      bound = std::max(bound, (to - term.source) - slack * (to + term.source));
    }
    for (const Term& term : from_) {
      const double from = row[term.slot];
      if (std::isfinite(from)) bound = std::max(bound, (term.source - from) - slack * (term.source + from));
    }
    return bound;
  }

private:
  static constexpr double slack = 1.2e-7;
  struct Term {
    std::size_t slot;  // in a node's row of the table
    double source;     // the source's distance to (or from) the landmark
  };
  const Eigen::Vector3d* positions_;
  Eigen::Vector3d origin_;
  const float* table_ = nullptr;
  std::size_t stride_ = 0;
  std::vector<Term> to_, from_;
};

}  // namespace

TracedPath trace_loop(const FieldGraph& graph, Index source, TraceWorkspace& workspace, double maximum_cost) {
  // The search stays in the region a loop of the current length can reach and return from.
  if (source >= graph.num_nodes()) {  // no such node: no path (as run_search answers)
    TracedPath none;
    none.loop = true;
    return none;
  }
  const LoopBound bound(graph, source);
  return run_search(
      graph, source, workspace, maximum_cost, [source](Index node) { return node == source; },
      [&bound](Index node) { return bound(node); }, true);
}

TracedPath trace_border_path(const FieldGraph& graph, Index source, TraceWorkspace& workspace, double maximum_cost) {
  const Index source_vertex = source / 4;
  return run_search(
      graph, source, workspace, maximum_cost,
      [&graph, source_vertex](Index node) { return graph.exits(node) && node / 4 != source_vertex; },
      [&graph](Index node) { return graph.boundary_distance(node / 4); }, false);
}

std::vector<TracedPath> trace_candidates(const FieldGraph& graph, std::size_t count, double maximum_cost) {
  const TriangleSurface& surface = graph.surface();
  std::vector<Index> interior, entering;
  for (Index v = 0; v < surface.num_vertices(); ++v) {
    if (!surface.vertex_on_boundary[v]) interior.push_back(v);
    for (Index d = 0; d < 4; ++d)
      if (graph.enters(4 * v + d)) entering.push_back(4 * v + d);
  }
  std::size_t border_count = entering.empty() ? 0 : std::min(entering.size(), count / 2);
  if (interior.empty()) border_count = std::min(entering.size(), count);
  const std::size_t loop_count = interior.empty() ? 0 : count - border_count;

  std::vector<Index> sources;
  std::vector<std::uint8_t> is_loop;
  for (std::size_t i = 0; i < loop_count; ++i) {
    // Spread over the vertices; directions 0 and 1 (2 and 3 give the same loops reversed).
    const std::size_t position = (i * interior.size()) / loop_count;
    sources.push_back(4 * interior[position] + static_cast<Index>(i % 2));
    is_loop.push_back(1);
  }
  for (std::size_t i = 0; i < border_count; ++i) {
    sources.push_back(entering[(i * entering.size()) / border_count]);
    is_loop.push_back(0);
  }

  std::vector<TracedPath> traced(sources.size());
#pragma omp parallel
  {
    TraceWorkspace workspace(graph.num_nodes());
#pragma omp for schedule(dynamic, 4)
    for (long i = 0; i < static_cast<long>(sources.size()); ++i) {
      traced[i] = is_loop[i] ? trace_loop(graph, sources[i], workspace, maximum_cost)
                             : trace_border_path(graph, sources[i], workspace, maximum_cost);
    }
  }
  std::vector<TracedPath> result;
  for (auto& path : traced)
    if (!path.nodes.empty()) result.push_back(std::move(path));
  return result;
}

bool cross_tangentially(const TracedPath& a, const TracedPath& b) {
  std::unordered_map<Index, unsigned> parities;  // vertex -> bit mask of direction parities used
  std::unordered_set<std::uint64_t> edges;
  auto edge_key = [](Index u, Index v) {
    return (static_cast<std::uint64_t>(std::min(u, v)) << 32) | static_cast<std::uint64_t>(std::max(u, v));
  };
  for (std::size_t i = 0; i < a.nodes.size(); ++i) {
    parities[a.vertex(i)] |= 1u << (a.nodes[i] % 2);
    if (i + 1 < a.nodes.size()) edges.insert(edge_key(a.vertex(i), a.vertex(i + 1)));
  }
  for (std::size_t i = 0; i < b.nodes.size(); ++i) {
    const auto found = parities.find(b.vertex(i));
    if (found != parities.end() && (found->second & (1u << (b.nodes[i] % 2))) != 0) return true;
    if (i + 1 < b.nodes.size() && edges.count(edge_key(b.vertex(i), b.vertex(i + 1))) != 0) return true;
  }
  return false;
}

std::vector<TracedPath> select_compatible_paths(std::vector<TracedPath> paths) {
  std::vector<TracedPath> kept;
  for (auto& path : paths) {
    bool crossing = false;
    for (const auto& other : kept)
      if (cross_tangentially(path, other)) {
        crossing = true;
        break;
      }
    if (!crossing) kept.push_back(std::move(path));
  }
  return kept;
}

std::vector<Eigen::Vector3d> path_points(const TriangleSurface& surface, const TracedPath& path) {
  std::vector<Eigen::Vector3d> points;
  points.reserve(2 * path.nodes.size());
  for (std::size_t i = 0; i < path.nodes.size(); ++i) {
    const Index v = path.vertex(i);
    if (i > 0) {
      // A diamond step passes through the middle edge: add the point where it crosses it
      // (the closest point of that edge to the chord), so the polyline stays on the surface.
      Index w = invalid_index, x = invalid_index;
      const Index u = path.vertex(i - 1);
      if (diamond_edge(surface, u, v, w, x)) {
        const Eigen::Vector3d a = surface.positions[u], b = surface.positions[v];
        const Eigen::Vector3d p = surface.positions[w], q = surface.positions[x];
        const Eigen::Vector3d chord = b - a, side = q - p, gap = p - a;
        const double cc = chord.dot(chord), cs = chord.dot(side), ss = side.dot(side);
        const double denominator = cc * ss - cs * cs;
        double t = 0.5;
        if (denominator > 1e-300) t = (cs * chord.dot(gap) - cc * side.dot(gap)) / denominator;
        points.push_back(p + std::clamp(t, 0.0, 1.0) * side);
      }
    }
    points.push_back(surface.positions[v]);
  }
  return points;
}

}  // namespace devfab
