// A TriangleSurface from bare triangles (see prepare.h): edges by a hash of their vertex
// pairs, fans by walking each vertex's corners from neighbour to neighbour.
#include "devfab/prepare.h"

#include "fabcore/error.h"

#include <algorithm>
#include <string>
#include <unordered_map>
#include <utility>

namespace devfab {
namespace {

std::uint64_t pair_key(Index a, Index b) {
  return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | static_cast<std::uint64_t>(std::max(a, b));
}

[[noreturn]] void refuse(const std::string& defect) { throw fabcore::InputError("triangle surface: " + defect); }

std::string vertex_pair(Index a, Index b) {
  return "the edge between vertices " + std::to_string(a) + " and " + std::to_string(b);
}

}  // namespace

TriangleSurface assemble_triangle_surface(std::vector<Eigen::Vector3d> positions,
                                          std::vector<std::array<Index, 3>> triangles) {
  TriangleSurface surface;
  surface.positions = std::move(positions);
  surface.triangles = std::move(triangles);
  const std::size_t vertex_count = surface.positions.size();
  const std::size_t face_count = surface.triangles.size();

  std::unordered_map<std::uint64_t, Index> edge_of;
  edge_of.reserve(face_count * 2);
  surface.face_edges.resize(face_count);
  for (Index f = 0; f < face_count; ++f) {
    const auto& t = surface.triangles[f];
    for (int i = 0; i < 3; ++i) {
      const Index a = t[i], b = t[(i + 1) % 3];
      if (a >= vertex_count || b >= vertex_count)
        refuse("face " + std::to_string(f) + " uses a vertex beyond the " + std::to_string(vertex_count) + " given");
      if (a == b) refuse("face " + std::to_string(f) + " repeats vertex " + std::to_string(a));
      const auto [found, inserted] = edge_of.emplace(pair_key(a, b), static_cast<Index>(surface.edge_vertices.size()));
      if (inserted) {
        surface.edge_vertices.push_back({a, b});
        surface.edge_faces.push_back({f, invalid_index});
      } else {
        const Index e = found->second;
        if (surface.edge_faces[e][1] != invalid_index) refuse(vertex_pair(a, b) + " has more than two faces");
        if (surface.edge_vertices[e][0] == a) refuse(vertex_pair(a, b) + " is traversed twice the same way");
        surface.edge_faces[e][1] = f;
      }
      surface.face_edges[f][i] = found->second;
    }
  }

  // Corner (a, b, c) of face f gives vertex a the step from neighbour b to neighbour c.
  struct Step {
    Index from, to, face, edge;
  };
  std::vector<Index> step_offsets(vertex_count + 1, 0);
  for (const auto& t : surface.triangles)
    for (Index corner : t) ++step_offsets[corner + 1];
  for (std::size_t v = 0; v < vertex_count; ++v) step_offsets[v + 1] += step_offsets[v];
  std::vector<Step> steps(step_offsets.back());
  {
    std::vector<Index> fill(step_offsets.begin(), step_offsets.end() - 1);
    for (Index f = 0; f < face_count; ++f) {
      const auto& t = surface.triangles[f];
      for (int i = 0; i < 3; ++i)
        steps[fill[t[i]]++] = {t[(i + 1) % 3], t[(i + 2) % 3], f, surface.face_edges[f][i]};
    }
  }

  surface.ring_offsets.assign(vertex_count + 1, 0);
  surface.vertex_on_boundary.assign(vertex_count, 0);
  for (Index v = 0; v < vertex_count; ++v) {
    const Index begin = step_offsets[v], end = step_offsets[v + 1];
    if (begin == end) refuse("vertex " + std::to_string(v) + " is in no face");
    // A boundary fan starts at the neighbour no step arrives at.
    Index start = begin;
    for (Index k = begin; k < end; ++k) {
      bool arrived = false;
      for (Index m = begin; m < end && !arrived; ++m) arrived = steps[m].to == steps[k].from;
      if (!arrived) {
        start = k;
        surface.vertex_on_boundary[v] = 1;
        break;
      }
    }
    Index k = start;
    std::size_t walked = 0;
    while (true) {
      const Step& step = steps[k];
      surface.ring_vertices.push_back(step.from);
      surface.ring_edges.push_back(step.edge);
      surface.ring_faces.push_back(step.face);
      ++walked;
      Index next = invalid_index;
      for (Index m = begin; m < end; ++m)
        if (steps[m].from == step.to) next = m;
      if (next == invalid_index) {
        // The fan ends on the boundary edge to the last neighbour.
        surface.ring_vertices.push_back(step.to);
        surface.ring_edges.push_back(edge_of.at(pair_key(v, step.to)));
        surface.ring_faces.push_back(invalid_index);
        break;
      }
      if (next == start) break;
      k = next;
      if (walked > end - begin) break;
    }
    if (walked != end - begin)
      refuse("the faces around vertex " + std::to_string(v) + " do not form one fan (a non-manifold vertex)");
    surface.ring_offsets[v + 1] = static_cast<Index>(surface.ring_vertices.size());
  }
  return surface;
}

}  // namespace devfab
