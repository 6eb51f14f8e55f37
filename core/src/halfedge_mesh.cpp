// HalfedgeMesh construction from a polygon soup, navigation, and the validation report.
// Edges are found by sorting the directed polygon sides on their (lower, higher) vertex
// key, so building and validating are O(n log n) and never depend on hash order.
#include "fabcore/halfedge_mesh.h"

#include "fabcore/error.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <sstream>

namespace fabcore {

namespace {

// Union-find with path halving; only component counts are read, so the
// union rule cannot change a result.
class DisjointSets {
public:
  explicit DisjointSets(std::size_t size) : parent_(size) {
    std::iota(parent_.begin(), parent_.end(), Index{0});
  }
  Index find(Index x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];
      x = parent_[x];
    }
    return x;
  }
  void unite(Index a, Index b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (a < b) std::swap(a, b);
    parent_[a] = b;
  }

private:
  std::vector<Index> parent_;
};

// One side of a polygon: the directed edge from corner `corner` to the next corner.
struct Side {
  std::uint64_t key;  // lower vertex << 32 | higher vertex
  Index corner;       // position in MeshData::face_vertices
  Index face;
};

std::uint64_t edge_key(Index a, Index b) {
  const Index lower = std::min(a, b), higher = std::max(a, b);
  return (static_cast<std::uint64_t>(lower) << 32) | higher;
}

std::pair<Index, Index> key_vertices(std::uint64_t key) {
  return {static_cast<Index>(key >> 32), static_cast<Index>(key & 0xffffffffu)};
}

// The report plus what from_data needs to build the connectivity without redoing it.
struct SoupAnalysis {
  MeshReport report;
  std::vector<char> face_in_topology;  // faces taken into the edge and vertex checks
  std::vector<Side> sides;             // sides of those faces, sorted by (key, corner)
};

// Range of face f in face_vertices, or false when the offsets are unusable.
bool face_range(const MeshData& data, std::size_t f, std::size_t* begin, std::size_t* end) {
  *begin = data.face_offsets[f];
  *end = data.face_offsets[f + 1];
  return *begin <= *end && *end <= data.face_vertices.size();
}

Index next_corner(const MeshData& data, Index face, Index corner) {
  return corner + 1 == data.face_offsets[face + 1] ? data.face_offsets[face] : corner + 1;
}

// The 32-bit indices limit the corner (half-edge) count; refuse anything larger up front.
void check_index_range(const MeshData& data) {
  constexpr std::size_t limit = std::numeric_limits<Index>::max() / 2;
  if (data.positions.size() >= limit || data.face_vertices.size() >= limit ||
      data.face_offsets.size() >= limit)
    throw InputError("mesh too large for 32-bit indices (" + std::to_string(data.positions.size()) +
                     " vertices, " + std::to_string(data.face_vertices.size()) +
                     " polygon corners): split it into smaller meshes");
}

SoupAnalysis analyse(const MeshData& data, double relative_area_tolerance) {
  check_index_range(data);
  SoupAnalysis analysis;
  MeshReport& report = analysis.report;
  const std::size_t vertex_count = data.positions.size();
  const std::size_t face_count = data.num_faces();

  for (std::size_t v = 0; v < vertex_count; ++v)
    if (!data.positions[v].allFinite()) report.non_finite_vertices.push_back(static_cast<Index>(v));

  // Per face: range and index checks, repeated vertices, area. Sorted vertex lists of the
  // faces that pass are kept for the duplicate check.
  std::vector<char> referenced(vertex_count, 0);
  analysis.face_in_topology.assign(face_count, 0);
  std::vector<Index> sorted_offsets(face_count + 1, 0);
  std::vector<Index> sorted_vertices;
  std::vector<Index> scratch;
  for (std::size_t f = 0; f < face_count; ++f) {
    sorted_offsets[f + 1] = sorted_offsets[f];
    std::size_t begin = 0, end = 0;
    if (!face_range(data, f, &begin, &end)) {
      report.out_of_range_faces.push_back(static_cast<Index>(f));
      continue;
    }
    bool in_range = true, finite = true;
    for (std::size_t c = begin; c < end; ++c) {
      const Index v = data.face_vertices[c];
      if (v >= vertex_count) {
        in_range = false;
        continue;
      }
      referenced[v] = 1;
      if (!data.positions[v].allFinite()) finite = false;
    }
    if (!in_range) {
      report.out_of_range_faces.push_back(static_cast<Index>(f));
      continue;
    }
    scratch.assign(data.face_vertices.begin() + static_cast<std::ptrdiff_t>(begin),
                   data.face_vertices.begin() + static_cast<std::ptrdiff_t>(end));
    std::sort(scratch.begin(), scratch.end());
    const bool repeats = std::adjacent_find(scratch.begin(), scratch.end()) != scratch.end();
    if (scratch.size() < 3 || repeats) {
      report.degenerate_faces.push_back(static_cast<Index>(f));
      continue;
    }
    if (finite) {
      // Vector area by the shoelace sum about the first vertex; compared with the
      // squared edge lengths so the test does not depend on the mesh's scale.
      const Eigen::Vector3d& origin = data.positions[data.face_vertices[begin]];
      Eigen::Vector3d vector_area = Eigen::Vector3d::Zero();
      double squared_lengths = 0.0;
      for (std::size_t c = begin; c < end; ++c) {
        const std::size_t c_next = c + 1 == end ? begin : c + 1;
        const Eigen::Vector3d& a = data.positions[data.face_vertices[c]];
        const Eigen::Vector3d& b = data.positions[data.face_vertices[c_next]];
        vector_area += (a - origin).cross(b - origin);
        squared_lengths += (b - a).squaredNorm();
      }
      if (0.5 * vector_area.norm() <= relative_area_tolerance * squared_lengths)
        report.degenerate_faces.push_back(static_cast<Index>(f));
    }
    analysis.face_in_topology[f] = 1;
    sorted_vertices.insert(sorted_vertices.end(), scratch.begin(), scratch.end());
    sorted_offsets[f + 1] = static_cast<Index>(sorted_vertices.size());
  }
  std::sort(report.degenerate_faces.begin(), report.degenerate_faces.end());

  for (std::size_t v = 0; v < vertex_count; ++v)
    if (!referenced[v]) report.isolated_vertices.push_back(static_cast<Index>(v));

  // Duplicates: sort the faces by their sorted vertex lists; within a run of equal lists,
  // every face but the first one is a duplicate.
  {
    std::vector<Index> order;
    for (std::size_t f = 0; f < face_count; ++f)
      if (analysis.face_in_topology[f]) order.push_back(static_cast<Index>(f));
    const auto list_less = [&](Index a, Index b) {
      const auto a_begin = sorted_vertices.begin() + sorted_offsets[a];
      const auto a_end = sorted_vertices.begin() + sorted_offsets[a + 1];
      const auto b_begin = sorted_vertices.begin() + sorted_offsets[b];
      const auto b_end = sorted_vertices.begin() + sorted_offsets[b + 1];
      const auto a_size = a_end - a_begin, b_size = b_end - b_begin;
      if (a_size != b_size) return a_size < b_size;
      return std::lexicographical_compare(a_begin, a_end, b_begin, b_end);
    };
    std::sort(order.begin(), order.end(), [&](Index a, Index b) {
      if (list_less(a, b)) return true;
      if (list_less(b, a)) return false;
      return a < b;
    });
    for (std::size_t i = 1; i < order.size(); ++i)
      if (!list_less(order[i - 1], order[i])) {
        report.duplicate_faces.push_back(order[i]);
        analysis.face_in_topology[order[i]] = 0;
      }
    std::sort(report.duplicate_faces.begin(), report.duplicate_faces.end());
  }

  // Sides of the faces kept, grouped by edge.
  std::vector<Side>& sides = analysis.sides;
  for (std::size_t f = 0; f < face_count; ++f) {
    if (!analysis.face_in_topology[f]) continue;
    for (Index c = data.face_offsets[f]; c < data.face_offsets[f + 1]; ++c) {
      const Index from = data.face_vertices[c];
      const Index to = data.face_vertices[next_corner(data, static_cast<Index>(f), c)];
      sides.push_back({edge_key(from, to), c, static_cast<Index>(f)});
    }
  }
  std::sort(sides.begin(), sides.end(), [](const Side& a, const Side& b) {
    return a.key != b.key ? a.key < b.key : a.corner < b.corner;
  });

  // Per edge: count its faces and directions. The corners of each end vertex in the faces
  // of the edge are joined, so afterwards the corners of a vertex form one set per fan of
  // faces connected across edges.
  DisjointSets corner_sets(data.face_vertices.size());
  DisjointSets boundary_sets(vertex_count);
  std::vector<char> on_boundary(vertex_count, 0);
  for (std::size_t first = 0; first < sides.size();) {
    std::size_t last = first + 1;
    while (last < sides.size() && sides[last].key == sides[first].key) ++last;
    const auto [lower, higher] = key_vertices(sides[first].key);
    const std::size_t count = last - first;
    if (count == 1) {
      boundary_sets.unite(lower, higher);
      on_boundary[lower] = on_boundary[higher] = 1;
    } else if (count == 2) {
      const bool first_up = data.face_vertices[sides[first].corner] == lower;
      const bool second_up = data.face_vertices[sides[first + 1].corner] == lower;
      if (first_up == second_up) report.inconsistent_edges.emplace_back(lower, higher);
    } else {
      report.non_manifold_edges.emplace_back(lower, higher);
    }
    for (std::size_t i = first + 1; i < last; ++i) {
      // Corner of `from` and of `to` of both sides; match them by vertex.
      const Index c0 = sides[first].corner;
      const Index c0_next = next_corner(data, sides[first].face, c0);
      const Index c1 = sides[i].corner;
      const Index c1_next = next_corner(data, sides[i].face, c1);
      if (data.face_vertices[c0] == data.face_vertices[c1]) {
        corner_sets.unite(c0, c1);
        corner_sets.unite(c0_next, c1_next);
      } else {
        corner_sets.unite(c0, c1_next);
        corner_sets.unite(c0_next, c1);
      }
    }
    first = last;
  }

  std::vector<Index> vertex_fan(vertex_count, invalid_index);
  std::vector<char> split(vertex_count, 0);
  for (std::size_t f = 0; f < face_count; ++f) {
    if (!analysis.face_in_topology[f]) continue;
    for (Index c = data.face_offsets[f]; c < data.face_offsets[f + 1]; ++c) {
      const Index v = data.face_vertices[c];
      const Index fan = corner_sets.find(c);
      if (vertex_fan[v] == invalid_index)
        vertex_fan[v] = fan;
      else if (vertex_fan[v] != fan)
        split[v] = 1;
    }
  }
  for (std::size_t v = 0; v < vertex_count; ++v)
    if (split[v]) report.non_manifold_vertices.push_back(static_cast<Index>(v));

  for (std::size_t v = 0; v < vertex_count; ++v)
    if (on_boundary[v] && boundary_sets.find(static_cast<Index>(v)) == v) ++report.boundary_loops;
  return analysis;
}

// Appends "count what (fix): a, b, c, ..." for a non-empty list.
template <typename List, typename Print>
void summary_line(std::ostringstream& out, const List& list, const char* singular,
                  const char* plural, const char* fix, Print print) {
  constexpr std::size_t shown = 5;
  if (list.empty()) return;
  out << list.size() << ' ' << (list.size() == 1 ? singular : plural) << " (" << fix << "):";
  for (std::size_t i = 0; i < std::min(shown, list.size()); ++i) {
    out << (i == 0 ? " " : ", ");
    print(out, list[i]);
  }
  if (list.size() > shown) out << ", ...";
  out << '\n';
}

std::string without_final_newline(std::string text) {
  if (!text.empty() && text.back() == '\n') text.pop_back();
  return text;
}

}  // namespace

bool MeshReport::is_valid_manifold() const {
  return non_finite_vertices.empty() && out_of_range_faces.empty() && degenerate_faces.empty() &&
         duplicate_faces.empty() && non_manifold_edges.empty() && non_manifold_vertices.empty() &&
         inconsistent_edges.empty();
}

std::string MeshReport::summary() const {
  std::ostringstream out;
  const auto index = [](std::ostringstream& o, Index i) { o << i; };
  const auto edge = [](std::ostringstream& o, const std::pair<Index, Index>& e) {
    o << '(' << e.first << ',' << e.second << ')';
  };
  summary_line(out, non_finite_vertices, "vertex with a non-finite coordinate",
               "vertices with non-finite coordinates", "replace NaN/inf positions", index);
  summary_line(out, out_of_range_faces, "face indexing a missing vertex",
               "faces indexing missing vertices", "fix the vertex indices or the face offsets", index);
  summary_line(out, degenerate_faces, "degenerate face", "degenerate faces",
               "repeated vertex, fewer than 3 vertices or zero area; remove or collapse them", index);
  summary_line(out, duplicate_faces, "duplicate face", "duplicate faces",
               "same vertices as an earlier face; remove the copies", index);
  summary_line(out, non_manifold_edges, "non-manifold edge", "non-manifold edges",
               "in more than two faces; split the edge or remove faces", edge);
  summary_line(out, non_manifold_vertices, "non-manifold vertex", "non-manifold vertices",
               "faces around it form several fans; duplicate the vertex per fan", index);
  summary_line(out, inconsistent_edges, "inconsistently oriented edge", "inconsistently oriented edges",
               "both faces traverse it the same way; flip faces so neighbours agree", edge);
  summary_line(out, isolated_vertices, "isolated vertex", "isolated vertices",
               "in no face; allowed, but usually left over", index);
  std::string text = out.str();
  if (text.empty()) text = "no defects\n";
  if (boundary_loops > 0)
    text += std::to_string(boundary_loops) + (boundary_loops == 1 ? " boundary loop\n" : " boundary loops\n");
  return text;
}

MeshReport validate_mesh(const MeshData& data) {
  return validate_mesh(data, default_relative_area_tolerance);
}

MeshReport validate_mesh(const MeshData& data, double relative_area_tolerance) {
  return analyse(data, relative_area_tolerance).report;
}

HalfedgeMesh HalfedgeMesh::from_data(const MeshData& data) {
  const SoupAnalysis analysis = analyse(data, default_relative_area_tolerance);
  if (!analysis.report.is_valid_manifold())
    throw InputError("mesh is not an oriented 2-manifold (" + std::to_string(data.num_vertices()) +
                     " vertices, " + std::to_string(data.num_faces()) + " faces):\n" +
                     without_final_newline(analysis.report.summary()));

  HalfedgeMesh mesh;
  mesh.positions_ = data.positions;
  const std::vector<Side>& sides = analysis.sides;
  const std::size_t face_count = data.num_faces();

  // Edges in key order; each side takes the half-edge of its direction.
  std::vector<Index> corner_halfedge(data.face_vertices.size(), invalid_index);
  for (std::size_t first = 0; first < sides.size();) {
    std::size_t last = first + 1;
    while (last < sides.size() && sides[last].key == sides[first].key) ++last;
    const auto [lower, higher] = key_vertices(sides[first].key);
    const Index up = static_cast<Index>(mesh.halfedge_to_vertex_.size());
    mesh.halfedge_to_vertex_.push_back(higher);
    mesh.halfedge_to_vertex_.push_back(lower);
    mesh.halfedge_face_.push_back(invalid_index);
    mesh.halfedge_face_.push_back(invalid_index);
    for (std::size_t i = first; i < last; ++i) {
      const Index h = data.face_vertices[sides[i].corner] == lower ? up : up + 1;
      if (mesh.halfedge_face_[h] != invalid_index)
        throw InputError("mesh is not an oriented 2-manifold: edge (" + std::to_string(lower) + "," +
                         std::to_string(higher) + ") is traversed twice the same way");
      mesh.halfedge_face_[h] = sides[i].face;
      corner_halfedge[sides[i].corner] = h;
    }
    first = last;
  }
  const std::size_t halfedge_count = mesh.halfedge_to_vertex_.size();
  mesh.halfedge_next_.assign(halfedge_count, invalid_index);
  mesh.halfedge_prev_.assign(halfedge_count, invalid_index);
  mesh.face_halfedge_.assign(face_count, invalid_index);
  mesh.vertex_halfedge_.assign(data.num_vertices(), invalid_index);

  for (std::size_t f = 0; f < face_count; ++f) {
    const Index face = static_cast<Index>(f);
    mesh.face_halfedge_[f] = corner_halfedge[data.face_offsets[f]];
    for (Index c = data.face_offsets[f]; c < data.face_offsets[f + 1]; ++c) {
      const Index h = corner_halfedge[c];
      const Index h_next = corner_halfedge[next_corner(data, face, c)];
      mesh.halfedge_next_[h] = h_next;
      mesh.halfedge_prev_[h_next] = h;
      Index& outgoing = mesh.vertex_halfedge_[data.face_vertices[c]];
      if (outgoing == invalid_index) outgoing = h;
    }
  }

  // Boundary half-edges: each boundary vertex of a manifold has exactly one outgoing one,
  // which is also its vertex_halfedge; a boundary half-edge continues with the one that
  // leaves its end vertex.
  std::vector<Index> boundary_out(data.num_vertices(), invalid_index);
  for (Index h = 0; h < halfedge_count; ++h) {
    if (mesh.halfedge_face_[h] != invalid_index) continue;
    const Index v = mesh.from_vertex(h);
    if (boundary_out[v] != invalid_index)
      throw InputError("mesh is not an oriented 2-manifold: vertex " + std::to_string(v) +
                       " has several boundary fans");
    boundary_out[v] = h;
    mesh.vertex_halfedge_[v] = h;
  }
  for (Index h = 0; h < halfedge_count; ++h) {
    if (mesh.halfedge_face_[h] != invalid_index) continue;
    const Index h_next = boundary_out[mesh.to_vertex(h)];
    if (h_next == invalid_index || mesh.halfedge_prev_[h_next] != invalid_index)
      throw InputError("mesh is not an oriented 2-manifold: the boundary through vertex " +
                       std::to_string(mesh.to_vertex(h)) + " does not close");
    mesh.halfedge_next_[h] = h_next;
    mesh.halfedge_prev_[h_next] = h;
  }
  return mesh;
}

MeshData HalfedgeMesh::to_data() const {
  MeshData data;
  data.positions = positions_;
  data.face_offsets.reserve(num_faces() + 1);
  data.face_offsets.push_back(0);
  data.face_vertices.reserve(num_halfedges());
  for (Index f = 0; f < num_faces(); ++f) {
    const Index start = face_halfedge_[f];
    Index h = start;
    do {
      data.face_vertices.push_back(from_vertex(h));
      h = next(h);
    } while (h != start);
    data.face_offsets.push_back(static_cast<Index>(data.face_vertices.size()));
  }
  return data;
}

bool HalfedgeMesh::is_boundary_vertex(Index v) const {
  const Index h = vertex_halfedge_[v];
  return h != invalid_index && is_boundary_halfedge(h);
}

std::size_t HalfedgeMesh::face_degree(Index f) const {
  std::size_t degree = 0;
  const Index start = face_halfedge_[f];
  Index h = start;
  do {
    ++degree;
    h = next(h);
  } while (h != start);
  return degree;
}

std::size_t HalfedgeMesh::vertex_valence(Index v) const {
  const Index start = vertex_halfedge_[v];
  if (start == invalid_index) return 0;
  std::size_t valence = 0;
  Index h = start;
  do {
    ++valence;
    h = rotate_ccw(h);
  } while (h != start);
  return valence;
}

std::vector<Index> HalfedgeMesh::face_vertices(Index f) const {
  std::vector<Index> vertices;
  const Index start = face_halfedge_[f];
  Index h = start;
  do {
    vertices.push_back(from_vertex(h));
    h = next(h);
  } while (h != start);
  return vertices;
}

std::vector<Index> HalfedgeMesh::vertex_neighbours(Index v) const {
  std::vector<Index> neighbours;
  Index start = vertex_halfedge_[v];
  if (start == invalid_index) return neighbours;
  // The outgoing boundary half-edge has the outside on its left, so the sweep across the
  // faces starts one step counter-clockwise from it and ends with it.
  if (is_boundary_halfedge(start)) start = rotate_ccw(start);
  Index h = start;
  do {
    neighbours.push_back(to_vertex(h));
    h = rotate_ccw(h);
  } while (h != start);
  return neighbours;
}

}  // namespace fabcore
