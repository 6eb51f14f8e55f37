// TriangleSurface as the flat view of fabcore::HalfedgeMesh: the round trip keeps
// positions, triangles and orientation exactly, the fans and edges follow the half-edge
// mesh, boundaries keep their edges, the stages run on a converted mesh, and what a
// TriangleSurface cannot hold is refused with an InputError that names it.
#include "devfab/field.h"
#include "devfab/prepare.h"
#include "devfab/procedural.h"

#include "fabcore/error.h"
#include "fabcore/halfedge_mesh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <utility>

namespace {

using Edge = std::pair<devfab::Index, devfab::Index>;

Edge undirected(devfab::Index a, devfab::Index b) { return {std::min(a, b), std::max(a, b)}; }

enum class Edges { all, boundary };

std::set<Edge> surface_edges(const devfab::TriangleSurface& s, Edges which) {
  const bool boundary_only = which == Edges::boundary;
  std::set<Edge> edges;
  for (devfab::Index e = 0; e < s.num_edges(); ++e)
    if (!boundary_only || s.is_boundary_edge(e)) edges.insert(undirected(s.edge_vertices[e][0], s.edge_vertices[e][1]));
  return edges;
}

std::set<Edge> mesh_edges(const fabcore::HalfedgeMesh& m, Edges which) {
  const bool boundary_only = which == Edges::boundary;
  std::set<Edge> edges;
  for (devfab::Index e = 0; e < m.num_edges(); ++e) {
    const devfab::Index h = m.edge_halfedge(e);
    if (!boundary_only || m.is_boundary_edge(e)) edges.insert(undirected(m.from_vertex(h), m.to_vertex(h)));
  }
  return edges;
}

std::vector<devfab::Index> fan(const devfab::TriangleSurface& s, devfab::Index v) {
  return {s.ring_vertices.begin() + s.ring_offsets[v], s.ring_vertices.begin() + s.ring_offsets[v + 1]};
}

// Every array of the surface agrees with its triangles: an edge's first face traverses it
// in its direction, the second the other way; face_edges name the sides; fan face k holds
// v, neighbour k and neighbour k + 1 in that order, and ring edge k joins v to neighbour k.
void expect_consistent(const devfab::TriangleSurface& s) {
  const auto has_side = [&](devfab::Index f, devfab::Index a, devfab::Index b) {
    const auto& t = s.triangles[f];
    for (int i = 0; i < 3; ++i)
      if (t[i] == a && t[(i + 1) % 3] == b) return true;
    return false;
  };
  for (devfab::Index e = 0; e < s.num_edges(); ++e) {
    const auto [a, b] = s.edge_vertices[e];
    EXPECT_TRUE(has_side(s.edge_faces[e][0], a, b)) << "edge " << e;
    if (!s.is_boundary_edge(e)) {
      EXPECT_TRUE(has_side(s.edge_faces[e][1], b, a)) << "edge " << e;
    }
  }
  for (devfab::Index f = 0; f < s.num_faces(); ++f)
    for (int i = 0; i < 3; ++i) {
      const auto& ends = s.edge_vertices[s.face_edges[f][i]];
      EXPECT_EQ(undirected(ends[0], ends[1]), undirected(s.triangles[f][i], s.triangles[f][(i + 1) % 3]));
    }
  for (devfab::Index v = 0; v < s.num_vertices(); ++v) {
    const devfab::Index begin = s.ring_offsets[v], end = s.ring_offsets[v + 1];
    ASSERT_GT(end, begin) << "vertex " << v;
    for (devfab::Index k = begin; k < end; ++k) {
      const auto& ends = s.edge_vertices[s.ring_edges[k]];
      EXPECT_EQ(undirected(ends[0], ends[1]), undirected(v, s.ring_vertices[k]));
      const devfab::Index f = s.ring_faces[k];
      if (f == devfab::invalid_index) {
        EXPECT_EQ(k + 1, end) << "vertex " << v;
        EXPECT_TRUE(s.vertex_on_boundary[v]);
        continue;
      }
      EXPECT_TRUE(has_side(f, v, s.ring_vertices[k])) << "vertex " << v;
      EXPECT_TRUE(has_side(f, s.ring_vertices[k], s.ring_vertices[k + 1 < end ? k + 1 : begin])) << "vertex " << v;
    }
    EXPECT_EQ(s.ring_faces[end - 1] == devfab::invalid_index, s.vertex_on_boundary[v] == 1) << "vertex " << v;
  }
}

std::string input_error(const fabcore::HalfedgeMesh& mesh) {
  try {
    devfab::to_triangle_surface(mesh);
  } catch (const fabcore::InputError& error) {
    return error.what();
  }
  return "no error";
}

devfab::TriangleSurface prepared(const fabcore::MeshData& data) {
  devfab::PrepareOptions options;
  options.allow_remesh = false;
  return devfab::prepare_surface(data, "test", options);
}

TEST(DevfabConversion, RoundTripKeepsPositionsTrianglesAndOrientation) {
  for (const fabcore::MeshData& data : {devfab::make_cylinder(1.0, 3.0, 32, 18), devfab::make_ellipsoid(1.5, 1.0, 0.7, 3)}) {
    const devfab::TriangleSurface surface = prepared(data);
    const fabcore::HalfedgeMesh mesh = devfab::to_halfedge_mesh(surface);
    ASSERT_EQ(mesh.num_vertices(), surface.num_vertices());
    ASSERT_EQ(mesh.num_faces(), surface.num_faces());
    EXPECT_EQ(mesh.num_edges(), surface.num_edges());
    EXPECT_EQ(mesh.positions(), surface.positions);
    for (devfab::Index f = 0; f < surface.num_faces(); ++f) {
      const auto& t = surface.triangles[f];
      EXPECT_EQ(mesh.face_vertices(f), (std::vector<devfab::Index>{t[0], t[1], t[2]})) << "face " << f;
    }
    EXPECT_EQ(fabcore::euler_characteristic(mesh), surface.euler_characteristic());

    const devfab::TriangleSurface back = devfab::to_triangle_surface(mesh);
    EXPECT_EQ(back.positions, surface.positions);
    EXPECT_EQ(back.triangles, surface.triangles);
    EXPECT_EQ(back.vertex_on_boundary, surface.vertex_on_boundary);
    EXPECT_EQ(surface_edges(back, Edges::all), surface_edges(surface, Edges::all));
    EXPECT_EQ(surface_edges(back, Edges::boundary), surface_edges(surface, Edges::boundary));
    expect_consistent(back);
    for (devfab::Index f = 0; f < back.num_faces(); ++f) EXPECT_EQ(back.face_normal(f), surface.face_normal(f));
    // The same fans: a boundary fan from the same first neighbour, an interior one up to
    // where it starts.
    for (devfab::Index v = 0; v < surface.num_vertices(); ++v) {
      const std::vector<devfab::Index> original = fan(surface, v);
      std::vector<devfab::Index> converted = fan(back, v);
      ASSERT_EQ(converted.size(), original.size()) << "vertex " << v;
      const auto first = std::find(converted.begin(), converted.end(), original.front());
      ASSERT_NE(first, converted.end()) << "vertex " << v;
      if (surface.vertex_on_boundary[v]) {
        EXPECT_EQ(first, converted.begin()) << "vertex " << v;
      }
      std::rotate(converted.begin(), first, converted.end());
      EXPECT_EQ(converted, original) << "vertex " << v;
    }
  }
}

TEST(DevfabConversion, HalfedgeMeshWithBoundaryKeepsItsBoundaryEdges) {
  // Rings of 6, 12 and 18 vertices around a centre: the outer ring is the boundary.
  const fabcore::HalfedgeMesh mesh = fabcore::HalfedgeMesh::from_data(devfab::make_disk(1.0, 3));
  const devfab::TriangleSurface s = devfab::to_triangle_surface(mesh);
  ASSERT_EQ(s.num_vertices(), 37u);
  ASSERT_EQ(s.num_faces(), 54u);
  EXPECT_EQ(s.num_edges(), mesh.num_edges());
  EXPECT_EQ(s.euler_characteristic(), 1);
  const std::set<Edge> boundary = surface_edges(s, Edges::boundary);
  EXPECT_EQ(boundary.size(), 18u);
  EXPECT_EQ(boundary, mesh_edges(mesh, Edges::boundary));
  EXPECT_EQ(surface_edges(s, Edges::all), mesh_edges(mesh, Edges::all));
  std::size_t boundary_vertices = 0;
  for (devfab::Index v = 0; v < s.num_vertices(); ++v) {
    EXPECT_EQ(s.vertex_on_boundary[v] == 1, mesh.is_boundary_vertex(v)) << "vertex " << v;
    boundary_vertices += s.vertex_on_boundary[v];
    EXPECT_EQ(fan(s, v), mesh.vertex_neighbours(v)) << "vertex " << v;
  }
  EXPECT_EQ(boundary_vertices, 18u);
  for (devfab::Index f = 0; f < s.num_faces(); ++f) {
    const auto& t = s.triangles[f];
    EXPECT_EQ(mesh.face_vertices(f), (std::vector<devfab::Index>{t[0], t[1], t[2]})) << "face " << f;
    // Oriented like the input: the disk faces +z.
    EXPECT_GT(s.face_normal(f).z(), 0.999) << "face " << f;
  }
  expect_consistent(s);
}

TEST(DevfabConversion, TheStagesRunOnAConvertedMesh) {
  const double radius = 2.0;
  const fabcore::HalfedgeMesh mesh = fabcore::HalfedgeMesh::from_data(devfab::make_cylinder(radius, 6.0, 48, 30));
  const devfab::TriangleSurface s = devfab::to_triangle_surface(mesh);
  const devfab::Curvature c = devfab::compute_curvature(s);
  for (devfab::Index f = 0; f < s.num_faces(); ++f) {
    EXPECT_NEAR(c.face_major_curvature[f], 1.0 / radius, 0.02 / radius) << "face " << f;
    EXPECT_NEAR(c.face_minor_curvature[f], 0.0, 0.02 / radius) << "face " << f;
  }
  // An annulus: the boundary-aligned field has no net singularity.
  EXPECT_EQ(devfab::compute_cross_field(s, c).index_sum(), 0);
}

TEST(DevfabConversion, RefusesANonTriangleFaceNamingIt) {
  // A triangle and a unit square sharing the edge (1, 2).
  fabcore::MeshData data;
  data.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {2, 0.5, 0}};
  data.add_face({1, 4, 2});
  data.add_face({0, 1, 2, 3});
  const std::string message = input_error(fabcore::HalfedgeMesh::from_data(data));
  EXPECT_NE(message.find("face 1 "), std::string::npos) << message;
  EXPECT_NE(message.find("has 4 vertices"), std::string::npos) << message;
}

TEST(DevfabConversion, RefusesAnIsolatedVertexNamingIt) {
  fabcore::MeshData data = devfab::make_disk(1.0, 1);
  ASSERT_EQ(data.num_vertices(), 7u);
  data.positions.emplace_back(5.0, 0.0, 0.0);
  const std::string message = input_error(fabcore::HalfedgeMesh::from_data(data));
  EXPECT_NE(message.find("vertex 7 "), std::string::npos) << message;
  EXPECT_NE(message.find("in no face"), std::string::npos) << message;
}

}  // namespace
