// Procedural test meshes as fabcore::MeshData, so tests never depend on files. All are
// deterministic and consistently oriented: closed surfaces have outward normals, open
// planar ones point to +z. Triangles unless the name says otherwise.
#pragma once

#include "fabcore/constants.h"
#include "fabcore/mesh_data.h"

#include <Eigen/Core>
#include <cmath>
#include <map>
#include <utility>
#include <vector>

namespace fabcore::test_meshes {

using fabcore::pi;

namespace detail {
// Splits the quad a, b, c, d (counter-clockwise) into two triangles along a-c.
inline void add_quad_as_triangles(MeshData& mesh, Index a, Index b, Index c, Index d) {
  mesh.add_face({a, b, c});
  mesh.add_face({a, c, d});
}
}  // namespace detail

// The cube [0,1]^3 as 6 quads; vertex i + 2j + 4k sits at (i, j, k).
inline MeshData unit_cube_quads() {
  MeshData mesh;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) mesh.positions.emplace_back(i, j, k);
  mesh.add_face({0, 2, 3, 1});  // z = 0
  mesh.add_face({4, 5, 7, 6});  // z = 1
  mesh.add_face({0, 1, 5, 4});  // y = 0
  mesh.add_face({2, 6, 7, 3});  // y = 1
  mesh.add_face({0, 4, 6, 2});  // x = 0
  mesh.add_face({1, 3, 7, 5});  // x = 1
  return mesh;
}

// The cube [0,1]^3 as 12 triangles (each quad of unit_cube_quads split along its first diagonal).
inline MeshData unit_cube() {
  const MeshData quads = unit_cube_quads();
  MeshData mesh;
  mesh.positions = quads.positions;
  for (std::size_t f = 0; f < quads.num_faces(); ++f) {
    const Index* v = &quads.face_vertices[quads.face_offsets[f]];
    detail::add_quad_as_triangles(mesh, v[0], v[1], v[2], v[3]);
  }
  return mesh;
}

// The rectangle [0,width] x [0,height] in z = 0 as n x m cells of two triangles; vertex
// (i, j) is j * (n + 1) + i.
inline MeshData grid_plane(Index n, Index m, double width = 1.0, double height = 1.0) {
  MeshData mesh;
  for (Index j = 0; j <= m; ++j)
    for (Index i = 0; i <= n; ++i)
      mesh.positions.emplace_back(width * i / n, height * j / m, 0.0);
  const auto id = [n](Index i, Index j) { return j * (n + 1) + i; };
  for (Index j = 0; j < m; ++j)
    for (Index i = 0; i < n; ++i)
      detail::add_quad_as_triangles(mesh, id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
  return mesh;
}

// Open cylinder about the z axis from z = 0 to z = height: rings + 1 circles of
// `segments` vertices (vertex (ring k, segment i) is k * segments + i).
inline MeshData open_cylinder(double radius, double height, Index segments, Index rings) {
  MeshData mesh;
  for (Index k = 0; k <= rings; ++k)
    for (Index i = 0; i < segments; ++i) {
      const double angle = 2.0 * pi * i / segments;
      mesh.positions.emplace_back(radius * std::cos(angle), radius * std::sin(angle),
                                  height * k / rings);
    }
  const auto id = [segments](Index k, Index i) { return k * segments + i % segments; };
  for (Index k = 0; k < rings; ++k)
    for (Index i = 0; i < segments; ++i)
      detail::add_quad_as_triangles(mesh, id(k, i), id(k, i + 1), id(k + 1, i + 1), id(k + 1, i));
  return mesh;
}

// Cone with its base circle (vertices 0 .. segments-1) in z = 0 and its apex (vertex
// `segments`) at (0, 0, height); with `capped`, a base fan about a centre vertex closes it.
inline MeshData cone(double radius, double height, Index segments, bool capped = false) {
  MeshData mesh;
  for (Index i = 0; i < segments; ++i) {
    const double angle = 2.0 * pi * i / segments;
    mesh.positions.emplace_back(radius * std::cos(angle), radius * std::sin(angle), 0.0);
  }
  const Index apex = segments;
  mesh.positions.emplace_back(0.0, 0.0, height);
  for (Index i = 0; i < segments; ++i) mesh.add_face({i, (i + 1) % segments, apex});
  if (capped) {
    const Index centre = segments + 1;
    mesh.positions.emplace_back(0.0, 0.0, 0.0);
    for (Index i = 0; i < segments; ++i) mesh.add_face({centre, (i + 1) % segments, i});
  }
  return mesh;
}

// Torus about the z axis, tube centre radius R, tube radius r; vertex (i, j) at major angle
// 2 pi i / major_segments and minor angle 2 pi j / minor_segments is i * minor_segments + j.
inline MeshData torus(double major_radius, double minor_radius, Index major_segments,
                      Index minor_segments) {
  MeshData mesh;
  for (Index i = 0; i < major_segments; ++i)
    for (Index j = 0; j < minor_segments; ++j) {
      const double theta = 2.0 * pi * i / major_segments, phi = 2.0 * pi * j / minor_segments;
      const double ring = major_radius + minor_radius * std::cos(phi);
      mesh.positions.emplace_back(ring * std::cos(theta), ring * std::sin(theta),
                                  minor_radius * std::sin(phi));
    }
  const auto id = [&](Index i, Index j) {
    return (i % major_segments) * minor_segments + j % minor_segments;
  };
  for (Index i = 0; i < major_segments; ++i)
    for (Index j = 0; j < minor_segments; ++j)
      detail::add_quad_as_triangles(mesh, id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
  return mesh;
}

// UV sphere about the origin: poles (first and last vertex) on the z axis and stacks - 1
// rings of `slices` vertices in between.
inline MeshData uv_sphere(double radius, Index slices, Index stacks) {
  MeshData mesh;
  mesh.positions.emplace_back(0.0, 0.0, radius);
  for (Index k = 1; k < stacks; ++k)
    for (Index i = 0; i < slices; ++i) {
      const double polar = pi * k / stacks, azimuth = 2.0 * pi * i / slices;
      mesh.positions.emplace_back(radius * std::sin(polar) * std::cos(azimuth),
                                  radius * std::sin(polar) * std::sin(azimuth),
                                  radius * std::cos(polar));
    }
  const Index south = static_cast<Index>(mesh.positions.size());
  mesh.positions.emplace_back(0.0, 0.0, -radius);
  const auto id = [slices](Index k, Index i) { return 1 + (k - 1) * slices + i % slices; };
  for (Index i = 0; i < slices; ++i) mesh.add_face({0, id(1, i), id(1, i + 1)});
  for (Index k = 1; k + 1 < stacks; ++k)
    for (Index i = 0; i < slices; ++i)
      detail::add_quad_as_triangles(mesh, id(k, i), id(k + 1, i), id(k + 1, i + 1), id(k, i + 1));
  for (Index i = 0; i < slices; ++i) mesh.add_face({south, id(stacks - 1, i + 1), id(stacks - 1, i)});
  return mesh;
}

// Icosahedron about the origin with its vertices on the sphere, each triangle split in four
// `level` times and the new vertices pushed onto the sphere: 10 * 4^level + 2 vertices.
inline MeshData icosphere(double radius, int level) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  MeshData mesh;
  const double corners[12][3] = {{-1, t, 0}, {1, t, 0},  {-1, -t, 0}, {1, -t, 0},
                                 {0, -1, t}, {0, 1, t},  {0, -1, -t}, {0, 1, -t},
                                 {t, 0, -1}, {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  for (const auto& c : corners)
    mesh.positions.push_back(radius * Eigen::Vector3d(c[0], c[1], c[2]).normalized());
  std::vector<Index> triangles = {0, 11, 5, 0, 5,  1,  0, 1, 7, 0, 7,  10, 0, 10, 11,
                                  1, 5,  9, 5, 11, 4,  11, 10, 2, 10, 7, 6,  7, 1, 8,
                                  3, 9,  4, 3, 4,  2,  3, 2, 6, 3, 6,  8,  3, 8,  9,
                                  4, 9,  5, 2, 4,  11, 6, 2, 10, 8, 6, 7,  9, 8, 1};
  for (int step = 0; step < level; ++step) {
    std::map<std::pair<Index, Index>, Index> midpoints;
    const auto midpoint = [&](Index a, Index b) {
      const std::pair<Index, Index> key = a < b ? std::make_pair(a, b) : std::make_pair(b, a);
      const auto found = midpoints.find(key);
      if (found != midpoints.end()) return found->second;
      const Index id = static_cast<Index>(mesh.positions.size());
      mesh.positions.push_back(
          radius * (mesh.positions[a] + mesh.positions[b]).normalized());
      midpoints.emplace(key, id);
      return id;
    };
    std::vector<Index> finer;
    for (std::size_t f = 0; f + 2 < triangles.size(); f += 3) {
      const Index a = triangles[f], b = triangles[f + 1], c = triangles[f + 2];
      const Index ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
      finer.insert(finer.end(), {a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca});
    }
    triangles = std::move(finer);
  }
  for (std::size_t f = 0; f + 2 < triangles.size(); f += 3)
    mesh.add_face({triangles[f], triangles[f + 1], triangles[f + 2]});
  return mesh;
}

// Planar disk in z = 0 about the origin: a centre vertex (0) and `rings` concentric circles
// of `segments` vertices at radii radius * k / rings.
inline MeshData disk(double radius, Index segments, Index rings) {
  MeshData mesh;
  mesh.positions.emplace_back(0.0, 0.0, 0.0);
  for (Index k = 1; k <= rings; ++k)
    for (Index i = 0; i < segments; ++i) {
      const double angle = 2.0 * pi * i / segments, r = radius * k / rings;
      mesh.positions.emplace_back(r * std::cos(angle), r * std::sin(angle), 0.0);
    }
  const auto id = [segments](Index k, Index i) { return 1 + (k - 1) * segments + i % segments; };
  for (Index i = 0; i < segments; ++i) mesh.add_face({0, id(1, i), id(1, i + 1)});
  for (Index k = 1; k < rings; ++k)
    for (Index i = 0; i < segments; ++i)
      detail::add_quad_as_triangles(mesh, id(k, i), id(k + 1, i), id(k + 1, i + 1), id(k, i + 1));
  return mesh;
}

// Moves every vertex by `offset`.
inline MeshData translated(MeshData mesh, const Eigen::Vector3d& offset) {
  for (Eigen::Vector3d& p : mesh.positions) p += offset;
  return mesh;
}

// Appends the vertices and faces of `part` to `mesh` (part's indices shifted); returns the
// index of part's first vertex in the result.
inline Index append(MeshData& mesh, const MeshData& part) {
  const Index offset = static_cast<Index>(mesh.positions.size());
  mesh.positions.insert(mesh.positions.end(), part.positions.begin(), part.positions.end());
  for (std::size_t f = 0; f < part.num_faces(); ++f) {
    std::vector<Index> face;
    for (Index c = part.face_offsets[f]; c < part.face_offsets[f + 1]; ++c)
      face.push_back(part.face_vertices[c] + offset);
    mesh.add_face(face);
  }
  return offset;
}

}  // namespace fabcore::test_meshes
