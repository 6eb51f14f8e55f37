// Field graph and tracing on a cylinder: loops close around it, border paths run from
// one rim to the other, the tangential-crossing test tells parallel from orthogonal
// meetings, and smoothed paths stay on the surface.
#include "devfab/paths.h"
#include "devfab_test_support.h"

#include <gtest/gtest.h>

namespace {

using fabcore::pi;

constexpr int around = 40;
constexpr int rings = 24;
constexpr double height = 3.0;

const devfab_test::Pipeline& cylinder() {
  static const devfab_test::Pipeline p = devfab_test::run_pipeline(devfab::make_cylinder(1.0, height, around, rings));
  return p;
}

// The node of vertex v whose direction is closest to `target`.
devfab::Index node_towards(const devfab::FieldGraph& graph, devfab::Index v, const Eigen::Vector3d& target) {
  devfab::Index best = 4 * v;
  for (devfab::Index d = 1; d < 4; ++d)
    if (graph.direction(4 * v + d).dot(target) > graph.direction(best).dot(target)) best = 4 * v + d;
  return best;
}

devfab::Index vertex_at(int ring, int i) { return static_cast<devfab::Index>(ring * around + i); }

// Signed turns of the path around the z axis.
double winding(const std::vector<Eigen::Vector3d>& points) {
  double total = 0.0;
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const double a = std::atan2(points[i].y(), points[i].x());
    const double b = std::atan2(points[i + 1].y(), points[i + 1].x());
    total += std::remainder(b - a, 2.0 * pi);
  }
  return total / (2.0 * pi);
}

TEST(DevfabTracing, LoopsCloseAroundTheCylinder) {
  const auto& p = cylinder();
  const devfab::FieldGraph graph(p.surface, p.field);
  devfab::TraceWorkspace workspace(graph.num_nodes());
  for (int ring : {3, 11, 20}) {
    const devfab::Index v = vertex_at(ring, 7);
    const Eigen::Vector3d& x = p.surface.positions[v];
    const devfab::Index source = node_towards(graph, v, Eigen::Vector3d(-x.y(), x.x(), 0.0));
    const devfab::TracedPath loop = devfab::trace_loop(graph, source, workspace);
    ASSERT_FALSE(loop.nodes.empty()) << "ring " << ring;
    EXPECT_TRUE(loop.loop);
    EXPECT_EQ(loop.nodes.front(), loop.nodes.back());
    const auto points = devfab::path_points(p.surface, loop);
    EXPECT_NEAR(std::abs(winding(points)), 1.0, 1e-9) << "ring " << ring;
    // A field-aligned loop stays on its ring: the shortest loop there is the ring itself.
    for (const auto& q : points) EXPECT_NEAR(q.z(), x.z(), 1e-12);
    EXPECT_EQ(loop.nodes.size(), static_cast<std::size_t>(around + 1));
    // Its cost is its length (up to the tiny penalty of the field's numerical deviation).
    EXPECT_NEAR(loop.cost, 2.0 * around * std::sin(pi / around), 1e-6);
  }
}

TEST(DevfabTracing, BorderPathsRunFromRimToRim) {
  const auto& p = cylinder();
  const devfab::FieldGraph graph(p.surface, p.field);
  devfab::TraceWorkspace workspace(graph.num_nodes());
  const devfab::Index v = vertex_at(0, 5);
  const devfab::Index source = node_towards(graph, v, Eigen::Vector3d::UnitZ());
  ASSERT_TRUE(graph.enters(source));
  const devfab::TracedPath path = devfab::trace_border_path(graph, source, workspace);
  ASSERT_FALSE(path.nodes.empty());
  EXPECT_FALSE(path.loop);
  const auto points = devfab::path_points(p.surface, path);
  EXPECT_NEAR(points.front().z(), 0.0, 1e-12);
  EXPECT_NEAR(points.back().z(), height, 1e-12);
  EXPECT_TRUE(graph.exits(path.nodes.back()));
  for (std::size_t i = 0; i + 1 < points.size(); ++i) EXPECT_GT(points[i + 1].z(), points[i].z());
  EXPECT_LT(std::abs(winding(points)), 0.05);  // stays along the axis
}

TEST(DevfabTracing, TangentialCrossingTellsParallelFromOrthogonal) {
  const auto& p = cylinder();
  const devfab::FieldGraph graph(p.surface, p.field);
  devfab::TraceWorkspace workspace(graph.num_nodes());
  auto loop_from = [&](int ring, int i) {
    const devfab::Index v = vertex_at(ring, i);
    const Eigen::Vector3d& x = p.surface.positions[v];
    return devfab::trace_loop(graph, node_towards(graph, v, Eigen::Vector3d(-x.y(), x.x(), 0.0)), workspace);
  };
  const devfab::TracedPath loop_a = loop_from(8, 0);
  const devfab::TracedPath loop_b = loop_from(8, 20);  // the same ring from elsewhere
  const devfab::TracedPath loop_c = loop_from(14, 3);  // another ring
  const devfab::TracedPath axial = devfab::trace_border_path(
      graph, node_towards(graph, vertex_at(0, 9), Eigen::Vector3d::UnitZ()), workspace);
  ASSERT_FALSE(loop_a.nodes.empty());
  ASSERT_FALSE(loop_b.nodes.empty());
  ASSERT_FALSE(loop_c.nodes.empty());
  ASSERT_FALSE(axial.nodes.empty());
  EXPECT_TRUE(devfab::cross_tangentially(loop_a, loop_b));
  EXPECT_FALSE(devfab::cross_tangentially(loop_a, loop_c));
  // The axial path meets the loop at a vertex of ring 8, orthogonally.
  std::size_t shared = 0;
  for (std::size_t i = 0; i < axial.nodes.size(); ++i)
    for (std::size_t j = 0; j < loop_a.nodes.size(); ++j) shared += axial.vertex(i) == loop_a.vertex(j) ? 1 : 0;
  EXPECT_GE(shared, 1u);
  EXPECT_FALSE(devfab::cross_tangentially(loop_a, axial));
  EXPECT_FALSE(devfab::cross_tangentially(axial, loop_a));
  EXPECT_TRUE(devfab::cross_tangentially(axial, axial));
}

TEST(DevfabTracing, SmoothedPathsStayOnTheSurfaceAndNeverCrossTangentially) {
  const auto& p = cylinder();
  const devfab::FieldGraph graph(p.surface, p.field);
  const std::vector<devfab::TracedPath> candidates =
      devfab::trace_candidates(graph, 60, 4.0 * p.surface.bounding_box_diagonal());
  // Half of the loop sources head along the axis, where an open cylinder has no loop.
  ASSERT_GE(candidates.size(), 40u);
  std::size_t loops = 0;
  for (const auto& c : candidates) loops += c.loop ? 1 : 0;
  EXPECT_GT(loops, 10u);
  EXPECT_GT(candidates.size() - loops, 10u);

  const std::vector<devfab::TracedPath> kept = devfab::select_compatible_paths(candidates);
  ASSERT_GE(kept.size(), 4u);
  const devfab::SurfaceProjector projector(p.surface);
  const double diagonal = p.surface.bounding_box_diagonal();
  std::vector<std::vector<Eigen::Vector3d>> smoothed;
  double farthest = 0.0;
  for (const auto& path : kept) {
    smoothed.push_back(devfab::smooth_path(p.surface, projector, path));
    for (const auto& q : smoothed.back()) farthest = std::max(farthest, devfab_test::distance_to_surface(p.surface, q));
  }
  std::printf("%zu candidates, %zu kept; farthest smoothed point %.3g bounding-box diagonals off the surface\n",
              candidates.size(), kept.size(), farthest / diagonal);
  EXPECT_LE(farthest, 1e-6 * diagonal);

  // Where two kept smoothed paths come close, they cross at a wide angle, never run along.
  const double near = 0.5 * p.surface.mean_edge_length();
  double narrowest = pi / 2;
  for (std::size_t a = 0; a < smoothed.size(); ++a)
    for (std::size_t b = a + 1; b < smoothed.size(); ++b)
      for (std::size_t i = 0; i + 1 < smoothed[a].size(); ++i)
        for (std::size_t j = 0; j + 1 < smoothed[b].size(); ++j) {
          if ((smoothed[a][i] - smoothed[b][j]).norm() > near) continue;
          const Eigen::Vector3d u = (smoothed[a][i + 1] - smoothed[a][i]).normalized();
          const Eigen::Vector3d w = (smoothed[b][j + 1] - smoothed[b][j]).normalized();
          narrowest = std::min(narrowest, std::acos(std::min(1.0, std::abs(u.dot(w)))));
        }
  std::printf("narrowest meeting angle of kept paths: %.1f degrees\n", narrowest * 180 / pi);
  EXPECT_GT(narrowest, 45.0 * pi / 180.0);

  // Smoothing leaves a ring loop on its ring and on the cylinder.
  for (std::size_t k = 0; k < kept.size(); ++k) {
    if (!kept[k].loop) continue;
    const double z = p.surface.positions[kept[k].vertex(0)].z();
    for (const auto& q : smoothed[k]) {
      EXPECT_NEAR(q.z(), z, 1e-9);
      EXPECT_GT(std::hypot(q.x(), q.y()), std::cos(pi / around) - 1e-9);
    }
  }
}

}  // namespace
