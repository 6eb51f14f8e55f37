// Shortest-path search over the field graph (see paths.h): A* with a deterministic heap
// over reusable per-thread buffers, the lower bounds that steer it (landmarks and the
// straight line for loops, the distance to the boundary for border paths), and the two
// kinds of trace.
#include "devfab/paths.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace devfab {

// The search's way into a TraceWorkspace, whose buffers stay private to users of the API.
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

TraceWorkspace::TraceWorkspace(std::size_t nodes) { reset(nodes); }

void TraceWorkspace::reset(std::size_t nodes) {
  labels_.assign(nodes, Label{0.0, 0.0, invalid_index, 0});
  heap_.clear();
  current_ = 0;
}

namespace {

// Whether a search closes a loop at its source or runs to the boundary.
enum class PathShape { loop, border };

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
                      IsTarget is_target, Remaining remaining, PathShape shape,
                      const std::vector<std::uint8_t>* blocked) {
  TracedPath path;
  path.loop = shape == PathShape::loop;
  if (source >= graph.num_nodes()) return path;
  const double limit = maximum_cost > 0.0 ? maximum_cost : std::numeric_limits<double>::infinity();
  TraceAccess::start(workspace, graph.num_nodes());
  const Index* offsets = graph.arc_offsets().data();
  const Index* targets = graph.arc_targets().data();
  const double* costs = graph.arc_costs().data();
  SearchHeap heap{TraceAccess::heap(workspace)};
  const std::uint8_t* closed = blocked != nullptr && blocked->size() == graph.num_nodes() ? blocked->data() : nullptr;
  auto relax = [&](Index t, double candidate, Index parent) {
    if (closed != nullptr && closed[t] != 0) return;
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
  // The deviation from the field along the way, from the arcs taken (the cheapest arc
  // between two nodes is the one the search relaxed).
  const float* angles = graph.arc_angles().data();
  const float* lengths = graph.arc_lengths().data();
  double weighted = 0.0;
  for (std::size_t i = 0; i + 1 < path.nodes.size(); ++i) {
    const Index from = path.nodes[i], to = path.nodes[i + 1];
    Index taken = invalid_index;
    for (Index a = offsets[from]; a < offsets[from + 1]; ++a)
      if (targets[a] == to && (taken == invalid_index || costs[a] < costs[taken])) taken = a;
    if (taken == invalid_index) continue;
    weighted += static_cast<double>(angles[taken]) * lengths[taken];
    path.length += lengths[taken];
    path.max_deviation = std::max(path.max_deviation, static_cast<double>(angles[taken]));
  }
  path.mean_deviation = path.length > 0.0 ? weighted / path.length : 0.0;
  return path;
}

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

TracedPath trace_loop(const FieldGraph& graph, Index source, TraceWorkspace& workspace, double maximum_cost,
                      const std::vector<std::uint8_t>* blocked) {
  // The search stays in the region a loop of the current length can reach and return from.
  if (source >= graph.num_nodes()) {  // no such node: no path (as run_search answers)
    TracedPath none;
    none.loop = true;
    return none;
  }
  const LoopBound bound(graph, source);
  return run_search(
      graph, source, workspace, maximum_cost, [source](Index node) { return node == source; },
      [&bound](Index node) { return bound(node); }, PathShape::loop, blocked);
}

TracedPath trace_border_path(const FieldGraph& graph, Index source, TraceWorkspace& workspace, double maximum_cost,
                             const std::vector<std::uint8_t>* blocked) {
  const Index source_vertex = source / 4;
  return run_search(
      graph, source, workspace, maximum_cost,
      [&graph, source_vertex](Index node) { return graph.exits(node) && node / 4 != source_vertex; },
      [&graph](Index node) { return graph.boundary_distance(node / 4); }, PathShape::border, blocked);
}

}  // namespace devfab
