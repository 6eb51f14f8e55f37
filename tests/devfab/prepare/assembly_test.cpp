// assemble_triangle_surface: the same connectivity as preparation gives (fans counter-
// clockwise, boundary fans open, each edge run the way its first face runs it), and the
// refusal of non-manifold triangles.
#include "devfab/prepare.h"
#include "devfab/procedural.h"

#include "fabcore/error.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

namespace {

using devfab::Index;

void expect_consistent(const devfab::TriangleSurface& s) {
  for (Index e = 0; e < s.num_edges(); ++e) {
    const Index f = s.edge_faces[e][0];
    bool runs = false;
    for (int i = 0; i < 3; ++i)
      runs |= s.triangles[f][i] == s.edge_vertices[e][0] && s.triangles[f][(i + 1) % 3] == s.edge_vertices[e][1];
    EXPECT_TRUE(runs) << e;
  }
  for (Index v = 0; v < s.num_vertices(); ++v) {
    const Index begin = s.ring_offsets[v], end = s.ring_offsets[v + 1];
    for (Index k = begin; k < end; ++k) {
      const Index f = s.ring_faces[k];
      if (f == devfab::invalid_index) {
        EXPECT_TRUE(s.vertex_on_boundary[v]);
        EXPECT_EQ(k + 1, end);
        continue;
      }
      // Face k is (v, neighbour k, neighbour k + 1), counter-clockwise.
      const Index next = s.ring_vertices[k + 1 < end ? k + 1 : begin];
      bool found = false;
      for (int i = 0; i < 3; ++i)
        found |= s.triangles[f][i] == v && s.triangles[f][(i + 1) % 3] == s.ring_vertices[k] &&
                 s.triangles[f][(i + 2) % 3] == next;
      EXPECT_TRUE(found) << v << " " << k;
      const auto& ends = s.edge_vertices[s.ring_edges[k]];
      EXPECT_TRUE((ends[0] == v && ends[1] == s.ring_vertices[k]) || (ends[1] == v && ends[0] == s.ring_vertices[k]));
    }
  }
}

TEST(DevfabAssembly, MatchesPreparedConnectivity) {
  devfab::PrepareOptions options;
  options.allow_remesh = false;
  const devfab::TriangleSurface prepared = devfab::prepare_surface(devfab::make_cylinder(1.0, 2.0, 24, 12), "c", options);
  const devfab::TriangleSurface assembled = devfab::assemble_triangle_surface(prepared.positions, prepared.triangles);
  expect_consistent(assembled);
  EXPECT_EQ(assembled.num_edges(), prepared.num_edges());
  EXPECT_EQ(assembled.euler_characteristic(), 0);
  EXPECT_EQ(assembled.vertex_on_boundary, prepared.vertex_on_boundary);
  for (Index v = 0; v < prepared.num_vertices(); ++v) {
    const std::set<Index> a(prepared.ring_vertices.begin() + prepared.ring_offsets[v],
                            prepared.ring_vertices.begin() + prepared.ring_offsets[v + 1]);
    const std::set<Index> b(assembled.ring_vertices.begin() + assembled.ring_offsets[v],
                            assembled.ring_vertices.begin() + assembled.ring_offsets[v + 1]);
    EXPECT_EQ(a, b) << v;
  }
  const fabcore::MeshData ellipsoid = devfab::make_ellipsoid(1.0, 1.0, 1.0, 2);
  std::vector<std::array<Index, 3>> triangles;
  for (std::size_t f = 0; f < ellipsoid.num_faces(); ++f)
    triangles.push_back({ellipsoid.face_vertices[3 * f], ellipsoid.face_vertices[3 * f + 1], ellipsoid.face_vertices[3 * f + 2]});
  const devfab::TriangleSurface closed = devfab::assemble_triangle_surface(ellipsoid.positions, triangles);
  expect_consistent(closed);
  EXPECT_EQ(closed.euler_characteristic(), 2);
}

TEST(DevfabAssembly, RefusesNonManifoldTriangles) {
  const std::vector<Eigen::Vector3d> points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  // Three faces on edge (0, 1).
  EXPECT_THROW(devfab::assemble_triangle_surface(points, {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}}), fabcore::InputError);
  // Edge (0, 1) run twice the same way (inconsistent orientation).
  EXPECT_THROW(devfab::assemble_triangle_surface(points, {{0, 1, 2}, {0, 1, 3}}), fabcore::InputError);
  // Two fans meeting at vertex 0 only.
  const std::vector<Eigen::Vector3d> bowtie = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}};
  EXPECT_THROW(devfab::assemble_triangle_surface(bowtie, {{0, 1, 2}, {0, 3, 4}}), fabcore::InputError);
  // A vertex in no face.
  EXPECT_THROW(devfab::assemble_triangle_surface(points, {{0, 1, 2}}), fabcore::InputError);
}

}  // namespace
