// Surface points and sites (see embedding.h and sites_internal.h): construction, snapping,
// the faces a site lies in, and the routing of a curve into sites that share faces.
#include "devfab/embedding.h"

#include "embedding/sites_internal.h"
#include "paths/diamonds_internal.h"
#include "paths/projection_internal.h"

#include "fabcore/error.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <string>
#include <utility>

namespace devfab {

Eigen::Vector3d point_position(const TriangleSurface& surface, const SurfacePoint& point) {
  const auto& t = surface.triangles[point.face];
  return point.weights[0] * surface.positions[t[0]] + point.weights[1] * surface.positions[t[1]] +
         point.weights[2] * surface.positions[t[2]];
}

SurfacePoint vertex_point(const TriangleSurface& surface, Index vertex) {
  SurfacePoint point;
  for (Index k = surface.ring_offsets[vertex]; k < surface.ring_offsets[vertex + 1]; ++k) {
    const Index f = surface.ring_faces[k];
    if (f == invalid_index) continue;
    point.face = f;
    for (int i = 0; i < 3; ++i) point.weights[i] = surface.triangles[f][i] == vertex ? 1.0 : 0.0;
    break;
  }
  return point;
}

SurfacePoint edge_point(const TriangleSurface& surface, Index edge, double t) {
  SurfacePoint point;
  point.face = surface.edge_faces[edge][0];
  const auto& ends = surface.edge_vertices[edge];
  for (int i = 0; i < 3; ++i) {
    const Index v = surface.triangles[point.face][i];
    point.weights[i] = v == ends[0] ? 1.0 - t : (v == ends[1] ? t : 0.0);
  }
  return point;
}

SurfacePoint face_point(const TriangleSurface& surface, Index face, const Eigen::Vector3d& position) {
  const auto& t = surface.triangles[face];
  const Eigen::Vector3d a = surface.positions[t[0]], b = surface.positions[t[1]], c = surface.positions[t[2]];
  const Eigen::Vector3d u = b - a, v = c - a, w = position - a;
  const double uu = u.dot(u), uv = u.dot(v), vv = v.dot(v), wu = w.dot(u), wv = w.dot(v);
  const double determinant = uu * vv - uv * uv;
  SurfacePoint point;
  point.face = face;
  if (!(determinant > 0.0)) {
    point.weights = Eigen::Vector3d(1.0, 0.0, 0.0);
    return point;
  }
  const double beta = (vv * wu - uv * wv) / determinant, gamma = (uu * wv - uv * wu) / determinant;
  Eigen::Vector3d weights(1.0 - beta - gamma, beta, gamma);
  weights = weights.cwiseMax(0.0);
  const double sum = weights.sum();
  point.weights = sum > 0.0 ? Eigen::Vector3d(weights / sum) : Eigen::Vector3d(1.0, 0.0, 0.0);
  return point;
}

std::vector<SurfacePoint> path_surface_points(const TriangleSurface& surface, const TracedPath& path) {
  const std::vector<Eigen::Vector3d> positions = path_points(surface, path);
  std::vector<SurfacePoint> points;
  points.reserve(positions.size());
  // path_points lists each vertex, with the crossing of a diamond step's middle edge before it.
  std::size_t next = 0;
  for (std::size_t i = 0; i < path.nodes.size(); ++i) {
    const Index v = path.vertex(i);
    if (i > 0) {
      Index w = invalid_index, x = invalid_index;
      if (internal::diamond_edge(surface, path.vertex(i - 1), v, w, x)) {
        Index edge = invalid_index;
        for (Index k = surface.ring_offsets[w]; k < surface.ring_offsets[w + 1]; ++k)
          if (surface.ring_vertices[k] == x) edge = surface.ring_edges[k];
        const Eigen::Vector3d& p = positions[next++];
        const auto& ends = surface.edge_vertices[edge];
        const Eigen::Vector3d side = surface.positions[ends[1]] - surface.positions[ends[0]];
        const double t = std::clamp((p - surface.positions[ends[0]]).dot(side) / side.squaredNorm(), 0.0, 1.0);
        points.push_back(edge_point(surface, edge, t));
      }
    }
    ++next;
    points.push_back(vertex_point(surface, v));
  }
  if (path.loop && points.size() > 1) points.pop_back();
  return points;
}

std::vector<SurfaceCurve> path_curves(const TriangleSurface& surface, const std::vector<TracedPath>& paths) {
  std::vector<SurfaceCurve> curves(paths.size());
  for (std::size_t i = 0; i < paths.size(); ++i) {
    curves[i].points = path_surface_points(surface, paths[i]);
    curves[i].closed = paths[i].loop;
    curves[i].path = static_cast<Index>(i);
  }
  return curves;
}

namespace internal {

bool same_site(const Site& a, const Site& b) {
  if (a.kind != b.kind || a.element != b.element) return false;
  if (a.kind == SiteKind::edge) return a.t == b.t;
  if (a.kind == SiteKind::face) return a.weights == b.weights;
  return true;
}

Site snap_point(const TriangleSurface& surface, const SurfacePoint& point, double snap) {
  if (point.face >= surface.num_faces() || !point.weights.allFinite())
    throw fabcore::InputError("embedding: a curve point lies on no face of the surface (face " +
                              std::to_string(point.face) + ")");
  Eigen::Vector3d w = point.weights.cwiseMax(0.0);
  const double sum = w.sum();
  w = sum > 0.0 ? Eigen::Vector3d(w / sum) : Eigen::Vector3d(1.0, 0.0, 0.0);
  int zeros = 0;
  for (int i = 0; i < 3; ++i)
    if (w[i] < snap || w[i] == 0.0) {
      w[i] = 0.0;
      ++zeros;
    }
  const auto& corners = surface.triangles[point.face];
  Site site;
  if (zeros >= 2) {
    int kept = 0;
    for (int i = 1; i < 3; ++i)
      if (w[i] > w[kept]) kept = i;
    site.kind = SiteKind::vertex;
    site.element = corners[kept];
    return site;
  }
  w /= w.sum();
  if (zeros == 1) {
    int gone = 0;
    while (w[gone] != 0.0) ++gone;
    const int j = (gone + 1) % 3, k = (gone + 2) % 3;
    const Index e = surface.face_edges[point.face][j];  // from corner j to corner k
    site.kind = SiteKind::edge;
    site.element = e;
    site.t = surface.edge_vertices[e][0] == corners[j] ? w[k] : w[j];
    return site;
  }
  site.kind = SiteKind::face;
  site.element = point.face;
  site.weights = w;
  return site;
}

Eigen::Vector3d site_position(const TriangleSurface& surface, const Site& site) {
  switch (site.kind) {
    case SiteKind::vertex: return surface.positions[site.element];
    case SiteKind::edge: {
      const auto& ends = surface.edge_vertices[site.element];
      return (1.0 - site.t) * surface.positions[ends[0]] + site.t * surface.positions[ends[1]];
    }
    case SiteKind::face: {
      const auto& t = surface.triangles[site.element];
      return site.weights[0] * surface.positions[t[0]] + site.weights[1] * surface.positions[t[1]] +
             site.weights[2] * surface.positions[t[2]];
    }
  }
  return Eigen::Vector3d::Zero();
}

void site_faces(const TriangleSurface& surface, const Site& site, std::vector<Index>& faces) {
  faces.clear();
  switch (site.kind) {
    case SiteKind::vertex:
      for (Index k = surface.ring_offsets[site.element]; k < surface.ring_offsets[site.element + 1]; ++k)
        if (surface.ring_faces[k] != invalid_index) faces.push_back(surface.ring_faces[k]);
      break;
    case SiteKind::edge:
      for (Index f : surface.edge_faces[site.element])
        if (f != invalid_index) faces.push_back(f);
      break;
    case SiteKind::face: faces.push_back(site.element); break;
  }
}

Eigen::Vector3d site_weights(const TriangleSurface& surface, const Site& site, Index face) {
  const auto& corners = surface.triangles[face];
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
  switch (site.kind) {
    case SiteKind::vertex:
      for (int i = 0; i < 3; ++i)
        if (corners[i] == site.element) w[i] = 1.0;
      break;
    case SiteKind::edge: {
      const auto& ends = surface.edge_vertices[site.element];
      for (int i = 0; i < 3; ++i) {
        if (corners[i] == ends[0]) w[i] = 1.0 - site.t;
        if (corners[i] == ends[1]) w[i] = site.t;
      }
      break;
    }
    case SiteKind::face: w = site.weights; break;
  }
  return w;
}

namespace {

// Edges a site lies on (ends included).
void site_edges(const TriangleSurface& surface, const Site& site, std::vector<Index>& edges) {
  edges.clear();
  if (site.kind == SiteKind::edge) edges.push_back(site.element);
  if (site.kind == SiteKind::vertex)
    for (Index k = surface.ring_offsets[site.element]; k < surface.ring_offsets[site.element + 1]; ++k)
      edges.push_back(surface.ring_edges[k]);
}

}  // namespace

Index common_edge(const TriangleSurface& surface, const Site& a, const Site& b) {
  std::vector<Index> first, second;
  site_edges(surface, a, first);
  site_edges(surface, b, second);
  for (Index e : first)
    if (std::find(second.begin(), second.end(), e) != second.end()) return e;
  return invalid_index;
}

Index common_face(const TriangleSurface& surface, const Site& a, const Site& b) {
  std::vector<Index> first, second;
  site_faces(surface, a, first);
  site_faces(surface, b, second);
  for (Index f : first)
    if (std::find(second.begin(), second.end(), f) != second.end()) return f;
  return invalid_index;
}

namespace {

// Joins curve points on the surface: routes from one site to the next through sites that
// share faces pairwise.
class Router {
public:
  Router(const TriangleSurface& surface, double snap, Index curve) : surface_(surface), snap_(snap), curve_(curve) {}

  // Appends the sites after `a` up to and including `b`.
  // The sites are taken by value: `a` is often the last entry of `out`.
  void connect(const Site a, const Site b, std::vector<Site>& out, int depth = 24) {
    if (same_site(a, b)) return;
    if (common_face(surface_, a, b) != invalid_index) {
      out.push_back(b);
      return;
    }
    if (depth == 0) return detour(a, b, out);
    Site crossing;
    if (crossing_between(a, b, crossing)) {
      out.push_back(crossing);
      out.push_back(b);
      return;
    }
    const Site middle = midpoint(a, b);
    if (same_site(middle, a) || same_site(middle, b)) {
      // The way passes a vertex both sites' faces hold.
      Site corner;
      if (!shared_corner(a, b, corner)) return detour(a, b, out);
      out.push_back(corner);
      out.push_back(b);
      return;
    }
    connect(a, middle, out, depth - 1);
    connect(middle, b, out, depth - 1);
  }

private:
  // Where the straight way cannot be followed (the halving keeps landing on another sheet
  // of a thin part, or on a fold), the way goes along the mesh edges: the shortest chain of
  // vertices from a corner of a's faces to a corner of b's faces.
  void detour(const Site& a, const Site& b, std::vector<Site>& out) {
    site_faces(surface_, a, faces_a_);
    site_faces(surface_, b, faces_b_);
    const Eigen::Vector3d pa = site_position(surface_, a);
    std::vector<std::uint8_t> target(surface_.num_vertices(), 0);
    for (Index g : faces_b_)
      for (Index w : surface_.triangles[g]) target[w] = 1;
    std::vector<double> distance(surface_.num_vertices(), std::numeric_limits<double>::infinity());
    std::vector<Index> previous(surface_.num_vertices(), invalid_index);
    using Entry = std::pair<double, Index>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
    for (Index f : faces_a_)
      for (Index v : surface_.triangles[f]) {
        const double d = (surface_.positions[v] - pa).norm();
        if (d < distance[v]) {
          distance[v] = d;
          queue.emplace(d, v);
        }
      }
    Index reached = invalid_index;
    while (!queue.empty()) {
      const auto [d, v] = queue.top();
      queue.pop();
      if (d > distance[v]) continue;
      if (target[v]) {
        reached = v;
        break;
      }
      for (Index k = surface_.ring_offsets[v]; k < surface_.ring_offsets[v + 1]; ++k) {
        const Index w = surface_.ring_vertices[k];
        const double dw = d + (surface_.positions[w] - surface_.positions[v]).norm();
        if (dw < distance[w]) {
          distance[w] = dw;
          previous[w] = v;
          queue.emplace(dw, w);
        }
      }
    }
    if (reached == invalid_index) fail();
    std::vector<Site> chain;
    for (Index v = reached; v != invalid_index; v = previous[v]) {
      Site corner;
      corner.kind = SiteKind::vertex;
      corner.element = v;
      chain.push_back(corner);
    }
    std::reverse(chain.begin(), chain.end());
    for (const Site& corner : chain)
      if (!same_site(corner, a) && !same_site(corner, b)) out.push_back(corner);
    out.push_back(b);
  }

  [[noreturn]] void fail() const {
    throw fabcore::NumericalError("embedding: curve " + std::to_string(curve_) +
                                  " has consecutive points that cannot be joined on the surface");
  }

  // Where the straight way from a (in face f) to b (in face g, across an edge of f) crosses
  // that edge, with g unfolded about it into the plane of f.
  bool crossing_between(const Site& a, const Site& b, Site& crossing) {
    site_faces(surface_, a, faces_a_);
    site_faces(surface_, b, faces_b_);
    for (Index f : faces_a_)
      for (Index g : faces_b_)
        for (int i = 0; i < 3; ++i) {
          const Index e = surface_.face_edges[f][i];
          const auto& sides = surface_.edge_faces[e];
          if (!((sides[0] == f && sides[1] == g) || (sides[0] == g && sides[1] == f))) continue;
          const auto& ends = surface_.edge_vertices[e];
          const Eigen::Vector3d p = surface_.positions[ends[0]], q = surface_.positions[ends[1]];
          const Eigen::Vector3d axis = (q - p).normalized();
          // In-plane coordinates: x along the edge, y across it (positive towards f's side).
          auto planar = [&](const Eigen::Vector3d& x, double side) {
            const Eigen::Vector3d d = x - p;
            const double along = d.dot(axis);
            const double across = (d - along * axis).norm();
            return Eigen::Vector2d(along, side * across);
          };
          const Eigen::Vector2d a2 = planar(site_position(surface_, a), 1.0);
          const Eigen::Vector2d b2 = planar(site_position(surface_, b), -1.0);
          if (!(a2.y() > 0.0 && b2.y() < 0.0)) continue;
          const double s = a2.y() / (a2.y() - b2.y());
          const double along = a2.x() + s * (b2.x() - a2.x());
          const double t = std::clamp(along / (q - p).norm(), 0.0, 1.0);
          crossing = snap_point(surface_, edge_point(surface_, e, t), snap_);
          if (same_site(crossing, a) || same_site(crossing, b)) continue;
          if (common_face(surface_, a, crossing) != invalid_index && common_face(surface_, crossing, b) != invalid_index)
            return true;
        }
    return false;
  }

  Site midpoint(const Site& a, const Site& b) {
    const Eigen::Vector3d pa = site_position(surface_, a), pb = site_position(surface_, b);
    site_faces(surface_, a, faces_a_);
    Index face = faces_a_.front();
    const Eigen::Vector3d middle = internal::closest_point_near(surface_, 0.5 * (pa + pb), pa, face, reached_);
    return snap_point(surface_, face_point(surface_, face, middle), snap_);
  }

  bool shared_corner(const Site& a, const Site& b, Site& corner) {
    site_faces(surface_, a, faces_a_);
    site_faces(surface_, b, faces_b_);
    for (Index f : faces_a_)
      for (Index v : surface_.triangles[f])
        for (Index g : faces_b_)
          for (Index w : surface_.triangles[g])
            if (v == w) {
              corner.kind = SiteKind::vertex;
              corner.element = v;
              if (!same_site(corner, a) && !same_site(corner, b)) return true;
            }
    return false;
  }

  const TriangleSurface& surface_;
  double snap_;
  Index curve_;
  std::vector<Index> faces_a_, faces_b_, reached_;
};

// Drops repeated sites and back-and-forth steps (a, b, a), which snapping can leave.
void simplify(std::vector<Site>& sites, bool closed) {
  bool changed = true;
  while (changed && sites.size() > 1) {
    changed = false;
    std::vector<Site> kept;
    kept.reserve(sites.size());
    for (const Site& s : sites) {
      if (!kept.empty() && same_site(kept.back(), s)) {
        changed = true;
        continue;
      }
      if (kept.size() >= 2 && same_site(kept[kept.size() - 2], s)) {
        kept.pop_back();
        changed = true;
        continue;
      }
      kept.push_back(s);
    }
    if (closed) {
      while (kept.size() > 1 && same_site(kept.front(), kept.back())) {
        kept.pop_back();
        changed = true;
      }
      if (kept.size() >= 3 && same_site(kept[1], kept.back())) {
        kept.erase(kept.begin());
        kept.pop_back();
        changed = true;
      }
    }
    sites.swap(kept);
  }
}

}  // namespace

std::vector<Site> route_curve(const TriangleSurface& surface, const SurfaceCurve& curve, double snap,
                              Index curve_index) {
  std::vector<Site> snapped;
  snapped.reserve(curve.points.size());
  for (const SurfacePoint& p : curve.points) snapped.push_back(snap_point(surface, p, snap));
  simplify(snapped, curve.closed);
  std::vector<Site> sites;
  if (snapped.empty()) return sites;
  Router router(surface, snap, curve_index);
  sites.push_back(snapped.front());
  for (std::size_t i = 1; i < snapped.size(); ++i) router.connect(sites.back(), snapped[i], sites);
  if (curve.closed && snapped.size() > 2) {
    router.connect(sites.back(), snapped.front(), sites);
    if (same_site(sites.back(), sites.front())) sites.pop_back();
  }
  simplify(sites, curve.closed);
  return sites;
}

}  // namespace internal
}  // namespace devfab
