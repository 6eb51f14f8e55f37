// Curves embedded in a surface: the refinement keeps the surface (every refined vertex on
// its input face, the area unchanged), curves run along refined edges, and curves that meet
// (inside a face, at a vertex, on an edge) meet at one vertex that both curves pass: a
// network node, where the arcs split.
#include "devfab/embedding.h"
#include "devfab/prepare.h"
#include "devfab_test_support.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace {

using devfab::Index;

// Unit square, 10 x 10 cells of side 0.1.
const devfab::TriangleSurface& square() {
  static const devfab::TriangleSurface s = devfab::prepare_surface(devfab::make_square(1.0, 10), "square", [] {
    devfab::PrepareOptions options;
    options.allow_remesh = false;
    return options;
  }());
  return s;
}

double total_area(const devfab::TriangleSurface& s) {
  double area = 0.0;
  for (Index f = 0; f < s.num_faces(); ++f) area += s.face_area(f);
  return area;
}

// The refinement lies on the input: vertices where their origin says, on that face, and
// every refined face inside the input face it came from; the area is the input's.
void expect_faithful(const devfab::TriangleSurface& input, const devfab::Embedding& e) {
  ASSERT_EQ(e.vertex_origin.size(), e.surface.num_vertices());
  ASSERT_EQ(e.face_origin.size(), e.surface.num_faces());
  for (Index v = 0; v < e.surface.num_vertices(); ++v)
    EXPECT_LT((devfab::point_position(input, e.vertex_origin[v]) - e.surface.positions[v]).norm(), 1e-12) << v;
  for (Index f = 0; f < e.surface.num_faces(); ++f) {
    const auto& t = input.triangles[e.face_origin[f]];
    const Eigen::Vector3d c = e.surface.face_centroid(f);
    EXPECT_LT(devfab_test::point_triangle_distance(c, input.positions[t[0]], input.positions[t[1]], input.positions[t[2]]),
              1e-12);
    EXPECT_GT(e.surface.face_normal(f).dot(input.face_normal(e.face_origin[f])), 0.999);
  }
  EXPECT_NEAR(total_area(e.surface), total_area(input), 1e-12);
  for (Index v = 0; v < input.num_vertices(); ++v) EXPECT_EQ(e.surface.positions[v], input.positions[v]);
}

std::size_t count_in(const std::vector<Index>& chain, Index v) {
  return static_cast<std::size_t>(std::count(chain.begin(), chain.end(), v));
}

TEST(DevfabEmbedding, CurvesCrossingInsideAFaceMeetOnce) {
  const auto& s = square();
  // y = 0.37 and x = 0.53 cross at (0.53, 0.37), inside a face, away from its edges.
  const std::vector<devfab::SurfaceCurve> curves = {
      devfab_test::straight_curve(s, {0.0, 0.37, 0.0}, {1.0, 0.37, 0.0}, 23, 0),
      devfab_test::straight_curve(s, {0.53, 0.0, 0.0}, {0.53, 1.0, 0.0}, 17, 1)};
  // Without snapping, the curves' points stay exactly on their lines.
  devfab::EmbeddingOptions exact;
  exact.snap = 0.0;
  const devfab::Embedding e = devfab::embed_curves(s, curves, exact);
  expect_faithful(s, e);
  // Four ends on the boundary and one crossing.
  ASSERT_EQ(e.nodes.size(), 5u);
  std::vector<Index> inner;
  for (Index v : e.nodes)
    if (!e.surface.vertex_on_boundary[v]) inner.push_back(v);
  ASSERT_EQ(inner.size(), 1u);
  const Index crossing = inner.front();
  EXPECT_LT((e.surface.positions[crossing] - Eigen::Vector3d(0.53, 0.37, 0.0)).norm(), 1e-12);
  EXPECT_GE(crossing, s.num_vertices());  // a new vertex: the crossing is inside a face
  const Eigen::Vector3d& w = e.vertex_origin[crossing].weights;
  EXPECT_GT(w.minCoeff(), 0.0);
  EXPECT_EQ(count_in(e.curve_vertices[0], crossing), 1u);
  EXPECT_EQ(count_in(e.curve_vertices[1], crossing), 1u);
  // Each curve splits into two arcs there; every vertex of a curve is on its line.
  ASSERT_EQ(e.arcs.size(), 4u);
  for (const auto& arc : e.arcs) {
    EXPECT_TRUE(arc.vertices.front() == crossing || arc.vertices.back() == crossing);
    for (Index v : arc.vertices) {
      const double off_line = arc.path == 0 ? e.surface.positions[v].y() - 0.37 : e.surface.positions[v].x() - 0.53;
      EXPECT_NEAR(off_line, 0.0, 1e-12);
    }
  }
  // The curve edges carry their path; their lengths add up to the lines'.
  double length[2] = {0.0, 0.0};
  for (Index edge = 0; edge < e.surface.num_edges(); ++edge) {
    const Index path = e.edge_path[edge];
    if (path == devfab::invalid_index) continue;
    ASSERT_LT(path, 2u);
    const auto& ends = e.surface.edge_vertices[edge];
    length[path] += (e.surface.positions[ends[1]] - e.surface.positions[ends[0]]).norm();
  }
  EXPECT_NEAR(length[0], 1.0, 1e-12);
  EXPECT_NEAR(length[1], 1.0, 1e-12);

  // Snapping moves points onto edges and vertices by less than the snap weight times a
  // triangle's height (at most a cell, 0.1), and the crossing stays one node.
  const devfab::Embedding snapped = devfab::embed_curves(s, curves);
  expect_faithful(s, snapped);
  EXPECT_EQ(snapped.nodes.size(), 5u);
  const double reach = devfab::EmbeddingOptions{}.snap * 0.1;
  for (const auto& arc : snapped.arcs)
    for (Index v : arc.vertices) {
      const Eigen::Vector3d& q = snapped.surface.positions[v];
      EXPECT_LE(std::abs(arc.path == 0 ? q.y() - 0.37 : q.x() - 0.53), reach);
    }
}

// Two diamond steps of the field graph: one from v across edge (w, x) to y, the other from
// x across edge (v, w) to z. Inside face (v, w, x) they cross, where neither has a point.
TEST(DevfabEmbedding, DiamondStepsCrossAtOneNewVertex) {
  const auto& s = square();
  // Cell (4, 4) with i + j even is split by the diagonal from (4, 4) to (5, 5): faces
  // (a, b, c) and (a, c, d). v = b = (5, 4), w = c = (5, 5), x = a = (4, 4), y = d = (4, 5)
  // across edge (a, c). In face (a, b, c), edge (v, w) = (b, c) borders the cell (5, 4),
  // split by the diagonal from (5, 4) to (6, 5) (i + j odd: (a, b, d), (b, c, d)).
  auto vertex = [](int i, int j) { return static_cast<Index>(j * 11 + i); };
  const Index v = vertex(5, 4), w = vertex(5, 5), x = vertex(4, 4), y = vertex(4, 5), z = vertex(6, 5);
  auto edge_between = [&](Index a, Index b) {
    for (Index k = s.ring_offsets[a]; k < s.ring_offsets[a + 1]; ++k)
      if (s.ring_vertices[k] == b) return s.ring_edges[k];
    return devfab::invalid_index;
  };
  auto middle_of = [&](Index a, Index b) { return devfab::edge_point(s, edge_between(a, b), 0.5); };
  devfab::SurfaceCurve first, second;
  first.path = 0;
  first.points = {devfab::vertex_point(s, v), middle_of(w, x), devfab::vertex_point(s, y)};
  second.path = 1;
  second.points = {devfab::vertex_point(s, x), middle_of(v, w), devfab::vertex_point(s, z)};
  const devfab::Embedding e = devfab::embed_curves(s, {first, second});
  expect_faithful(s, e);
  std::vector<Index> shared;
  for (Index u : e.curve_vertices[0])
    if (count_in(e.curve_vertices[1], u) > 0) shared.push_back(u);
  ASSERT_EQ(shared.size(), 1u);
  const Index crossing = shared.front();
  EXPECT_TRUE(e.vertex_is_node[crossing]);
  // Where the segment from v = (0.5, 0.4) to (0.45, 0.45) meets the one from x = (0.4, 0.4)
  // to (0.5, 0.45): at 2/3 of both, (0.4 + 0.2 / 3, 0.4 + 0.1 / 3).
  EXPECT_LT((e.surface.positions[crossing] - Eigen::Vector3d(0.4 + 0.2 / 3, 0.4 + 0.1 / 3, 0.0)).norm(), 1e-12);
  EXPECT_GT(e.vertex_origin[crossing].weights.minCoeff(), 0.0);
  // Ends and the crossing: five nodes, four arcs.
  EXPECT_EQ(e.nodes.size(), 5u);
  EXPECT_EQ(e.arcs.size(), 4u);
}

TEST(DevfabEmbedding, CurvesThroughAVertexOrAnEdgePointMeetThere) {
  const auto& s = square();
  // Both pass the grid vertex (0.5, 0.5); the second also runs along the grid line x = 0.3,
  // which the first crosses at (0.3, 0.5), another vertex; a third crosses the vertical edge
  // x = 0.8 between y = 0.2 and 0.3 at y = 0.25 along y = 0.25, which a fourth runs along.
  const std::vector<devfab::SurfaceCurve> curves = {
      devfab_test::straight_curve(s, {0.0, 0.5, 0.0}, {1.0, 0.5, 0.0}, 11, 0),
      devfab_test::straight_curve(s, {0.5, 0.0, 0.0}, {0.5, 1.0, 0.0}, 11, 1),
      devfab_test::straight_curve(s, {0.0, 0.25, 0.0}, {1.0, 0.25, 0.0}, 41, 2),
      devfab_test::straight_curve(s, {0.8, 0.0, 0.0}, {0.8, 0.6, 0.0}, 7, 3)};
  const devfab::Embedding e = devfab::embed_curves(s, curves);
  expect_faithful(s, e);
  const Index centre = 5 * 11 + 5;
  EXPECT_TRUE(e.vertex_is_node[centre]);
  EXPECT_EQ(count_in(e.curve_vertices[0], centre), 1u);
  EXPECT_EQ(count_in(e.curve_vertices[1], centre), 1u);
  // y = 0.25 crosses x = 0.5 and x = 0.8 on grid edges: new vertices that both curves pass.
  for (const Eigen::Vector3d& point : {Eigen::Vector3d(0.5, 0.25, 0.0), Eigen::Vector3d(0.8, 0.25, 0.0)}) {
    Index found = devfab::invalid_index;
    for (Index v : e.nodes)
      if ((e.surface.positions[v] - point).norm() < 1e-12) found = v;
    ASSERT_NE(found, devfab::invalid_index) << point.transpose();
    EXPECT_EQ(count_in(e.curve_vertices[2], found), 1u);
  }
  // Nodes: 8 ends, the centre, (0.5, 0.25), (0.8, 0.25), (0.8, 0.5).
  EXPECT_EQ(e.nodes.size(), 12u);
}

}  // namespace
