// The refinement of a surface along curves (see embedding.h): curves routed into sites,
// edge points merged, the faces that curves touch triangulated with their pieces
// (face_triangulation.cpp), the refined surface assembled, and the curves' chains of
// refined vertices split into arcs at the nodes.
#include "devfab/embedding.h"

#include "embedding/face_triangulation_internal.h"
#include "embedding/sites_internal.h"

#include "fabcore/error.h"

#include <algorithm>
#include <exception>
#include <map>
#include <string>
#include <tuple>
#include <unordered_map>
#include <utility>

namespace devfab {
namespace {

using internal::Site;
using internal::SiteKind;

std::uint64_t pair_key(Index a, Index b) {
  return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | static_cast<std::uint64_t>(std::max(a, b));
}

// Runs body(i) for i in [0, count) in parallel and rethrows the first exception (by index)
// once all are done, so that a failure does not depend on the thread count.
template <class Body>
void parallel_for(std::size_t count, Body body) {
  std::vector<std::exception_ptr> failures(count);
#pragma omp parallel for schedule(dynamic, 4)
  for (long i = 0; i < static_cast<long>(count); ++i) {
    try {
      body(static_cast<std::size_t>(i));
    } catch (...) {
      failures[static_cast<std::size_t>(i)] = std::current_exception();
    }
  }
  for (const auto& failure : failures)
    if (failure) std::rethrow_exception(failure);
}

// Points on edges, merged per edge: parameters closer than the snap distance become the
// first of their run, so that two curves crossing an edge at nearly one point cross there.
class EdgeSites {
public:
  void add(Index edge, double t) { raw_[edge].push_back(t); }
  // A run of parameters with gaps below the tolerance is represented by its first.
  void merge(double tolerance) {
    for (auto& [edge, ts] : raw_) {
      std::sort(ts.begin(), ts.end());
      std::vector<double>& kept = merged_[edge];
      for (std::size_t k = 0; k < ts.size(); ++k)
        if (k == 0 || ts[k] - ts[k - 1] >= tolerance) kept.push_back(ts[k]);
    }
  }
  // The representative of t's run: the last one not above t (the next run starts above
  // every member of this one).
  double canonical(Index edge, double t) const {
    const std::vector<double>& kept = merged_.at(edge);
    const auto found = std::upper_bound(kept.begin(), kept.end(), t);
    return found == kept.begin() ? kept.front() : *(found - 1);
  }
  // Edges in increasing order, each with its merged parameters in increasing order.
  std::vector<std::pair<Index, std::vector<double>>> sorted() const {
    std::vector<std::pair<Index, std::vector<double>>> list(merged_.begin(), merged_.end());
    std::sort(list.begin(), list.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    return list;
  }

private:
  std::unordered_map<Index, std::vector<double>> raw_, merged_;
};

// A piece of a curve between two consecutive sites: along an edge, or inside a face.
struct Piece {
  Index curve;
  bool along_edge;
  Index element;  // the edge or the face
  Index first, second;  // site ids
};

struct FaceWork {
  Index face;
  std::vector<Index> local_to_global;
  internal::FaceTriangulationInput input;
  std::vector<Index> pieces;  // the interior pieces of this face, in input.segments order
  std::array<Eigen::Vector2d, 3> corners;
  internal::FaceTriangulation output;
};

Eigen::Vector3d weights_from_planar(const std::array<Eigen::Vector2d, 3>& q, const Eigen::Vector2d& p) {
  const Eigen::Vector2d u = q[1] - q[0], v = q[2] - q[0], w = p - q[0];
  const double determinant = u.x() * v.y() - u.y() * v.x();
  if (!(std::abs(determinant) > 0.0)) return Eigen::Vector3d(1.0, 0.0, 0.0);
  const double beta = (w.x() * v.y() - w.y() * v.x()) / determinant;
  const double gamma = (u.x() * w.y() - u.y() * w.x()) / determinant;
  Eigen::Vector3d weights = Eigen::Vector3d(1.0 - beta - gamma, beta, gamma).cwiseMax(0.0);
  return weights / weights.sum();
}

}  // namespace

Embedding embed_curves(const TriangleSurface& surface, const std::vector<SurfaceCurve>& curves,
                       const EmbeddingOptions& options) {
  const Index vertex_count = static_cast<Index>(surface.num_vertices());
  const double snap = options.snap;

  // Curves as sites that share faces pairwise.
  std::vector<std::vector<Site>> routed(curves.size());
  parallel_for(curves.size(), [&](std::size_t c) {
    routed[c] = internal::route_curve(surface, curves[c], snap, static_cast<Index>(c));
  });
  EdgeSites edge_sites;
  for (const auto& sites : routed)
    for (const Site& s : sites)
      if (s.kind == SiteKind::edge) edge_sites.add(s.element, s.t);
  edge_sites.merge(snap);
  for (std::size_t c = 0; c < routed.size(); ++c) {
    auto& sites = routed[c];
    for (Site& s : sites)
      if (s.kind == SiteKind::edge) s.t = edge_sites.canonical(s.element, s.t);
    std::vector<Site> kept;
    for (const Site& s : sites)
      if (kept.empty() || !internal::same_site(kept.back(), s)) kept.push_back(s);
    // A closed curve does not repeat its first site; an open one may end where it starts
    // (an arc from a node around to the same node).
    while (curves[c].closed && kept.size() > 1 && internal::same_site(kept.front(), kept.back())) kept.pop_back();
    sites.swap(kept);
  }

  // Site ids: input vertices keep theirs; edge points follow by edge and parameter, face
  // points by face and weights.
  Index next_id = vertex_count;
  std::unordered_map<Index, std::vector<std::pair<double, Index>>> edge_ids;
  std::vector<Site> site_of_id;
  site_of_id.reserve(vertex_count);
  for (Index v = 0; v < vertex_count; ++v) {
    Site s;
    s.kind = SiteKind::vertex;
    s.element = v;
    site_of_id.push_back(s);
  }
  for (const auto& [edge, ts] : edge_sites.sorted()) {
    auto& ids = edge_ids[edge];
    for (double t : ts) {
      ids.emplace_back(t, next_id++);
      Site s;
      s.kind = SiteKind::edge;
      s.element = edge;
      s.t = t;
      site_of_id.push_back(s);
    }
  }
  using FaceKey = std::tuple<Index, double, double, double>;
  std::map<FaceKey, Index> face_ids;
  for (const auto& sites : routed)
    for (const Site& s : sites)
      if (s.kind == SiteKind::face) face_ids.emplace(FaceKey{s.element, s.weights[0], s.weights[1], s.weights[2]}, 0);
  std::unordered_map<Index, std::vector<Index>> face_points;
  for (auto& [key, id] : face_ids) {
    id = next_id++;
    Site s;
    s.kind = SiteKind::face;
    s.element = std::get<0>(key);
    s.weights = Eigen::Vector3d(std::get<1>(key), std::get<2>(key), std::get<3>(key));
    site_of_id.push_back(s);
    face_points[s.element].push_back(id);
  }
  auto id_of = [&](const Site& s) -> Index {
    switch (s.kind) {
      case SiteKind::vertex: return s.element;
      case SiteKind::edge: {
        for (const auto& [t, id] : edge_ids.at(s.element))
          if (t == s.t) return id;
        break;
      }
      case SiteKind::face: return face_ids.at(FaceKey{s.element, s.weights[0], s.weights[1], s.weights[2]});
    }
    throw fabcore::NumericalError("embedding: an edge point lost its place");
  };

  // Pieces between consecutive sites.
  std::vector<Piece> pieces;
  std::vector<std::pair<std::size_t, std::size_t>> curve_pieces(curves.size());  // [begin, end)
  for (std::size_t c = 0; c < routed.size(); ++c) {
    const auto& sites = routed[c];
    curve_pieces[c].first = pieces.size();
    const std::size_t count = sites.size();
    const std::size_t piece_count = count < 2 ? 0 : (curves[c].closed && count > 2 ? count : count - 1);
    for (std::size_t i = 0; i < piece_count; ++i) {
      const Site& a = sites[i];
      const Site& b = sites[(i + 1) % count];
      Piece piece{static_cast<Index>(c), false, invalid_index, id_of(a), id_of(b)};
      const Index edge = internal::common_edge(surface, a, b);
      if (edge != invalid_index) {
        piece.along_edge = true;
        piece.element = edge;
      } else {
        piece.element = internal::common_face(surface, a, b);
        if (piece.element == invalid_index)
          throw fabcore::NumericalError("embedding: curve " + std::to_string(c) +
                                        " has consecutive points on no common face");
      }
      pieces.push_back(piece);
    }
    curve_pieces[c].second = pieces.size();
  }

  // The faces to triangulate: with points on their edges or inside, or pieces inside.
  std::map<Index, std::vector<Index>> face_pieces;
  for (Index p = 0; p < pieces.size(); ++p)
    if (!pieces[p].along_edge) face_pieces[pieces[p].element].push_back(p);
  std::vector<std::uint8_t> touched(surface.num_faces(), 0);
  for (const auto& [edge, ids] : edge_ids)
    for (Index f : surface.edge_faces[edge])
      if (f != invalid_index) touched[f] = 1;
  for (const auto& [face, ids] : face_points) touched[face] = 1;
  for (const auto& [face, list] : face_pieces) touched[face] = 1;

  std::vector<FaceWork> work;
  for (Index f = 0; f < surface.num_faces(); ++f)
    if (touched[f]) work.push_back(FaceWork{f, {}, {}, {}, {}, {}});
  parallel_for(work.size(), [&](std::size_t w) {
    FaceWork& job = work[w];
    const Index f = job.face;
    const auto& corners = surface.triangles[f];
    const Eigen::Vector3d p0 = surface.positions[corners[0]];
    const Eigen::Vector3d e1 = (surface.positions[corners[1]] - p0).normalized();
    const Eigen::Vector3d e2 = surface.face_normal(f).cross(e1);
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d d = surface.positions[corners[i]] - p0;
      job.corners[i] = Eigen::Vector2d(d.dot(e1), d.dot(e2));
    }
    job.corners[0] = Eigen::Vector2d::Zero();
    auto planar = [&](const Eigen::Vector3d& weights) {
      return Eigen::Vector2d(weights[0] * job.corners[0] + weights[1] * job.corners[1] + weights[2] * job.corners[2]);
    };
    auto add_point = [&](Index id, const Eigen::Vector2d& p) {
      job.local_to_global.push_back(id);
      job.input.points.push_back(p);
      return static_cast<int>(job.input.points.size() - 1);
    };
    for (int i = 0; i < 3; ++i) {
      job.input.boundary.push_back(add_point(corners[i], job.corners[i]));
      const Index e = surface.face_edges[f][i];
      const auto found = edge_ids.find(e);
      if (found == edge_ids.end()) continue;
      const bool forward = surface.edge_vertices[e][0] == corners[i];
      std::vector<std::pair<double, Index>> along = found->second;
      if (!forward) std::reverse(along.begin(), along.end());
      for (const auto& [t, id] : along) {
        const double s = forward ? t : 1.0 - t;
        Eigen::Vector3d weights = Eigen::Vector3d::Zero();
        weights[i] = 1.0 - s;
        weights[(i + 1) % 3] = s;
        job.input.boundary.push_back(add_point(id, planar(weights)));
      }
    }
    const auto inside = face_points.find(f);
    if (inside != face_points.end())
      for (Index id : inside->second) add_point(id, planar(site_of_id[id].weights));
    const auto list = face_pieces.find(f);
    if (list != face_pieces.end()) {
      auto local = [&](Index id) {
        for (std::size_t k = 0; k < job.local_to_global.size(); ++k)
          if (job.local_to_global[k] == id) return static_cast<int>(k);
        throw fabcore::NumericalError("embedding: a curve piece ends off its face");
      };
      for (Index p : list->second) {
        job.pieces.push_back(p);
        job.input.segments.push_back({local(pieces[p].first), local(pieces[p].second)});
      }
    }
    job.output = internal::triangulate_face(job.input);
  });

  // Assembly in face order: crossings numbered as they come.
  Embedding result;
  std::vector<std::array<Index, 3>> triangles;
  triangles.reserve(surface.num_faces() + 4 * work.size());
  std::vector<std::vector<Index>> piece_vertices(pieces.size());
  std::vector<Index> alias(site_of_id.size());
  for (Index id = 0; id < alias.size(); ++id) alias[id] = id;
  std::vector<SurfacePoint> crossing_origin;
  std::size_t job = 0;
  for (Index f = 0; f < surface.num_faces(); ++f) {
    if (!touched[f]) {
      triangles.push_back(surface.triangles[f]);
      result.face_origin.push_back(f);
      continue;
    }
    FaceWork& w = work[job++];
    std::vector<Index> global = w.local_to_global;
    for (const Eigen::Vector2d& p : w.output.crossings) {
      global.push_back(next_id++);
      crossing_origin.push_back(SurfacePoint{f, weights_from_planar(w.corners, p)});
    }
    for (std::size_t k = 0; k < w.local_to_global.size(); ++k)
      alias[w.local_to_global[k]] = w.local_to_global[w.output.alias[k]];
    for (const auto& t : w.output.triangles) {
      triangles.push_back({global[t[0]], global[t[1]], global[t[2]]});
      result.face_origin.push_back(f);
    }
    for (std::size_t s = 0; s < w.pieces.size(); ++s) {
      auto& list = piece_vertices[w.pieces[s]];
      for (int local : w.output.segment_vertices[s]) list.push_back(global[local]);
    }
  }
  const Index total = next_id;

  // Positions and origins; vertices that no triangle uses (two coinciding points) are
  // dropped and the rest renumbered, input vertices first as they were.
  std::vector<Index> used(total, 0);
  for (const auto& t : triangles)
    for (Index v : t) used[v] = 1;
  std::vector<Index> renumber(total, invalid_index);
  Index kept = 0;
  for (Index id = 0; id < total; ++id)
    if (used[id]) renumber[id] = kept++;
  for (Index v = 0; v < vertex_count; ++v)
    if (renumber[v] != v)
      throw fabcore::NumericalError("embedding: input vertex " + std::to_string(v) + " fell out of the refinement");
  auto final_id = [&](Index id) { return renumber[id < alias.size() ? alias[id] : id]; };
  std::vector<Eigen::Vector3d> positions(kept);
  result.vertex_origin.resize(kept);
  for (Index id = 0; id < total; ++id) {
    if (!used[id]) continue;
    const Index v = renumber[id];
    if (id < site_of_id.size()) {
      const Site& s = site_of_id[id];
      positions[v] = internal::site_position(surface, s);
      switch (s.kind) {
        case SiteKind::vertex: result.vertex_origin[v] = vertex_point(surface, s.element); break;
        case SiteKind::edge: result.vertex_origin[v] = edge_point(surface, s.element, s.t); break;
        case SiteKind::face: result.vertex_origin[v] = SurfacePoint{s.element, s.weights}; break;
      }
    } else {
      result.vertex_origin[v] = crossing_origin[id - site_of_id.size()];
      positions[v] = point_position(surface, result.vertex_origin[v]);
    }
  }
  for (auto& t : triangles)
    for (Index& v : t) v = renumber[v];
  result.surface = assemble_triangle_surface(std::move(positions), std::move(triangles));

  // Chains of refined vertices along each curve.
  auto edge_chain = [&](Index edge, Index first, Index second) {
    const auto& ends = surface.edge_vertices[edge];
    std::vector<Index> line{ends[0]};
    const auto found = edge_ids.find(edge);
    if (found != edge_ids.end())
      for (const auto& entry : found->second) line.push_back(entry.second);
    line.push_back(ends[1]);
    const auto a = std::find(line.begin(), line.end(), first) - line.begin();
    const auto b = std::find(line.begin(), line.end(), second) - line.begin();
    std::vector<Index> chain(line.begin() + std::min(a, b), line.begin() + std::max(a, b) + 1);
    if (a > b) std::reverse(chain.begin(), chain.end());
    return chain;
  };
  result.curve_vertices.resize(curves.size());
  for (std::size_t c = 0; c < curves.size(); ++c) {
    auto& chain = result.curve_vertices[c];
    for (std::size_t p = curve_pieces[c].first; p < curve_pieces[c].second; ++p) {
      const Piece& piece = pieces[p];
      const std::vector<Index> list =
          piece.along_edge ? edge_chain(piece.element, piece.first, piece.second) : piece_vertices[p];
      for (Index id : list) {
        const Index v = final_id(id);
        if (chain.empty() || chain.back() != v) chain.push_back(v);
      }
    }
    if (chain.empty() && !routed[c].empty()) chain.push_back(final_id(id_of(routed[c].front())));
  }

  // Curve edges.
  const TriangleSurface& refined = result.surface;
  std::unordered_map<std::uint64_t, Index> edge_of;
  edge_of.reserve(refined.num_edges());
  for (Index e = 0; e < refined.num_edges(); ++e)
    edge_of.emplace(pair_key(refined.edge_vertices[e][0], refined.edge_vertices[e][1]), e);
  result.edge_path.assign(refined.num_edges(), invalid_index);
  for (std::size_t c = 0; c < curves.size(); ++c) {
    const auto& chain = result.curve_vertices[c];
    for (std::size_t i = 0; i + 1 < chain.size(); ++i) {
      const auto found = edge_of.find(pair_key(chain[i], chain[i + 1]));
      if (found == edge_of.end())
        throw fabcore::NumericalError("embedding: curve " + std::to_string(c) + " steps off the refined edges");
      if (result.edge_path[found->second] == invalid_index) result.edge_path[found->second] = curves[c].path;
    }
  }

  // Nodes: vertices that curves pass more than once, and the ends of open curves.
  std::vector<Index> passes(refined.num_vertices(), 0);
  result.vertex_is_node.assign(refined.num_vertices(), 0);
  for (std::size_t c = 0; c < curves.size(); ++c) {
    const auto& chain = result.curve_vertices[c];
    if (chain.empty()) continue;
    const bool closed = curves[c].closed && chain.size() > 2 && chain.front() == chain.back();
    for (std::size_t i = 0; i + (closed ? 1 : 0) < chain.size(); ++i) ++passes[chain[i]];
    if (!closed) {
      result.vertex_is_node[chain.front()] = 1;
      result.vertex_is_node[chain.back()] = 1;
    }
  }
  for (Index v = 0; v < refined.num_vertices(); ++v) {
    if (passes[v] >= 2) result.vertex_is_node[v] = 1;
    if (result.vertex_is_node[v]) result.nodes.push_back(v);
  }

  // Arcs: chains cut at nodes.
  for (std::size_t c = 0; c < curves.size(); ++c) {
    std::vector<Index> chain = result.curve_vertices[c];
    if (chain.size() < 2) continue;
    const bool closed = curves[c].closed && chain.size() > 2 && chain.front() == chain.back();
    if (closed) {
      chain.pop_back();
      const auto node = std::find_if(chain.begin(), chain.end(), [&](Index v) { return result.vertex_is_node[v]; });
      if (node == chain.end()) {
        chain.push_back(chain.front());
        result.arcs.push_back(EmbeddedArc{curves[c].path, chain, true, static_cast<Index>(c)});
        continue;
      }
      std::rotate(chain.begin(), node, chain.end());
      chain.push_back(chain.front());
    }
    EmbeddedArc arc{curves[c].path, {chain.front()}, false, static_cast<Index>(c)};
    for (std::size_t i = 1; i < chain.size(); ++i) {
      arc.vertices.push_back(chain[i]);
      if (result.vertex_is_node[chain[i]]) {
        result.arcs.push_back(arc);
        arc.vertices.assign(1, chain[i]);
      }
    }
  }
  return result;
}

}  // namespace devfab
