// A patch's model (see patches.h): its flattening, the candidate families of ruling lines
// in the plane (thesis 4.2.3.1, figures 4.4 and 4.5), the straightest one in 3D (4.2.3.2),
// and the patch refined along the kept lines (4.2.3.3), each line embedded by splitting
// the edges whose ends lie on opposite sides of it.
#include "devfab/patches.h"

#include "patches/parametrisation_internal.h"

#include "fabcore/constants.h"
#include "fabcore/error.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>
#include <unordered_set>

namespace devfab {
namespace {

using Vector2 = Eigen::Vector2d;

struct Line {
  Vector2 point, direction;  // direction unit
};

struct Family {
  std::string name;
  std::vector<Line> lines;
};

Vector2 normal_of(const Vector2& d) { return Vector2(-d.y(), d.x()); }

// Extent of the polygon along the unit vector `axis` measured from `origin`.
std::pair<double, double> extent(const std::vector<Vector2>& polygon, const Vector2& origin, const Vector2& axis) {
  double low = std::numeric_limits<double>::infinity(), high = -low;
  for (const Vector2& p : polygon) {
    const double s = axis.dot(p - origin);
    low = std::min(low, s);
    high = std::max(high, s);
  }
  return {low, high};
}

// Lines of direction d spread across the polygon, `spacing` apart.
std::vector<Line> parallel_lines(const std::vector<Vector2>& polygon, const Vector2& d, double spacing) {
  const Vector2 m = normal_of(d);
  const auto [low, high] = extent(polygon, Vector2::Zero(), m);
  const int count = std::max(1, static_cast<int>(std::lround((high - low) / spacing)));
  std::vector<Line> lines;
  for (int k = 0; k < count; ++k) lines.push_back({(low + (k + 0.5) * (high - low) / count) * m, d});
  return lines;
}

// Copies of `line` shifted by multiples of `spacing` along the unit normal `away` while
// they still meet the polygon.
void add_parallel_copies(std::vector<Line>& lines, const Line& line, const Vector2& away,
                         const std::vector<Vector2>& polygon, double spacing, bool at_front) {
  const double reach = extent(polygon, line.point, away).second;
  std::vector<Line> copies;
  for (double shift = spacing; shift < reach; shift += spacing) copies.push_back({line.point + shift * away, line.direction});
  if (at_front) {
    std::reverse(copies.begin(), copies.end());
    lines.insert(lines.begin(), copies.begin(), copies.end());
  } else {
    lines.insert(lines.end(), copies.begin(), copies.end());
  }
}

// Segments sweeping from side i (corners i, i + 1) to side j (corners j, j + 1): the t-th
// joins the point at t along side i to the point at t along side j run backwards, for t
// inside (0, 1); beyond them, parallel copies of the first and the last.
Family sweep(const std::vector<Vector2>& corner, std::size_t i, std::size_t j, const std::vector<Vector2>& polygon,
             double spacing) {
  const std::size_t n = corner.size();
  const Vector2 a0 = corner[i], a1 = corner[(i + 1) % n], b0 = corner[(j + 1) % n], b1 = corner[j];
  const double span = std::max((a1 - a0).norm(), (b1 - b0).norm());
  const int count = std::max(1, static_cast<int>(std::lround(span / spacing)));
  Family family;
  family.name = "sweep " + std::to_string(i) + "-" + std::to_string(j);
  for (int k = 0; k < count; ++k) {
    const double t = (k + 0.5) / count;
    const Vector2 a = a0 + t * (a1 - a0), b = b0 + t * (b1 - b0);
    if (!((b - a).norm() > 1e-12 * spacing)) continue;
    family.lines.push_back({a, (b - a).normalized()});
  }
  if (family.lines.empty()) return family;
  const Line first = family.lines.front(), last = family.lines.back();
  Vector2 away_first = normal_of(first.direction), away_last = normal_of(last.direction);
  if (family.lines.size() > 1) {
    if (away_first.dot(last.point - first.point) > 0.0) away_first = -away_first;
    if (away_last.dot(first.point - last.point) > 0.0) away_last = -away_last;
  } else {
    away_last = -away_first;
  }
  add_parallel_copies(family.lines, first, away_first, polygon, spacing, true);
  add_parallel_copies(family.lines, last, away_last, polygon, spacing, false);
  return family;
}

// Lines from the corner `apex` to points along side i, then on at the same angular step
// while they still point into the patch.
Family fan(const std::vector<Vector2>& corner, std::size_t i, std::size_t apex_index,
           const std::vector<Vector2>& polygon, double spacing) {
  const std::size_t n = corner.size();
  const Vector2 apex = corner[apex_index], a0 = corner[i], a1 = corner[(i + 1) % n];
  Family family;
  family.name = "fan " + std::to_string(i) + "-" + std::to_string(apex_index);
  const int count = std::max(1, static_cast<int>(std::lround((a1 - a0).norm() / spacing)));
  const Vector2 middle = 0.5 * (a0 + a1) - apex;
  if (!(middle.norm() > 0.0)) return family;
  const double reference = std::atan2(middle.y(), middle.x());
  auto angle_of = [&](const Vector2& v) { return std::remainder(std::atan2(v.y(), v.x()) - reference, 2.0 * fabcore::pi); };
  std::vector<double> angles;
  for (int k = 0; k < count; ++k) {
    const Vector2 target = a0 + ((k + 0.5) / count) * (a1 - a0) - apex;
    if (target.norm() > 0.0) angles.push_back(angle_of(target));
  }
  if (angles.empty()) return family;
  std::sort(angles.begin(), angles.end());
  double low = std::numeric_limits<double>::infinity(), high = -low;
  for (const Vector2& p : polygon) {
    if (!((p - apex).norm() > 1e-9 * spacing)) continue;
    const double a = angle_of(p - apex);
    low = std::min(low, a);
    high = std::max(high, a);
  }
  const double step = angles.size() > 1 ? (angles.back() - angles.front()) / (angles.size() - 1)
                                        : spacing / std::max(middle.norm(), spacing);
  // A side seen edge-on from the apex (its corners and the apex in a line, as on a
  // polyhedron's face) gives lines that all but coincide, and stepping on at that angle
  // across the patch would make millions of them: no family, when neighbouring lines are
  // closer than a twentieth of the spacing even where they are farthest apart.
  double reach = 0.0;
  for (const Vector2& p : polygon) reach = std::max(reach, (p - apex).norm());
  if (!(step * reach >= 0.05 * spacing)) return {};
  std::vector<double> all;
  for (double a = angles.front() - step; a > low && step > 0.0; a -= step) all.push_back(a);
  std::reverse(all.begin(), all.end());
  all.insert(all.end(), angles.begin(), angles.end());
  for (double a = angles.back() + step; a < high && step > 0.0; a += step) all.push_back(a);
  for (double a : all) family.lines.push_back({apex, Vector2(std::cos(reference + a), std::sin(reference + a))});
  return family;
}

std::vector<Family> candidate_families(const std::vector<Vector2>& corner, const std::vector<Vector2>& polygon,
                                       double spacing, int regular_directions) {
  const std::size_t n = corner.size();
  std::vector<Family> families;
  if (n >= 3) {
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 2; j < n; ++j) {
        if ((j + 1) % n == i) continue;  // adjacent across the start
        families.push_back(sweep(corner, i, j, polygon, spacing));
      }
    if (n % 2 == 1)
      for (std::size_t i = 0; i < n; ++i) families.push_back(fan(corner, i, (i + (n + 1) / 2) % n, polygon, spacing));
  } else if (n == 2 && (corner[1] - corner[0]).norm() > 0.0) {
    const Vector2 d = (corner[1] - corner[0]).normalized();
    families.push_back({"along corners", parallel_lines(polygon, d, spacing)});
    families.push_back({"across corners", parallel_lines(polygon, normal_of(d), spacing)});
  } else {
    for (int k = 0; k < regular_directions; ++k) {
      const double angle = fabcore::pi * k / regular_directions;
      families.push_back({"direction " + std::to_string(static_cast<int>(std::lround(angle * 180.0 / fabcore::pi))),
                          parallel_lines(polygon, Vector2(std::cos(angle), std::sin(angle)), spacing)});
    }
  }
  std::vector<Family> kept;
  for (auto& family : families)
    if (!family.lines.empty()) kept.push_back(std::move(family));
  return kept;
}

Vector2 reflected(const Vector2& p) { return Vector2(p.x(), -p.y()); }

// The family made exactly symmetric under (u, v) -> (u, -v), or empty when the reflection
// does not map it onto itself: each line's image must be a line of the family (within a
// millionth of the spacing); the image of a line then replaces its partner, and a line that
// is its own image is put exactly on the u axis or across it.
Family symmetric_family(const Family& family, double spacing) {
  const double tolerance = 1e-6 * spacing;
  const std::size_t n = family.lines.size();
  std::vector<std::size_t> partner(n, n);
  for (std::size_t i = 0; i < n; ++i) {
    const Line image{reflected(family.lines[i].point), reflected(family.lines[i].direction)};
    for (std::size_t j = 0; j < n && partner[i] == n; ++j) {
      const Line& other = family.lines[j];
      const double cross = image.direction.x() * other.direction.y() - image.direction.y() * other.direction.x();
      if (std::abs(cross) <= 1e-9 && std::abs(normal_of(other.direction).dot(image.point - other.point)) <= tolerance)
        partner[i] = j;
    }
    if (partner[i] == n) return {};
  }
  Family result{family.name + " (symmetric)", family.lines};
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = partner[i];
    Line& line = result.lines[i];
    if (j == i) {
      if (std::abs(line.direction.x()) >= std::abs(line.direction.y())) {  // the axis itself
        line.point = Vector2(line.point.x(), 0.0);
        line.direction = Vector2(line.direction.x() > 0.0 ? 1.0 : -1.0, 0.0);
      } else {  // across the axis
        line.point = Vector2(line.point.x() - line.point.y() * line.direction.x() / line.direction.y(), 0.0);
        line.direction = Vector2(0.0, line.direction.y() > 0.0 ? 1.0 : -1.0);
      }
    } else if (j > i) {
      result.lines[j] = {reflected(line.point), reflected(line.direction)};
    }
  }
  return result;
}

// The families of `candidates` that the reflection (u, v) -> (u, -v) maps onto themselves,
// and lines across and along the u axis (the mirror plane) besides, each made exactly
// symmetric.
std::vector<Family> symmetric_families(std::vector<Family> candidates, const std::vector<Vector2>& polygon,
                                       double spacing) {
  candidates.push_back({"across the plane", parallel_lines(polygon, Vector2(0.0, 1.0), spacing)});
  candidates.push_back({"along the plane", parallel_lines(polygon, Vector2(1.0, 0.0), spacing)});
  std::vector<Family> kept;
  for (const Family& family : candidates) {
    Family symmetric = symmetric_family(family, spacing);
    if (!symmetric.lines.empty()) kept.push_back(std::move(symmetric));
  }
  return kept;
}

// Which triangle of the flattened patch holds a point: a uniform grid of the triangles'
// bounding boxes.
class PlanarLocator {
public:
  PlanarLocator(const std::vector<Vector2>& uv, const std::vector<std::array<Index, 3>>& triangles, double cell)
      : uv_(uv), triangles_(triangles) {
    low_ = Vector2::Constant(std::numeric_limits<double>::infinity());
    Vector2 high = -low_;
    for (const Vector2& p : uv) {
      low_ = low_.cwiseMin(p);
      high = high.cwiseMax(p);
    }
    const Vector2 size = high - low_;
    cell_ = std::max({cell, size.x() / 512.0, size.y() / 512.0, 1e-300});
    columns_ = std::max(1, static_cast<int>(std::ceil(size.x() / cell_)) + 1);
    rows_ = std::max(1, static_cast<int>(std::ceil(size.y() / cell_)) + 1);
    offsets_.assign(static_cast<std::size_t>(columns_) * rows_ + 1, 0);
    auto each_cell = [&](Index t, auto visit) {
      Vector2 a = uv[triangles[t][0]], b = a;
      for (int i = 1; i < 3; ++i) {
        a = a.cwiseMin(uv[triangles[t][i]]);
        b = b.cwiseMax(uv[triangles[t][i]]);
      }
      const int x0 = column(a.x()), x1 = column(b.x()), y0 = row(a.y()), y1 = row(b.y());
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) visit(static_cast<std::size_t>(y) * columns_ + x);
    };
    for (Index t = 0; t < triangles.size(); ++t) each_cell(t, [&](std::size_t c) { ++offsets_[c + 1]; });
    for (std::size_t c = 0; c + 1 < offsets_.size(); ++c) offsets_[c + 1] += offsets_[c];
    entries_.resize(offsets_.back());
    std::vector<Index> fill(offsets_.begin(), offsets_.end() - 1);
    for (Index t = 0; t < triangles.size(); ++t) each_cell(t, [&](std::size_t c) { entries_[fill[c]++] = t; });
  }

  bool locate(const Vector2& p, Index& triangle, Eigen::Vector3d& weights) const {
    const int x = column(p.x()), y = row(p.y());
    if (p.x() < low_.x() || p.y() < low_.y() || x >= columns_ || y >= rows_) return false;
    const std::size_t c = static_cast<std::size_t>(y) * columns_ + x;
    for (Index k = offsets_[c]; k < offsets_[c + 1]; ++k) {
      const Index t = entries_[k];
      const Vector2 a = uv_[triangles_[t][0]], u = uv_[triangles_[t][1]] - a, v = uv_[triangles_[t][2]] - a, w = p - a;
      const double determinant = u.x() * v.y() - u.y() * v.x();
      if (!(std::abs(determinant) > 0.0)) continue;
      const double beta = (w.x() * v.y() - w.y() * v.x()) / determinant;
      const double gamma = (u.x() * w.y() - u.y() * w.x()) / determinant;
      const double tolerance = -1e-12;
      if (beta >= tolerance && gamma >= tolerance && 1.0 - beta - gamma >= tolerance) {
        triangle = t;
        weights = Eigen::Vector3d(1.0 - beta - gamma, beta, gamma);
        return true;
      }
    }
    return false;
  }

private:
  int column(double x) const { return std::clamp(static_cast<int>((x - low_.x()) / cell_), 0, columns_ - 1); }
  int row(double y) const { return std::clamp(static_cast<int>((y - low_.y()) / cell_), 0, rows_ - 1); }
  const std::vector<Vector2>& uv_;
  const std::vector<std::array<Index, 3>>& triangles_;
  Vector2 low_;
  double cell_ = 1.0;
  int columns_ = 1, rows_ = 1;
  std::vector<Index> offsets_, entries_;
};

// How far the family's lines are from straight in 3D (thesis 4.2.3.2): each line sampled
// in the plane, the samples mapped to 3D, and for each run of samples inside the patch the
// largest distance from the chord between its ends (its sagitta), the most the morph has to
// move a ruling. The family's score is its largest sagitta. The thesis averages the cross
// products of consecutive sub-segments instead: with unit sub-segments that is the turning
// per length, blind to how long a line is, and it prefers long rulings around a large radius
// (a torus's outer equator) to short ones across a small one, which the morph cannot
// straighten within any useful bound.
double largest_sagitta(const Family& family, const PlanarLocator& locator, const std::vector<Vector2>& polygon,
                       const std::vector<Eigen::Vector3d>& positions,
                       const std::vector<std::array<Index, 3>>& triangles, double step) {
  double largest = -1.0;
  std::vector<Eigen::Vector3d> run;
  auto close_run = [&]() {
    if (run.size() >= 3) {
      const Eigen::Vector3d a = run.front(), chord = run.back() - run.front();
      const double length = chord.norm();
      for (const Eigen::Vector3d& p : run) {
        const Eigen::Vector3d offset = p - a;
        const double along = length > 0.0 ? offset.dot(chord) / length : 0.0;
        largest = std::max(largest, std::sqrt(std::max(0.0, offset.squaredNorm() - along * along)));
      }
    } else if (!run.empty()) {
      largest = std::max(largest, 0.0);
    }
    run.clear();
  };
  for (const Line& line : family.lines) {
    const auto [low, high] = extent(polygon, line.point, line.direction);
    for (double s = low; s <= high; s += step) {
      Index t = 0;
      Eigen::Vector3d w;
      if (!locator.locate(line.point + s * line.direction, t, w)) {
        close_run();
        continue;
      }
      run.push_back(w[0] * positions[triangles[t][0]] + w[1] * positions[triangles[t][1]] +
                    w[2] * positions[triangles[t][2]]);
    }
    close_run();
  }
  return largest >= 0.0 ? largest : std::numeric_limits<double>::infinity();
}

std::uint64_t undirected(Index a, Index b) {
  return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | static_cast<std::uint64_t>(std::max(a, b));
}

// The patch refined line by line.
class Refiner {
public:
  Refiner(PatchModel& model, const Patch& patch, double snap) : model_(model), snap_(snap) {
    for (Index t = 0; t < patch.triangles.size(); ++t)
      for (int i = 0; i < 3; ++i) base_edges_.insert(undirected(patch.triangles[t][i], patch.triangles[t][(i + 1) % 3]));
    base_count_ = static_cast<Index>(patch.vertex_origin.size());
  }

  void cut(const Line& line, Index line_index) {
    const Vector2 normal = normal_of(line.direction);
    const std::size_t vertex_count = model_.uv.size();
    side_.resize(vertex_count);
    offset_.resize(vertex_count);
    for (std::size_t v = 0; v < vertex_count; ++v) {
      const double f = normal.dot(model_.uv[v] - line.point);
      offset_[v] = f;
      side_[v] = std::abs(f) < snap_ ? 0 : (f > 0.0 ? 1 : -1);
    }
    splits_.clear();
    std::vector<std::array<Index, 3>> triangles;
    std::vector<Index> bases;
    triangles.reserve(model_.triangles.size() + 64);
    for (std::size_t t = 0; t < model_.triangles.size(); ++t) {
      const auto tri = model_.triangles[t];
      const Index base = model_.triangle_base[t];
      int crossing[3];
      int crossings = 0;
      for (int i = 0; i < 3; ++i) {
        crossing[i] = side_[tri[i]] * side_[tri[(i + 1) % 3]] < 0;
        crossings += crossing[i];
      }
      auto emit = [&](Index a, Index b, Index c) {
        triangles.push_back({a, b, c});
        bases.push_back(base);
      };
      if (crossings == 0) {
        emit(tri[0], tri[1], tri[2]);
      } else if (crossings == 1) {
        int i = 0;
        while (!crossing[i]) ++i;
        const Index x = tri[i], y = tri[(i + 1) % 3], z = tri[(i + 2) % 3];
        const Index p = split(x, y);
        emit(x, p, z);
        emit(p, y, z);
      } else {
        // The corner alone on its side: the edges before and after it cross.
        int i = 0;
        while (!(crossing[i] && crossing[(i + 2) % 3])) ++i;
        const Index a = tri[i], b = tri[(i + 1) % 3], c = tri[(i + 2) % 3];
        const Index p = split(a, b), q = split(c, a);
        emit(a, p, q);
        if ((model_.uv[p] - model_.uv[c]).squaredNorm() <= (model_.uv[b] - model_.uv[q]).squaredNorm()) {
          emit(p, b, c);
          emit(p, c, q);
        } else {
          emit(p, b, q);
          emit(b, c, q);
        }
      }
    }
    model_.triangles.swap(triangles);
    model_.triangle_base.swap(bases);
    collect_rulings(line, line_index);
  }

private:
  // The new vertex where edge (x, y) crosses the line (one per edge, whichever triangle asks).
  Index split(Index x, Index y) {
    const std::uint64_t key = undirected(x, y);
    const auto found = splits_.find(key);
    if (found != splits_.end()) return found->second;
    const Index a = std::min(x, y), b = std::max(x, y);
    const double s = offset_[a] / (offset_[a] - offset_[b]);
    const Index v = static_cast<Index>(model_.uv.size());
    model_.uv.push_back(model_.uv[a] + s * (model_.uv[b] - model_.uv[a]));
    model_.positions.push_back(model_.positions[a] + s * (model_.positions[b] - model_.positions[a]));
    model_.split_ends.push_back({a, b});
    model_.split_t.push_back(s);
    model_.base_vertex.push_back(invalid_index);
    std::array<Index, 2> ends{invalid_index, invalid_index};
    double t = 0.0;
    double ta = 0.0, tb = 0.0;
    if (on_base_edge(a, b, ends, ta, tb)) t = ta + s * (tb - ta);
    model_.edge_ends.push_back(ends);
    model_.edge_t.push_back(t);
    side_.push_back(0);
    offset_.push_back(0.0);
    splits_.emplace(key, v);
    // A ruling already along this edge gets the new vertex between its two.
    const auto along = ruling_edges_.find(key);
    if (along != ruling_edges_.end()) {
      auto& chain = model_.rulings[along->second];
      for (std::size_t k = 0; k + 1 < chain.size(); ++k)
        if (undirected(chain[k], chain[k + 1]) == key) {
          chain.insert(chain.begin() + static_cast<long>(k) + 1, v);
          break;
        }
      const Index ruling = along->second;
      ruling_edges_.erase(along);
      ruling_edges_[undirected(a, v)] = ruling;
      ruling_edges_[undirected(v, b)] = ruling;
    }
    return v;
  }

  // Whether model edge (a, b) lies on an edge of the patch, and where its ends are along it.
  bool on_base_edge(Index a, Index b, std::array<Index, 2>& ends, double& ta, double& tb) const {
    const bool a_base = a < base_count_, b_base = b < base_count_;
    if (a_base && b_base) {
      if (base_edges_.count(undirected(a, b)) == 0) return false;
      ends = {a, b};
      ta = 0.0;
      tb = 1.0;
      return true;
    }
    if (a_base || b_base) {
      const Index corner = a_base ? a : b, point = a_base ? b : a;
      const auto& e = model_.edge_ends[point];
      if (e[0] == invalid_index || (e[0] != corner && e[1] != corner)) return false;
      ends = e;
      const double tc = e[0] == corner ? 0.0 : 1.0;
      ta = a_base ? tc : model_.edge_t[a];
      tb = a_base ? model_.edge_t[b] : tc;
      return true;
    }
    const auto& ea = model_.edge_ends[a];
    const auto& eb = model_.edge_ends[b];
    if (ea[0] == invalid_index || ea != eb) return false;
    ends = ea;
    ta = model_.edge_t[a];
    tb = model_.edge_t[b];
    return true;
  }

  // The vertices on the line, in order along it, joined into chains where an edge joins
  // neighbours.
  void collect_rulings(const Line& line, Index line_index) {
    std::vector<std::pair<double, Index>> on_line;
    for (Index v = 0; v < model_.uv.size(); ++v)
      if (side_[v] == 0) on_line.emplace_back(line.direction.dot(model_.uv[v] - line.point), v);
    if (on_line.size() < 2) return;
    std::sort(on_line.begin(), on_line.end());
    // The edges between vertices on the line (the only ones the chains ask about).
    std::unordered_set<std::uint64_t> edges;
    for (const auto& t : model_.triangles)
      for (int i = 0; i < 3; ++i)
        if (side_[t[i]] == 0 && side_[t[(i + 1) % 3]] == 0) edges.insert(undirected(t[i], t[(i + 1) % 3]));
    std::vector<Index> chain{on_line.front().second};
    auto finish = [&]() {
      if (chain.size() >= 2) {
        const Index ruling = static_cast<Index>(model_.rulings.size());
        for (std::size_t k = 0; k + 1 < chain.size(); ++k) ruling_edges_[undirected(chain[k], chain[k + 1])] = ruling;
        model_.rulings.push_back(chain);
        model_.ruling_line.push_back(line_index);
      }
      chain.clear();
    };
    for (std::size_t k = 1; k < on_line.size(); ++k) {
      if (edges.count(undirected(chain.back(), on_line[k].second)) == 0) finish();
      chain.push_back(on_line[k].second);
    }
    finish();
  }

  PatchModel& model_;
  double snap_;
  Index base_count_ = 0;
  std::unordered_set<std::uint64_t> base_edges_;
  std::unordered_map<std::uint64_t, Index> splits_, ruling_edges_;
  std::vector<int> side_;
  std::vector<double> offset_;
};

double mean_edge_length(const std::vector<Vector2>& uv, const std::vector<std::array<Index, 3>>& triangles) {
  double total = 0.0;
  for (const auto& t : triangles)
    for (int i = 0; i < 3; ++i) total += (uv[t[(i + 1) % 3]] - uv[t[i]]).norm();
  return triangles.empty() ? 0.0 : total / (3.0 * triangles.size());
}

// The boundary of the model from corner to corner.
void collect_sides(PatchModel& model, const Patch& patch) {
  std::unordered_set<std::uint64_t> half_edges;
  auto directed = [](Index a, Index b) { return (static_cast<std::uint64_t>(a) << 32) | b; };
  for (const auto& t : model.triangles)
    for (int i = 0; i < 3; ++i) half_edges.insert(directed(t[i], t[(i + 1) % 3]));
  std::vector<Index> next(model.uv.size(), invalid_index);
  for (const auto& t : model.triangles)
    for (int i = 0; i < 3; ++i)
      if (half_edges.count(directed(t[(i + 1) % 3], t[i])) == 0) next[t[i]] = t[(i + 1) % 3];
  const auto& loop = patch.boundary_loops.front();
  const Index start = loop[patch.corners.empty() ? 0 : patch.corners.front()];
  std::vector<std::uint8_t> is_corner(model.uv.size(), 0);
  for (std::size_t k : patch.corners) is_corner[loop[k]] = 1;
  Index v = start;
  std::size_t guard = 0;
  do {
    model.boundary.push_back(v);
    v = next[v];
  } while (v != invalid_index && v != start && ++guard < model.uv.size());
  if (patch.corners.empty()) {
    std::vector<Index> side = model.boundary;
    side.push_back(start);
    model.sides.push_back(side);
    return;
  }
  std::vector<Index> side{start};
  for (std::size_t k = 1; k <= model.boundary.size(); ++k) {
    const Index u = model.boundary[k % model.boundary.size()];
    side.push_back(u);
    if (is_corner[u]) {
      model.sides.push_back(side);
      side.assign(1, u);
    }
  }
}

}  // namespace

PatchModel model_patch(const Patch& patch, const std::vector<Eigen::Vector3d>& local_positions,
                       const RulingOptions& options) {
  PatchModel model;
  model.family = "none";
  if (!patch.disk || patch.boundary_loops.empty()) return model;
  std::vector<Vector2> uv;
  if (!internal::conformal_map(local_positions, patch.triangles, uv)) {
    model.family = "no parametrisation";
    return model;
  }
  internal::as_rigid_as_possible(local_positions, patch.triangles, uv, options.arap_iterations);
  return rule_patch(patch, local_positions, uv, options);
}

PatchModel rule_patch(const Patch& patch, const std::vector<Eigen::Vector3d>& local_positions,
                      const std::vector<Eigen::Vector2d>& uv, const RulingOptions& options, const RulingChoice& choice) {
  PatchModel model;
  model.family = "none";
  if (!patch.disk || patch.boundary_loops.empty()) return model;
  if (uv.size() != local_positions.size())
    throw fabcore::InputError("rule_patch: " + std::to_string(uv.size()) + " flattened points for a patch of " +
                              std::to_string(local_positions.size()) + " vertices");
  std::vector<Vector2> polygon;
  for (Index v : patch.boundary_loops.front()) polygon.push_back(uv[v]);
  model.simple = internal::is_simple_polygon(polygon);
  model.positions = local_positions;
  model.uv = uv;
  model.triangles = patch.triangles;
  const std::size_t base_count = local_positions.size();
  model.base_vertex.resize(base_count);
  for (Index v = 0; v < base_count; ++v) model.base_vertex[v] = v;
  model.edge_ends.assign(base_count, {invalid_index, invalid_index});
  model.split_ends.assign(base_count, {invalid_index, invalid_index});
  model.split_t.assign(base_count, 0.0);
  model.edge_t.assign(base_count, 0.0);
  model.triangle_base.resize(patch.triangles.size());
  for (Index t = 0; t < patch.triangles.size(); ++t) model.triangle_base[t] = t;
  if (!model.simple) {
    collect_sides(model, patch);
    return model;
  }

  const double edge = mean_edge_length(uv, patch.triangles);
  const double spacing = options.spacing > 0.0 ? options.spacing : 3.0 * edge;
  Family kept;
  if (choice.given) {
    kept.name = choice.family;
    for (const RulingLine& line : choice.lines) kept.lines.push_back({line.point, line.direction});
  } else {
    std::vector<Vector2> corners;
    for (std::size_t k : patch.corners) corners.push_back(uv[patch.boundary_loops.front()[k]]);
    std::vector<Family> families = candidate_families(corners, polygon, spacing, options.regular_directions);
    if (choice.symmetric) families = symmetric_families(std::move(families), polygon, spacing);
    const PlanarLocator locator(uv, patch.triangles, edge);
    const double step = spacing / std::max(1, options.straightness_samples);
    std::size_t best = 0;
    double best_score = std::numeric_limits<double>::infinity();
    for (std::size_t f = 0; f < families.size(); ++f) {
      const double score = largest_sagitta(families[f], locator, polygon, local_positions, patch.triangles, step);
      if (score < best_score) {
        best_score = score;
        best = f;
      }
    }
    if (families.empty() || !std::isfinite(best_score)) {
      model.family = "none";
      collect_sides(model, patch);
      return model;
    }
    kept = std::move(families[best]);
    model.sagitta = best_score;
  }
  model.family = kept.name;
  Refiner refiner(model, patch, 0.05 * edge);
  for (std::size_t l = 0; l < kept.lines.size(); ++l) {
    refiner.cut(kept.lines[l], static_cast<Index>(l));
    model.line_point.push_back(kept.lines[l].point);
    model.line_direction.push_back(kept.lines[l].direction);
  }
  collect_sides(model, patch);
  return model;
}

void place_model(PatchModel& model, const std::vector<Eigen::Vector3d>& local_positions) {
  const std::size_t count = model.positions.size();
  std::size_t base = 0;
  const bool whole = model.split_ends.size() == count && model.split_t.size() == count;
  while (whole && base < count && model.split_ends[base][0] == invalid_index) ++base;
  if (!whole || base != local_positions.size())
    throw fabcore::InputError("place_model: " + std::to_string(local_positions.size()) + " positions for a model of " +
                              std::to_string(base) + " patch vertices");
  for (std::size_t v = 0; v < count; ++v) {
    const auto& ends = model.split_ends[v];
    model.positions[v] = ends[0] == invalid_index
                             ? local_positions[v]
                             : model.positions[ends[0]] + model.split_t[v] * (model.positions[ends[1]] - model.positions[ends[0]]);
  }
}

}  // namespace devfab
