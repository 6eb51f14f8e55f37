// Patches of an embedded network (see patches.h): faces flood-filled between path edges,
// each patch cut open along its paths into fans ("wedges") of its faces around each vertex,
// its boundary loops, Euler characteristic and corners.
#include "devfab/patches.h"

#include "fabcore/constants.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <deque>
#include <unordered_map>

namespace devfab {
namespace {

// The corners of a face as 9 numbers, starting at the lexicographically smallest corner
// (orientation kept), and that starting corner.
struct FaceKey {
  std::array<double, 9> values;
  int first;
};

FaceKey face_key(const TriangleSurface& surface, Index f) {
  const auto& t = surface.triangles[f];
  auto less = [&](int a, int b) {
    const Eigen::Vector3d &p = surface.positions[t[a]], &q = surface.positions[t[b]];
    return std::lexicographical_compare(p.data(), p.data() + 3, q.data(), q.data() + 3);
  };
  int first = 0;
  for (int i = 1; i < 3; ++i)
    if (less(i, first)) first = i;
  FaceKey key;
  key.first = first;
  for (int i = 0; i < 3; ++i)
    for (int c = 0; c < 3; ++c) key.values[3 * i + c] = surface.positions[t[(first + i) % 3]][c];
  return key;
}

std::uint64_t hash_doubles(std::uint64_t hash, const double* values, std::size_t count) {
  for (std::size_t k = 0; k < count; ++k) {
    std::uint64_t bits;
    std::memcpy(&bits, &values[k], sizeof bits);
    for (int b = 0; b < 8; ++b) {
      hash ^= (bits >> (8 * b)) & 0xffu;
      hash *= 1099511628211ull;  // FNV-1a
    }
  }
  return hash;
}

double corner_angle(const TriangleSurface& surface, Index f, int i) {
  const auto& t = surface.triangles[f];
  const Eigen::Vector3d u = surface.positions[t[(i + 1) % 3]] - surface.positions[t[i]];
  const Eigen::Vector3d v = surface.positions[t[(i + 2) % 3]] - surface.positions[t[i]];
  return std::atan2(u.cross(v).norm(), u.dot(v));
}

}  // namespace

PatchLayout build_patches(const Embedding& embedding, const PatchOptions& options) {
  const TriangleSurface& surface = embedding.surface;
  const std::size_t face_count = surface.num_faces();
  auto cut = [&](Index e) { return embedding.edge_path[e] != invalid_index || surface.is_boundary_edge(e); };

  // Wedges: the faces around a vertex between two cut edges.
  std::vector<Index> corner_wedge(3 * face_count, invalid_index);
  Index wedge_count = 0;
  for (Index v = 0; v < surface.num_vertices(); ++v) {
    const Index begin = surface.ring_offsets[v], end = surface.ring_offsets[v + 1];
    const Index degree = end - begin;
    const bool boundary = surface.vertex_on_boundary[v] != 0;
    const Index faces = boundary ? degree - 1 : degree;
    Index start = 0;
    if (!boundary) {
      for (Index k = 0; k < degree; ++k)
        if (cut(surface.ring_edges[begin + k])) {
          start = k;
          break;
        }
    }
    for (Index step = 0; step < faces; ++step) {
      const Index k = boundary ? step : (start + step) % degree;
      // The edge to neighbour k bounds face k on its clockwise side.
      if (step == 0 || cut(surface.ring_edges[begin + k])) ++wedge_count;
      const Index f = surface.ring_faces[begin + k];
      for (int i = 0; i < 3; ++i)
        if (surface.triangles[f][i] == v) corner_wedge[3 * f + i] = wedge_count - 1;
    }
  }

  PatchLayout layout;
  layout.face_patch.assign(face_count, invalid_index);
  std::vector<std::vector<Index>> patch_faces;
  for (Index seed = 0; seed < face_count; ++seed) {
    if (layout.face_patch[seed] != invalid_index) continue;
    const Index id = static_cast<Index>(patch_faces.size());
    patch_faces.emplace_back();
    std::deque<Index> queue{seed};
    layout.face_patch[seed] = id;
    while (!queue.empty()) {
      const Index f = queue.front();
      queue.pop_front();
      patch_faces[id].push_back(f);
      for (int i = 0; i < 3; ++i) {
        const Index e = surface.face_edges[f][i];
        if (cut(e)) continue;
        const Index g = surface.edge_faces[e][0] == f ? surface.edge_faces[e][1] : surface.edge_faces[e][0];
        if (layout.face_patch[g] != invalid_index) continue;
        layout.face_patch[g] = id;
        queue.push_back(g);
      }
    }
  }

  const double corner_tolerance = options.corner_angle_degrees * fabcore::pi / 180.0;
  layout.patches.resize(patch_faces.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (long p = 0; p < static_cast<long>(patch_faces.size()); ++p) {
    Patch& patch = layout.patches[p];
    std::vector<std::pair<FaceKey, Index>> keyed;
    keyed.reserve(patch_faces[p].size());
    for (Index f : patch_faces[p]) keyed.emplace_back(face_key(surface, f), f);
    std::sort(keyed.begin(), keyed.end(),
              [](const auto& a, const auto& b) { return a.first.values < b.first.values; });
    std::uint64_t hash = 1469598103934665603ull;
    std::unordered_map<Index, Index> local_of_wedge;
    std::vector<double> angle_sum;
    for (const auto& [key, f] : keyed) {
      patch.faces.push_back(f);
      hash = hash_doubles(hash, key.values.data(), key.values.size());
      std::array<Index, 3> triangle;
      for (int i = 0; i < 3; ++i) {
        const int corner = (key.first + i) % 3;
        const Index wedge = corner_wedge[3 * f + corner];
        const auto [found, inserted] = local_of_wedge.emplace(wedge, static_cast<Index>(patch.vertex_origin.size()));
        if (inserted) {
          patch.vertex_origin.push_back(surface.triangles[f][corner]);
          angle_sum.push_back(0.0);
        }
        triangle[i] = found->second;
        angle_sum[found->second] += corner_angle(surface, f, corner);
      }
      patch.triangles.push_back(triangle);
    }
    patch.key = hash ^ (static_cast<std::uint64_t>(patch.faces.size()) << 40);

    // Boundary half-edges: those whose opposite is not in the patch.
    std::unordered_map<std::uint64_t, std::uint8_t> half_edges;
    auto directed = [](Index a, Index b) { return (static_cast<std::uint64_t>(a) << 32) | b; };
    for (const auto& t : patch.triangles)
      for (int i = 0; i < 3; ++i) half_edges[directed(t[i], t[(i + 1) % 3])] = 1;
    std::vector<Index> next(patch.vertex_origin.size(), invalid_index);
    std::size_t boundary_half_edges = 0;
    for (const auto& t : patch.triangles)
      for (int i = 0; i < 3; ++i) {
        const Index a = t[i], b = t[(i + 1) % 3];
        if (half_edges.count(directed(b, a)) != 0) continue;
        next[a] = b;
        ++boundary_half_edges;
      }
    const long vertex_total = static_cast<long>(patch.vertex_origin.size());
    const long edge_total = static_cast<long>((3 * patch.triangles.size() + boundary_half_edges) / 2);
    patch.euler_characteristic = vertex_total - edge_total + static_cast<long>(patch.triangles.size());
    std::vector<std::uint8_t> visited(patch.vertex_origin.size(), 0);
    for (Index start = 0; start < patch.vertex_origin.size(); ++start) {
      if (next[start] == invalid_index || visited[start]) continue;
      std::vector<Index> loop;
      for (Index v = start; !visited[v]; v = next[v]) {
        visited[v] = 1;
        loop.push_back(v);
        if (next[v] == invalid_index) break;
      }
      patch.boundary_loops.push_back(std::move(loop));
    }
    std::stable_sort(patch.boundary_loops.begin(), patch.boundary_loops.end(),
                     [](const auto& a, const auto& b) { return a.size() > b.size(); });
    patch.disk = patch.boundary_loops.size() == 1 && patch.euler_characteristic == 1;
    if (!patch.boundary_loops.empty()) {
      const auto& loop = patch.boundary_loops.front();
      for (std::size_t k = 0; k < loop.size(); ++k) {
        const Index r = patch.vertex_origin[loop[k]];
        if (!embedding.vertex_is_node[r] && !surface.vertex_on_boundary[r]) continue;
        if (std::abs(angle_sum[loop[k]] - fabcore::pi) > corner_tolerance) patch.corners.push_back(k);
      }
    }
    patch.arcs = patch.boundary_loops.empty() ? 0 : std::max<std::size_t>(1, patch.corners.size());
  }
  return layout;
}

}  // namespace devfab
