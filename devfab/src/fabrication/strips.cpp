// Strips of a viable layout and their exact flattening (see fabrication.h).
#include "devfab/fabrication.h"

#include "patches/parametrisation_internal.h"

#include "fabcore/error.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <unordered_map>

namespace devfab {
namespace {

constexpr Index none = invalid_index;

std::uint64_t undirected(Index a, Index b) {
  return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | static_cast<std::uint64_t>(std::max(a, b));
}
std::uint64_t directed(Index a, Index b) { return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint64_t>(b); }

// Where a model boundary vertex lies on the refined surface: the refined vertex a (b none),
// or the point of refined edge (a, b), a < b, at parameter t from a.
struct Location {
  Index a = none;
  Index b = none;
  double t = 0.0;
};

Location locate(const Patch& patch, const PatchModel& model, Index v, double merge) {
  if (model.base_vertex[v] != none) return {patch.vertex_origin[model.base_vertex[v]], none, 0.0};
  const auto& ends = model.edge_ends[v];
  if (ends[0] == none) return {};
  Index a = patch.vertex_origin[ends[0]], b = patch.vertex_origin[ends[1]];
  double t = model.edge_t[v];
  if (a > b) {
    std::swap(a, b);
    t = 1.0 - t;
  }
  if (t <= merge) return {a, none, 0.0};
  if (t >= 1.0 - merge) return {b, none, 0.0};
  return {a, b, t};
}

// The shared points, found by where they lie.
class PointRegistry {
public:
  explicit PointRegistry(double merge) : merge_(merge) {}

  // A point of an edge merged with others lies at the mean of their parameters, so that
  // neither depends on the order they come in (a mirror-symmetric layout's strips stay
  // symmetric whatever the patches' numbering).
  Index add(const Location& at) {
    const Index found = find(at);
    if (found != none) {
      if (at.b != none) {
        auto& list = edges_[undirected(at.a, at.b)];
        auto& [sum, count] = merged_[found];
        sum += at.t;
        ++count;
        for (auto& entry : list)
          if (entry.second == found) entry.first = sum / count;
        std::sort(list.begin(), list.end());
      }
      return found;
    }
    const Index id = count_++;
    if (at.b == none) {
      vertices_.emplace(at.a, id);
    } else {
      auto& list = edges_[undirected(at.a, at.b)];
      list.insert(std::lower_bound(list.begin(), list.end(), std::make_pair(at.t, Index(0))), {at.t, id});
      merged_[id] = {at.t, 1};
    }
    return id;
  }

  Index find(const Location& at) const {
    if (at.a == none) return none;
    if (at.b == none) {
      const auto found = vertices_.find(at.a);
      return found == vertices_.end() ? none : found->second;
    }
    const auto found = edges_.find(undirected(at.a, at.b));
    if (found == edges_.end()) return none;
    for (const auto& [t, id] : found->second)
      if (std::abs(t - at.t) <= merge_) return id;
    return none;
  }

  // Points of refined edge (a, b), a < b, strictly between parameters t0 and t1, in order from t0.
  std::vector<std::pair<double, Index>> between(Index a, Index b, double t0, double t1) const {
    std::vector<std::pair<double, Index>> out;
    const auto found = edges_.find(undirected(a, b));
    if (found == edges_.end()) return out;
    const double low = std::min(t0, t1), high = std::max(t0, t1);
    for (const auto& entry : found->second)
      if (entry.first > low + merge_ && entry.first < high - merge_) out.push_back(entry);
    if (t0 > t1) std::reverse(out.begin(), out.end());
    return out;
  }

  Index size() const { return count_; }

private:
  double merge_;
  Index count_ = 0;
  std::unordered_map<Index, Index> vertices_;
  std::unordered_map<std::uint64_t, std::vector<std::pair<double, Index>>> edges_;
  std::unordered_map<Index, std::pair<double, int>> merged_;  // point of an edge -> sum and count of its parameters
};

// The refined edge a model boundary edge (v, w) lies on, and the parameters of v and w along it.
struct EdgeSpan {
  Index a = none, b = none;
  double tv = 0.0, tw = 0.0;
};

double parameter_on(const Location& at, Index a, Index b, bool& ok) {
  if (at.b == none) {
    if (at.a == a) return 0.0;
    if (at.a == b) return 1.0;
    ok = false;
    return 0.0;
  }
  if (at.a != a || at.b != b) ok = false;
  return at.t;
}

EdgeSpan span_of(const Location& v, const Location& w) {
  EdgeSpan span;
  if (v.b != none) {
    span.a = v.a;
    span.b = v.b;
  } else if (w.b != none) {
    span.a = w.a;
    span.b = w.b;
  } else {
    span.a = std::min(v.a, w.a);
    span.b = std::max(v.a, w.a);
  }
  bool ok = span.a != span.b && v.a != none && w.a != none;
  span.tv = parameter_on(v, span.a, span.b, ok);
  span.tw = parameter_on(w, span.a, span.b, ok);
  if (!ok) span.a = span.b = none;
  return span;
}

// One point of a patch's boundary cycle.
struct CyclePoint {
  Index point = none;
  Eigen::Vector3d position;  // where this patch's morph puts it
  Eigen::Vector2d uv;        // in the patch's parametrisation
  Index model_vertex = none;
  Index arc = none;  // of the edge to the next point
};

struct PatchCycle {
  std::vector<CyclePoint> points;
  std::vector<std::array<std::size_t, 2>> chords;  // rulings, by cycle position, first < second
};

// The points a patch contributes: its corners and the ends of its rulings.
std::vector<Index> own_points(const PatchModel& model) {
  std::vector<Index> out;
  for (const auto& side : model.sides)
    if (!side.empty()) out.push_back(side.front());
  for (const auto& chain : model.rulings) {
    out.push_back(chain.front());
    out.push_back(chain.back());
  }
  return out;
}

// The cheapest triangulation of a polygon (positions in order, the inside on the left),
// by dynamic programming over its diagonals; `cost(i, j)` prices diagonal (i, j) and
// `shape(i, k, j)` triangle (i, k, j).
template <class Cost, class Shape>
std::vector<std::array<std::size_t, 3>> triangulate_polygon(std::size_t m, Cost cost, Shape shape) {
  std::vector<std::array<std::size_t, 3>> out;
  if (m < 3) return out;
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> best(m * m, 0.0);
  std::vector<std::size_t> choice(m * m, 0);
  auto at = [m](std::size_t i, std::size_t j) { return i * m + j; };
  auto edge = [&](std::size_t i, std::size_t j) { return (j == i + 1 || (i == 0 && j == m - 1)) ? 0.0 : cost(i, j); };
  for (std::size_t length = 2; length < m; ++length)
    for (std::size_t i = 0; i + length < m; ++i) {
      const std::size_t j = i + length;
      double value = inf;
      std::size_t pick = i + 1;
      for (std::size_t k = i + 1; k < j; ++k) {
        const double c = best[at(i, k)] + best[at(k, j)] + edge(i, k) + edge(k, j) + shape(i, k, j);
        if (c < value) {
          value = c;
          pick = k;
        }
      }
      best[at(i, j)] = value;
      choice[at(i, j)] = pick;
    }
  std::vector<std::pair<std::size_t, std::size_t>> stack{{0, m - 1}};
  while (!stack.empty()) {
    const auto [i, j] = stack.back();
    stack.pop_back();
    if (j < i + 2) continue;
    const std::size_t k = choice[at(i, j)];
    out.push_back({i, k, j});
    stack.emplace_back(i, k);
    stack.emplace_back(k, j);
  }
  return out;
}

// The polygon's triangles by repeatedly cutting its cheapest ear: for the rare polygon too
// long for the cubic dynamic programme.
template <class Cost, class Shape>
std::vector<std::array<std::size_t, 3>> clip_ears(std::size_t m, Cost cost, Shape shape) {
  std::vector<std::array<std::size_t, 3>> out;
  std::vector<std::size_t> left(m);
  for (std::size_t k = 0; k < m; ++k) left[k] = k;
  while (left.size() > 3) {
    std::size_t pick = 0;
    double value = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < left.size(); ++k) {
      const std::size_t a = left[(k + left.size() - 1) % left.size()], b = left[k], c = left[(k + 1) % left.size()];
      const double v = cost(std::min(a, c), std::max(a, c)) + shape(a, b, c);
      if (v < value) {
        value = v;
        pick = k;
      }
    }
    const std::size_t a = left[(pick + left.size() - 1) % left.size()], b = left[pick], c = left[(pick + 1) % left.size()];
    out.push_back({a, b, c});
    left.erase(left.begin() + static_cast<long>(pick));
  }
  if (left.size() == 3) out.push_back({left[0], left[1], left[2]});
  return out;
}

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

double triangle_quality(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const double squares = (b - a).squaredNorm() + (c - b).squaredNorm() + (a - c).squaredNorm();
  if (!(squares > 0.0)) return 0.0;
  return 2.0 * std::sqrt(3.0) * (b - a).cross(c - a).norm() / squares;  // 1 for an equilateral triangle
}

// The third corner of a triangle whose first two corners lie at p and q (lengths lpr from p,
// lqr from q), on the left of p -> q.
Eigen::Vector2d place(const Eigen::Vector2d& p, const Eigen::Vector2d& q, double lpr, double lqr) {
  const Eigen::Vector2d d = q - p;
  const double l = d.norm();
  const double x = (lpr * lpr - lqr * lqr + l * l) / (2.0 * l);
  const double y = std::sqrt(std::max(0.0, lpr * lpr - x * x));
  const Eigen::Vector2d e = d / l;
  return p + x * e + y * Eigen::Vector2d(-e.y(), e.x());
}

// The morphed patch as a function of its parametrisation: the triangle holding a uv point,
// found through a uniform grid of the triangles' boxes, gives the morphed 3D point there.
class MorphedSurface {
public:
  MorphedSurface(const PatchModel& model, const std::vector<Eigen::Vector3d>& x) : model_(model), x_(x) {
    low_ = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector2d high = -low_;
    for (const auto& q : model.uv) {
      low_ = low_.cwiseMin(q);
      high = high.cwiseMax(q);
    }
    const double extent = std::max((high - low_).maxCoeff(), 1e-300);
    side_ = static_cast<int>(std::clamp(std::sqrt(static_cast<double>(model.triangles.size())), 1.0, 512.0));
    cell_ = extent / side_ * (1.0 + 1e-9);
    cells_.resize(static_cast<std::size_t>(side_) * side_);
    for (Index t = 0; t < model.triangles.size(); ++t) {
      Eigen::Vector2d a = model.uv[model.triangles[t][0]], b = a;
      for (Index v : model.triangles[t]) {
        a = a.cwiseMin(model.uv[v]);
        b = b.cwiseMax(model.uv[v]);
      }
      const auto [i0, j0] = cell_of(a);
      const auto [i1, j1] = cell_of(b);
      for (int i = i0; i <= i1; ++i)
        for (int j = j0; j <= j1; ++j) cells_[static_cast<std::size_t>(i) * side_ + j].push_back(t);
    }
  }

  // False when uv lies outside the patch's parametrisation.
  bool at(const Eigen::Vector2d& uv, Eigen::Vector3d& point) const {
    const auto [i, j] = cell_of(uv);
    for (Index t : cells_[static_cast<std::size_t>(i) * side_ + j]) {
      const auto& tri = model_.triangles[t];
      const Eigen::Vector2d& a = model_.uv[tri[0]];
      const Eigen::Vector2d& b = model_.uv[tri[1]];
      const Eigen::Vector2d& c = model_.uv[tri[2]];
      const double area = cross2(b - a, c - a);
      if (area == 0.0) continue;
      const double u = cross2(b - uv, c - uv) / area, v = cross2(c - uv, a - uv) / area, w = 1.0 - u - v;
      const double slack = -1e-9;
      if (u < slack || v < slack || w < slack) continue;
      point = u * x_[tri[0]] + v * x_[tri[1]] + w * x_[tri[2]];
      return true;
    }
    return false;
  }

private:
  std::pair<int, int> cell_of(const Eigen::Vector2d& q) const {
    const int i = static_cast<int>(std::floor((q.x() - low_.x()) / cell_));
    const int j = static_cast<int>(std::floor((q.y() - low_.y()) / cell_));
    return {std::clamp(i, 0, side_ - 1), std::clamp(j, 0, side_ - 1)};
  }

  const PatchModel& model_;
  const std::vector<Eigen::Vector3d>& x_;
  Eigen::Vector2d low_;
  double cell_ = 1.0;
  int side_ = 1;
  std::vector<std::vector<Index>> cells_;
};

// Unfolds the strip's triangles (over strip vertices with 3D positions `x`) across its tree
// of triangles. False when a triangle's neighbours do not form a tree from the first.
bool unfold(const std::vector<Eigen::Vector3d>& x, const std::vector<std::array<Index, 3>>& triangles,
            std::vector<Eigen::Vector2d>& flat) {
  flat.assign(x.size(), Eigen::Vector2d::Zero());
  if (triangles.empty()) return false;
  std::unordered_map<std::uint64_t, Index> opposite;  // directed edge -> triangle
  for (Index t = 0; t < triangles.size(); ++t)
    for (int i = 0; i < 3; ++i) opposite[directed(triangles[t][i], triangles[t][(i + 1) % 3])] = t;
  std::vector<std::uint8_t> placed(x.size(), 0), done(triangles.size(), 0);
  const auto& first = triangles.front();
  flat[first[0]] = Eigen::Vector2d::Zero();
  flat[first[1]] = Eigen::Vector2d((x[first[1]] - x[first[0]]).norm(), 0.0);
  flat[first[2]] = place(flat[first[0]], flat[first[1]], (x[first[2]] - x[first[0]]).norm(), (x[first[2]] - x[first[1]]).norm());
  for (Index v : first) placed[v] = 1;
  std::vector<Index> queue{0};
  done[0] = 1;
  std::size_t reached = 1;
  while (!queue.empty()) {
    const Index t = queue.back();
    queue.pop_back();
    for (int i = 0; i < 3; ++i) {
      const Index a = triangles[t][i], b = triangles[t][(i + 1) % 3];
      const auto found = opposite.find(directed(b, a));
      if (found == opposite.end() || done[found->second]) continue;
      const Index n = found->second;
      done[n] = 1;
      ++reached;
      const auto& tri = triangles[n];
      int k = 0;
      while (tri[k] != b) ++k;  // tri = (b, a, c) up to rotation
      const Index c = tri[(k + 2) % 3];
      if (!placed[c]) {
        flat[c] = place(flat[b], flat[a], (x[c] - x[b]).norm(), (x[c] - x[a]).norm());
        placed[c] = 1;
      }
      queue.push_back(n);
    }
  }
  return reached == triangles.size();
}

// The strip of a sub-polygon of a patch's cycle: cycle positions `members` (in cycle
// order), its triangles and chords by cycle position.
struct Piece {
  std::vector<std::size_t> members;
  std::vector<std::array<std::size_t, 3>> triangles;
  std::vector<std::array<std::size_t, 2>> chords;
  std::vector<Index> cut_arc;  // per member, the arc of the edge to the next member when it is a cut
};

}  // namespace

StripSet build_strips(const LayoutEvaluation& layout, const StripOptions& options) {
  const auto& patches = layout.patches.patches;
  const std::size_t count = patches.size();
  for (std::size_t p = 0; p < count; ++p)
    if (p >= layout.models.size() || layout.models[p] == nullptr || p >= layout.morph.positions.size() ||
        layout.morph.positions[p].empty() || layout.models[p]->boundary.empty())
      throw fabcore::NumericalError("strips: patch " + std::to_string(p) +
                                    " has no ruled model (the layout is not viable); its strip cannot be built");
  // The arc of every refined path edge.
  std::unordered_map<std::uint64_t, Index> edge_arc;
  for (Index a = 0; a < layout.embedding.arcs.size(); ++a) {
    const auto& vertices = layout.embedding.arcs[a].vertices;
    for (std::size_t k = 0; k + 1 < vertices.size(); ++k) edge_arc[undirected(vertices[k], vertices[k + 1])] = a;
  }
  Index next_cut = static_cast<Index>(layout.embedding.arcs.size());
  // The arc a model boundary edge (v, w) lies on, none on the surface's own boundary.
  auto arc_of = [&edge_arc](const EdgeSpan& span) {
    if (span.a == none) return none;
    const auto found = edge_arc.find(undirected(span.a, span.b));
    return found == edge_arc.end() ? none : found->second;
  };

  PointRegistry registry(options.merge);
  std::vector<std::vector<Location>> locations(count);
  for (std::size_t p = 0; p < count; ++p) {
    const PatchModel& model = *layout.models[p];
    locations[p].resize(model.positions.size());
    for (Index v : model.boundary) locations[p][v] = locate(patches[p], model, v, options.merge);
  }
  for (std::size_t p = 0; p < count; ++p) {
    const PatchModel& model = *layout.models[p];
    std::vector<std::uint8_t> on_boundary(model.positions.size(), 0);
    for (Index v : model.boundary) on_boundary[v] = 1;
    std::size_t added = 0;
    for (Index v : own_points(model))
      if (on_boundary[v] && locations[p][v].a != none) {
        registry.add(locations[p][v]);
        ++added;
      }
    // Where the boundary passes from one arc to the next (an end of both, which need not be
    // a corner of the patch's sides: an arc split where it crosses a mirror plane), so that
    // no strip edge runs across two arcs and the seam labels on its two sides agree.
    const std::size_t length = model.boundary.size();
    std::vector<Index> boundary_arc(length);  // of the edge from boundary[k] to the next
    for (std::size_t k = 0; k < length; ++k)
      boundary_arc[k] = arc_of(span_of(locations[p][model.boundary[k]], locations[p][model.boundary[(k + 1) % length]]));
    for (std::size_t k = 0; k < length; ++k) {
      const Location& at = locations[p][model.boundary[k]];
      if (at.a != none && boundary_arc[(k + length - 1) % length] != boundary_arc[k]) {
        registry.add(at);
        ++added;
      }
    }
    // A patch with too few points of its own (a disk bounded by one smooth arc and no
    // ruling across it) takes eight, evenly along its boundary.
    if (added < 3) {
      const std::size_t n = model.boundary.size();
      for (std::size_t k = 0; k < 8 && k < n; ++k) {
        const Index v = model.boundary[k * n / std::min<std::size_t>(8, n)];
        if (locations[p][v].a != none) registry.add(locations[p][v]);
      }
    }
  }
  // Refinement: points between every two consecutive points of a refined patch's boundary,
  // 2^levels - 1 of them at equal lengths of the morphed boundary, which the triangulation
  // joins across the patch as rulings between its rulings.
  for (std::size_t p = 0; p < count && p < options.refine.size(); ++p) {
    if (options.refine[p] == 0) continue;
    const PatchModel& model = *layout.models[p];
    const auto& x = layout.morph.positions[p];
    const std::size_t n = model.boundary.size();
    std::vector<double> along(n + 1, 0.0);  // morphed length from boundary[0]
    for (std::size_t k = 0; k < n; ++k)
      along[k + 1] = along[k] + (x[model.boundary[(k + 1) % n]] - x[model.boundary[k]]).norm();
    std::vector<std::size_t> marks;
    for (std::size_t k = 0; k < n; ++k)
      if (registry.find(locations[p][model.boundary[k]]) != none) marks.push_back(k);
    if (marks.empty()) continue;
    const std::size_t parts = std::size_t(1) << std::min<std::size_t>(options.refine[p], 10);
    std::vector<Location> extra;
    for (std::size_t m = 0; m < marks.size(); ++m) {
      const std::size_t from = marks[m], to = m + 1 < marks.size() ? marks[m + 1] : marks[0] + n;
      auto at = [&](std::size_t i) { return i >= n ? along[n] + along[i - n] : along[i]; };
      const double start = at(from), end = at(to);
      for (std::size_t q = 1; q < parts; ++q) {
        const double target = start + (end - start) * static_cast<double>(q) / static_cast<double>(parts);
        std::size_t k = from;
        while (k + 1 < to && at(k + 1) < target) ++k;
        const Index v = model.boundary[k % n], w = model.boundary[(k + 1) % n];
        const double span_length = at(k + 1) - at(k);
        const double s = span_length > 0.0 ? std::clamp((target - at(k)) / span_length, 0.0, 1.0) : 0.0;
        const EdgeSpan span = span_of(locations[p][v], locations[p][w]);
        if (span.a == none) continue;
        const double t = span.tv + s * (span.tw - span.tv);
        if (t <= options.merge) extra.push_back({span.a, none, 0.0});
        else if (t >= 1.0 - options.merge) extra.push_back({span.b, none, 0.0});
        else extra.push_back({span.a, span.b, t});
      }
    }
    for (const Location& at : extra) registry.add(at);
  }

  // The cycles, and where each patch places each shared point.
  std::vector<PatchCycle> cycles(count);
  std::vector<Eigen::Vector3d> sum(registry.size(), Eigen::Vector3d::Zero());
  std::vector<double> weight(registry.size(), 0.0);
  for (std::size_t p = 0; p < count; ++p) {
    const PatchModel& model = *layout.models[p];
    const auto& x = layout.morph.positions[p];
    const auto& loc = locations[p];
    PatchCycle& cycle = cycles[p];
    const std::size_t n = model.boundary.size();
    for (std::size_t k = 0; k < n; ++k) {
      const Index v = model.boundary[k], w = model.boundary[(k + 1) % n];
      const EdgeSpan span = span_of(loc[v], loc[w]);
      const Index arc = arc_of(span);
      const Index own = registry.find(loc[v]);
      if (own != none) cycle.points.push_back({own, x[v], model.uv[v], v, arc});
      if (span.a == none) continue;
      for (const auto& [t, id] : registry.between(span.a, span.b, span.tv, span.tw)) {
        const double s = (t - span.tv) / (span.tw - span.tv);
        cycle.points.push_back({id, x[v] + s * (x[w] - x[v]), model.uv[v] + s * (model.uv[w] - model.uv[v]), none, arc});
      }
    }
    if (cycle.points.size() < 3)
      throw fabcore::NumericalError("strips: patch " + std::to_string(p) + " has " + std::to_string(cycle.points.size()) +
                                    " points on its boundary, too few for a strip");
    for (const CyclePoint& c : cycle.points) {
      sum[c.point] += c.position;
      weight[c.point] += 1.0;
    }
    // Rulings whose two ends are points of the cycle, crossing no ruling kept before.
    std::unordered_map<Index, std::size_t> position_of;
    for (std::size_t k = 0; k < cycle.points.size(); ++k)
      if (cycle.points[k].model_vertex != none) position_of.emplace(cycle.points[k].model_vertex, k);
    const std::size_t m = cycle.points.size();
    for (std::size_t r = 0; r < model.rulings.size(); ++r) {
      const auto& chain = model.rulings[r];
      const auto i0 = position_of.find(chain.front()), j0 = position_of.find(chain.back());
      if (i0 == position_of.end() || j0 == position_of.end()) continue;
      std::size_t i = std::min(i0->second, j0->second), j = std::max(i0->second, j0->second);
      if (j - i < 2 || (i == 0 && j == m - 1)) continue;
      bool crosses = false;
      for (const auto& c : cycle.chords) {
        if ((c[0] == i && c[1] == j) || (i < c[0] && c[0] < j && j < c[1]) || (c[0] < i && i < c[1] && c[1] < j)) {
          crosses = true;
          break;
        }
      }
      if (crosses) continue;
      cycle.chords.push_back({i, j});
    }
  }
  StripSet result;
  result.points.resize(registry.size());
  for (Index i = 0; i < registry.size(); ++i)
    result.points[i] = weight[i] > 0.0 ? Eigen::Vector3d(sum[i] / weight[i]) : Eigen::Vector3d::Zero();

  for (std::size_t p = 0; p < count; ++p) {
    const PatchCycle& cycle = cycles[p];
    const std::size_t m = cycle.points.size();
    auto position = [&](std::size_t k) -> const Eigen::Vector3d& { return result.points[cycle.points[k].point]; };
    const MorphedSurface morphed(*layout.models[p], layout.morph.positions[p]);
    // Regions between the rulings: each ruling splits the region holding both its ends.
    std::vector<std::vector<std::size_t>> regions(1);
    for (std::size_t k = 0; k < m; ++k) regions[0].push_back(k);
    for (std::size_t c = 0; c < cycle.chords.size(); ++c) {
      const auto [i, j] = cycle.chords[c];
      for (std::size_t r = 0; r < regions.size(); ++r) {
        auto& region = regions[r];
        auto a = std::find(region.begin(), region.end(), i), b = std::find(region.begin(), region.end(), j);
        if (a == region.end() || b == region.end()) continue;
        if (a > b) std::swap(a, b);
        std::vector<std::size_t> inner(a, b + 1), outer(b, region.end());
        outer.insert(outer.end(), region.begin(), a + 1);
        region = std::move(outer);
        regions.push_back(std::move(inner));
        break;
      }
    }
    Piece whole;
    whole.members.resize(m);
    for (std::size_t k = 0; k < m; ++k) whole.members[k] = k;
    whole.chords = cycle.chords;
    whole.cut_arc.assign(m, none);
    for (std::size_t r = 0; r < regions.size(); ++r) {
      const auto& region = regions[r];
      // A diagonal costs the square of how far it strays from the morphed patch (at a
      // quarter, a half and three quarters of its length, where its parametrisation puts
      // it; a diagonal that leaves the patch costs a thousand times its squared length),
      // and a millionth of its squared length to choose among those that lie on it: on a
      // ruled patch the diagonals along the rulings.
      auto cost = [&](std::size_t i, std::size_t j) {
        const CyclePoint& a = cycle.points[region[i]];
        const CyclePoint& b = cycle.points[region[j]];
        const Eigen::Vector3d& pa = position(region[i]);
        const Eigen::Vector3d& pb = position(region[j]);
        const double length2 = (pb - pa).squaredNorm();
        double stray = 0.0;
        for (double f : {0.25, 0.5, 0.75}) {
          Eigen::Vector3d on;
          if (!morphed.at(a.uv + f * (b.uv - a.uv), on)) return 1e3 * length2;
          stray = std::max(stray, (pa + f * (pb - pa) - on).squaredNorm());
        }
        return stray + 1e-6 * length2;
      };
      auto shape = [&](std::size_t i, std::size_t k, std::size_t j) {
        const Eigen::Vector3d& a = position(region[i]);
        const Eigen::Vector3d& b = position(region[k]);
        const Eigen::Vector3d& c = position(region[j]);
        const double q = triangle_quality(a, b, c);
        const double perimeter = (a - b).norm() + (b - c).norm() + (c - a).norm();
        if (q < 1e-6) return 1e6 * perimeter;
        return q < 0.05 ? 10.0 * perimeter * (0.05 - q) / 0.05 : 0.0;
      };
      const auto triangles = region.size() <= 400 ? triangulate_polygon(region.size(), cost, shape)
                                                   : clip_ears(region.size(), cost, shape);
      for (const auto& t : triangles) whole.triangles.push_back({region[t[0]], region[t[1]], region[t[2]]});
    }

    // Flatten; split along a ruling (or any inner edge) where the outline overlaps itself.
    std::vector<Piece> pending{whole};
    while (!pending.empty()) {
      Piece piece = std::move(pending.back());
      pending.pop_back();
      const std::size_t n = piece.members.size();
      std::unordered_map<std::size_t, Index> local;
      for (std::size_t k = 0; k < n; ++k) local.emplace(piece.members[k], static_cast<Index>(k));
      Strip strip;
      strip.patch = p;
      std::vector<Eigen::Vector3d> x(n);
      for (std::size_t k = 0; k < n; ++k) {
        strip.points.push_back(cycle.points[piece.members[k]].point);
        x[k] = result.points[strip.points.back()];
        strip.outline.push_back(static_cast<Index>(k));
        const Index cut = piece.cut_arc[k];
        strip.outline_arc.push_back(cut != none ? cut : cycle.points[piece.members[k]].arc);
      }
      for (const auto& t : piece.triangles) strip.triangles.push_back({local.at(t[0]), local.at(t[1]), local.at(t[2])});
      for (const auto& c : piece.chords) strip.rulings.push_back({local.at(c[0]), local.at(c[1])});
      if (!unfold(x, strip.triangles, strip.flat))
        throw fabcore::NumericalError("strips: the triangles of patch " + std::to_string(p) +
                                      " do not form one strip; it cannot be flattened");
      if (internal::is_simple_polygon(strip.flat) || piece.triangles.size() < 2) {
        result.strips.push_back(std::move(strip));
        continue;
      }
      // The cut: the ruling nearest the middle of the piece's members, else the inner edge
      // that splits its triangles most evenly.
      std::vector<std::array<std::size_t, 2>> cuts = piece.chords;
      if (cuts.empty()) {
        std::map<std::uint64_t, int> edges;
        for (const auto& t : piece.triangles)
          for (int i = 0; i < 3; ++i) ++edges[undirected(static_cast<Index>(t[i]), static_cast<Index>(t[(i + 1) % 3]))];
        for (const auto& [key, uses] : edges)
          if (uses == 2) cuts.push_back({static_cast<std::size_t>(key >> 32), static_cast<std::size_t>(key & 0xffffffffu)});
      }
      std::size_t best = 0;
      double best_balance = std::numeric_limits<double>::infinity();
      for (std::size_t c = 0; c < cuts.size(); ++c) {
        const std::size_t i = local.at(cuts[c][0]), j = local.at(cuts[c][1]);
        const double balance = std::abs(static_cast<double>(std::max(i, j) - std::min(i, j)) - 0.5 * static_cast<double>(n));
        if (balance < best_balance) {
          best_balance = balance;
          best = c;
        }
      }
      if (cuts.empty()) throw fabcore::NumericalError("strips: patch " + std::to_string(p) + " overlaps itself when unfolded and has no edge to split it along");
      const std::size_t i = std::min(local.at(cuts[best][0]), local.at(cuts[best][1]));
      const std::size_t j = std::max(local.at(cuts[best][0]), local.at(cuts[best][1]));
      const Index cut_arc = next_cut++;
      Piece a, b;
      for (std::size_t k = i; k <= j; ++k) {
        a.members.push_back(piece.members[k]);
        a.cut_arc.push_back(k == j ? cut_arc : piece.cut_arc[k]);
      }
      for (std::size_t k = j; k != i; k = (k + 1) % n) {
        b.members.push_back(piece.members[k]);
        b.cut_arc.push_back(piece.cut_arc[k]);
      }
      b.members.push_back(piece.members[i]);
      b.cut_arc.push_back(cut_arc);
      auto inside = [](const std::vector<std::size_t>& members, std::size_t v) {
        return std::find(members.begin(), members.end(), v) != members.end();
      };
      for (const auto& t : piece.triangles) {
        const bool in_a = inside(a.members, t[0]) && inside(a.members, t[1]) && inside(a.members, t[2]);
        (in_a ? a : b).triangles.push_back(t);
      }
      for (std::size_t c = 0; c < piece.chords.size(); ++c) {
        const auto& chord = piece.chords[c];
        if (chord == cuts[best]) continue;
        (inside(a.members, chord[0]) && inside(a.members, chord[1]) ? a : b).chords.push_back(chord);
      }
      ++result.splits;
      pending.push_back(std::move(a));
      pending.push_back(std::move(b));
    }
  }
  return result;
}

StripChecks check_strips(const StripSet& set) {
  StripChecks checks;
  checks.developable = true;
  checks.bijective = true;
  checks.watertight = true;
  // Directed edge between shared points -> the arcs of its uses. One 3D edge may carry two
  // seams (a patch glued to itself, split along a ruling that runs beside its own seam): it
  // is closed when used each way on the same arcs, so that the labels match across it.
  std::unordered_map<std::uint64_t, std::vector<Index>> seam_edges;
  for (const Strip& strip : set.strips) {
    std::unordered_map<std::uint64_t, int> uses;
    for (const auto& t : strip.triangles) {
      for (int i = 0; i < 3; ++i) {
        const Index a = t[i], b = t[(i + 1) % 3];
        ++uses[undirected(a, b)];
        const double l3 = (set.points[strip.points[a]] - set.points[strip.points[b]]).norm();
        const double l2 = (strip.flat[a] - strip.flat[b]).norm();
        checks.isometric_error = std::max(checks.isometric_error, l3 > 0.0 ? std::abs(l3 - l2) / l3 : 0.0);
      }
      if (!(cross2(strip.flat[t[1]] - strip.flat[t[0]], strip.flat[t[2]] - strip.flat[t[0]]) > 0.0)) checks.bijective = false;
    }
    std::vector<std::uint8_t> on_boundary(strip.points.size(), 0);
    std::size_t boundary_edges = 0;
    for (const auto& [key, n] : uses)
      if (n == 1) {
        ++boundary_edges;
        on_boundary[key >> 32] = on_boundary[key & 0xffffffffu] = 1;
      } else if (n != 2) {
        checks.developable = false;
      }
    const long euler = static_cast<long>(strip.points.size()) - static_cast<long>(uses.size()) +
                       static_cast<long>(strip.triangles.size());
    if (euler != 1 || boundary_edges != strip.outline.size()) checks.developable = false;
    for (std::uint8_t b : on_boundary)
      if (!b) checks.developable = false;
    std::vector<Eigen::Vector2d> outline;
    for (Index v : strip.outline) outline.push_back(strip.flat[v]);
    if (!internal::is_simple_polygon(outline)) checks.bijective = false;
    for (std::size_t k = 0; k < strip.outline.size(); ++k) {
      if (strip.outline_arc[k] == none) continue;
      const Index a = strip.points[strip.outline[k]], b = strip.points[strip.outline[(k + 1) % strip.outline.size()]];
      seam_edges[directed(a, b)].push_back(strip.outline_arc[k]);
      checks.seam_length += 0.5 * (set.points[a] - set.points[b]).norm();
    }
  }
  for (auto& entry : seam_edges) std::sort(entry.second.begin(), entry.second.end());
  for (const auto& [key, arcs] : seam_edges) {
    const auto twin = seam_edges.find((key << 32) | (key >> 32));
    if (twin == seam_edges.end() || twin->second != arcs) checks.watertight = false;
  }
  return checks;
}

namespace {

void append_strip(const StripSet& set, const Strip& strip, TriangleSoup& soup) {
  const Index base = static_cast<Index>(soup.positions.size());
  for (Index v : strip.points) soup.positions.push_back(set.points[v]);
  for (const auto& t : strip.triangles) soup.triangles.push_back({base + t[0], base + t[1], base + t[2]});
}

}  // namespace

TriangleSoup strips_soup(const StripSet& set) {
  TriangleSoup soup;
  for (const Strip& strip : set.strips) append_strip(set, strip, soup);
  return soup;
}

TriangleSoup strip_soup(const StripSet& set, const Strip& strip) {
  TriangleSoup soup;
  append_strip(set, strip, soup);
  return soup;
}

}  // namespace devfab
