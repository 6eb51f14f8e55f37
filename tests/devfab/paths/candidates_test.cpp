// Candidate sources and their filter: farthest-point sampling by its definition, the
// deviation and length each traced path carries against a cylinder's known rings, no arc
// into a singular vertex, and the filter's rules (deviation, length, a path that touches
// itself).
#include "devfab/paths.h"
#include "devfab_test_support.h"

#include <gtest/gtest.h>

#include <limits>

namespace {

using fabcore::pi;

constexpr int around = 40;
constexpr int rings = 24;

const devfab_test::Pipeline& cylinder() {
  static const devfab_test::Pipeline p = devfab_test::run_pipeline(devfab::make_cylinder(1.0, 3.0, around, rings));
  return p;
}

// Each chosen vertex is the one farthest from those chosen before it (the first the one
// farthest from the bounding-box centre), checked by brute force.
TEST(DevfabCandidates, FarthestPointSamplingFollowsItsDefinition) {
  const auto& p = cylinder();
  std::vector<devfab::Index> all(p.surface.num_vertices());
  for (devfab::Index v = 0; v < all.size(); ++v) all[v] = v;
  const std::vector<devfab::Index> chosen = devfab::farthest_point_sample(p.surface, all, 30);
  ASSERT_EQ(chosen.size(), 30u);
  // The first is on a rim circle: sqrt(1 + 1.5^2) from the centre (0, 0, 1.5).
  EXPECT_NEAR((p.surface.positions[chosen[0]] - Eigen::Vector3d(0, 0, 1.5)).norm(), std::sqrt(1.0 + 2.25), 1e-12);
  for (std::size_t k = 1; k < chosen.size(); ++k) {
    auto distance_to_chosen = [&](devfab::Index v) {
      double d = std::numeric_limits<double>::infinity();
      for (std::size_t j = 0; j < k; ++j) d = std::min(d, (p.surface.positions[v] - p.surface.positions[chosen[j]]).norm());
      return d;
    };
    double farthest = 0.0;
    for (devfab::Index v : all) farthest = std::max(farthest, distance_to_chosen(v));
    EXPECT_NEAR(distance_to_chosen(chosen[k]), farthest, 1e-12) << k;
  }
  // The second is on the other rim, across the axis: within a half step of the antipode
  // (the rows are staggered by half a step), 2 sqrt(1 + 1.5^2) away.
  EXPECT_NEAR((p.surface.positions[chosen[1]] - p.surface.positions[chosen[0]]).norm(), 2.0 * std::sqrt(3.25),
              2.0 * std::sqrt(3.25) * (1.0 - std::cos(pi / (2 * around))) + 1e-12);
  // Asking for more than there are gives each once.
  const std::vector<devfab::Index> few = {3, 50, 700};
  EXPECT_EQ(devfab::farthest_point_sample(p.surface, few, 10).size(), 3u);
}

// A ring loop of the cylinder follows the field exactly: its length is the 40-gon's
// perimeter and its deviation from the field nearly nil. An axial border path zig-zags
// over the staggered rows: its length and deviations are those of its steps, measured here
// against the axis (the field's direction on a cylinder).
TEST(DevfabCandidates, TracedPathsCarryTheirLengthAndDeviation) {
  const auto& p = cylinder();
  const devfab::FieldGraph graph(p.surface, p.field);
  devfab::TraceWorkspace workspace(graph.num_nodes());
  const devfab::Index v = static_cast<devfab::Index>(10 * around + 3);
  const Eigen::Vector3d& x = p.surface.positions[v];
  const Eigen::Vector3d around_axis(-x.y(), x.x(), 0.0);
  devfab::Index ring_node = 4 * v, axial_node = 4 * static_cast<devfab::Index>(5);
  for (devfab::Index d = 1; d < 4; ++d) {
    if (graph.direction(4 * v + d).dot(around_axis) > graph.direction(ring_node).dot(around_axis)) ring_node = 4 * v + d;
    if (graph.direction(4 * 5 + d).z() > graph.direction(axial_node).z()) axial_node = 4 * 5 + d;
  }
  const devfab::TracedPath loop = devfab::trace_loop(graph, ring_node, workspace);
  ASSERT_FALSE(loop.nodes.empty());
  EXPECT_NEAR(loop.length, 2.0 * around * std::sin(pi / around), 1e-5);  // float lengths
  EXPECT_LT(loop.max_deviation, 0.1 * pi / 180.0);
  EXPECT_LE(loop.mean_deviation, loop.max_deviation);
  const devfab::TracedPath axial = devfab::trace_border_path(graph, axial_node, workspace);
  ASSERT_FALSE(axial.nodes.empty());
  // The steps join the path's vertices (a diamond step crosses a face straight).
  std::vector<Eigen::Vector3d> points;
  for (std::size_t i = 0; i < axial.nodes.size(); ++i) points.push_back(p.surface.positions[axial.vertex(i)]);
  double length = 0.0, weighted = 0.0, largest = 0.0;
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const Eigen::Vector3d step = points[i + 1] - points[i];
    const Eigen::Vector3d radial = Eigen::Vector3d(points[i].x(), points[i].y(), 0.0).normalized();
    const Eigen::Vector3d tangent = step - step.dot(radial) * radial;  // in the vertex tangent plane
    const double angle = std::acos(std::min(1.0, std::abs(tangent.normalized().z())));
    length += step.norm();
    weighted += angle * step.norm();
    largest = std::max(largest, angle);
  }
  EXPECT_GE(length, 3.0);
  EXPECT_NEAR(axial.length, length, 1e-5);
  EXPECT_NEAR(axial.max_deviation, largest, 1e-3);  // the field's own error on the axis
  EXPECT_NEAR(axial.mean_deviation, weighted / length, 1e-3);
}

// The ellipsoid's field has its 8 singularities; no arc of the graph ends at one.
TEST(DevfabCandidates, NoArcEntersASingularVertex) {
  const auto p = devfab_test::run_pipeline(devfab::make_ellipsoid(1.0, 1.0, 1.0, 3));
  ASSERT_EQ(p.field.singularities.size(), 8u);
  const devfab::FieldGraph graph(p.surface, p.field);
  std::vector<std::uint8_t> singular(p.surface.num_vertices(), 0);
  for (const auto& s : p.field.singularities) singular[s.vertex] = 1;
  std::size_t into = 0;
  for (devfab::Index target : graph.arc_targets()) into += singular[target / 4];
  EXPECT_EQ(into, 0u);
  ASSERT_EQ(graph.arc_angles().size(), graph.arc_targets().size());
  for (float angle : graph.arc_angles()) EXPECT_LE(angle, 50.0 * pi / 180.0 + 1e-6);  // the graph's widest step
}

devfab::TracedPath path_of(std::vector<devfab::Index> nodes, bool loop, double length, double mean, double max) {
  devfab::TracedPath path;
  path.nodes = std::move(nodes);
  path.loop = loop;
  path.length = length;
  path.mean_deviation = mean;
  path.max_deviation = max;
  return path;
}

TEST(DevfabCandidates, FilterDropsStrayShortAndSelfTouchingPaths) {
  const auto& p = cylinder();
  const devfab::FieldGraph graph(p.surface, p.field);
  const double edge = p.surface.mean_edge_length();
  const double degree = pi / 180.0;
  const devfab::TracedPath good = path_of({4, 8, 12, 16, 4}, true, 10.0 * edge, 5 * degree, 30 * degree);
  // A loop's return to its start is no touch; a vertex passed twice (in any direction) is.
  EXPECT_FALSE(devfab::touches_itself(good));
  const devfab::TracedPath touching = path_of({4, 8, 12, 8 + 1, 16}, false, 10.0 * edge, 0.0, 0.0);
  EXPECT_TRUE(devfab::touches_itself(touching));
  const devfab::TracedPath stray_mean = path_of({20, 24, 28}, false, 10.0 * edge, 21 * degree, 30 * degree);
  const devfab::TracedPath stray_step = path_of({20, 24, 28}, false, 10.0 * edge, 5 * degree, 46 * degree);
  const devfab::TracedPath short_path = path_of({20, 24, 28}, false, 5.9 * edge, 0.0, 0.0);
  const devfab::TracedPath long_enough = path_of({20, 24, 28}, false, 6.1 * edge, 0.0, 0.0);
  const std::vector<devfab::TracedPath> kept =
      devfab::filter_candidates(graph, {good, touching, stray_mean, stray_step, short_path, long_enough});
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_EQ(kept[0].nodes, good.nodes);
  EXPECT_EQ(kept[1].length, long_enough.length);
}

}  // namespace
