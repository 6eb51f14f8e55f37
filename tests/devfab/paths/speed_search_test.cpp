// The faster searches against their plain references: loops found with landmark bounds
// cost what the straight-line A* finds, the landmark distances are those of a plain
// Dijkstra, and the local closest-point search returns the closest point of the whole
// surface (brute force over all triangles) for points moved a little off it.
#include "devfab/paths.h"
#include "devfab_test_support.h"

#include <gtest/gtest.h>

#include <limits>
#include <random>

namespace {

const devfab_test::Pipeline& torus() {
  static const devfab_test::Pipeline p = devfab_test::run_pipeline(devfab::make_torus(3.0, 1.0, 60, 24));
  return p;
}

const devfab_test::Pipeline& cylinder() {
  static const devfab_test::Pipeline p = devfab_test::run_pipeline(devfab::make_cylinder(1.0, 3.0, 40, 24));
  return p;
}

// Distances from the source along the arcs, or to it (against them).
enum class Way { from_source, to_source };

// Dijkstra from `source` over the arcs, the reference for the landmark table.
std::vector<double> reference_distances(const devfab::FieldGraph& graph, devfab::Index source, Way way) {
  const bool reverse = way == Way::to_source;
  const std::size_t nodes = graph.num_nodes();
  std::vector<double> distance(nodes, std::numeric_limits<double>::infinity());
  std::vector<std::uint8_t> done(nodes, 0);
  distance[source] = 0.0;
  // O(n^2) selection: slow but obviously right for these small graphs.
  for (std::size_t round = 0; round < nodes; ++round) {
    devfab::Index best = devfab::invalid_index;
    for (devfab::Index x = 0; x < nodes; ++x)
      if (!done[x] && std::isfinite(distance[x]) && (best == devfab::invalid_index || distance[x] < distance[best]))
        best = x;
    if (best == devfab::invalid_index) break;
    done[best] = 1;
    for (devfab::Index x = 0; x < nodes; ++x)
      for (devfab::Index a = graph.arc_offsets()[x]; a < graph.arc_offsets()[x + 1]; ++a) {
        const devfab::Index t = graph.arc_targets()[a];
        // Forward: arcs leaving the settled node; reverse: arcs entering it.
        if (!reverse && x == best) distance[t] = std::min(distance[t], distance[best] + graph.arc_costs()[a]);
        if (reverse && t == best) distance[x] = std::min(distance[x], distance[best] + graph.arc_costs()[a]);
      }
  }
  return distance;
}

TEST(DevfabSpeedSearch, LandmarkDistancesAreTheGraphDistances) {
  const auto& p = cylinder();
  devfab::GraphOptions options;
  options.landmarks = 2;
  const devfab::FieldGraph graph(p.surface, p.field, options);
  ASSERT_EQ(graph.num_landmarks(), 8u);
  for (std::size_t l : {std::size_t{0}, std::size_t{5}}) {
    // The landmark node is the one whose distance from itself is zero.
    devfab::Index landmark = devfab::invalid_index;
    for (devfab::Index x = 0; x < graph.num_nodes() && landmark == devfab::invalid_index; ++x)
      if (graph.distance_from_landmark(l, x) == 0.0f && graph.distance_to_landmark(l, x) == 0.0f) landmark = x;
    ASSERT_NE(landmark, devfab::invalid_index);
    const std::vector<double> from = reference_distances(graph, landmark, Way::from_source);
    const std::vector<double> to = reference_distances(graph, landmark, Way::to_source);
    std::size_t finite = 0;
    for (devfab::Index x = 0; x < graph.num_nodes(); ++x) {
      ASSERT_EQ(std::isfinite(from[x]), std::isfinite(graph.distance_from_landmark(l, x))) << "node " << x;
      ASSERT_EQ(std::isfinite(to[x]), std::isfinite(graph.distance_to_landmark(l, x))) << "node " << x;
      if (std::isfinite(from[x])) {
        ++finite;
        EXPECT_NEAR(graph.distance_from_landmark(l, x), from[x], 1e-6 * (1.0 + from[x]));
      }
      if (std::isfinite(to[x])) {
        EXPECT_NEAR(graph.distance_to_landmark(l, x), to[x], 1e-6 * (1.0 + to[x]));
      }
    }
    EXPECT_GE(finite, 40u);  // more than a ring of the cylinder
  }
}

TEST(DevfabSpeedSearch, LandmarkLoopsCostWhatStraightLineSearchFinds) {
  for (const devfab_test::Pipeline* p : {&torus(), &cylinder()}) {
    devfab::GraphOptions plain;
    plain.landmarks = 0;
    const devfab::FieldGraph reference(p->surface, p->field, plain);
    const devfab::FieldGraph fast(p->surface, p->field);
    ASSERT_EQ(reference.num_landmarks(), 0u);
    ASSERT_GT(fast.num_landmarks(), 0u);
    devfab::TraceWorkspace a(reference.num_nodes()), b(fast.num_nodes());
    const double limit = 4.0 * p->surface.bounding_box_diagonal();
    std::size_t found = 0;
    for (devfab::Index v = 0; v < p->surface.num_vertices(); v += 37) {
      for (devfab::Index d = 0; d < 2; ++d) {
        const devfab::TracedPath slow_loop = devfab::trace_loop(reference, 4 * v + d, a, limit);
        const devfab::TracedPath fast_loop = devfab::trace_loop(fast, 4 * v + d, b, limit);
        ASSERT_EQ(slow_loop.nodes.empty(), fast_loop.nodes.empty()) << "source " << 4 * v + d;
        if (slow_loop.nodes.empty()) continue;
        ++found;
        EXPECT_NEAR(fast_loop.cost, slow_loop.cost, 1e-9 * slow_loop.cost) << "source " << 4 * v + d;
        EXPECT_EQ(fast_loop.nodes.front(), fast_loop.nodes.back());
        // The path's cost is the sum of its arcs.
        double sum = 0.0;
        for (std::size_t i = 0; i + 1 < fast_loop.nodes.size(); ++i) {
          double arc = std::numeric_limits<double>::infinity();
          const devfab::Index x = fast_loop.nodes[i];
          for (devfab::Index k = fast.arc_offsets()[x]; k < fast.arc_offsets()[x + 1]; ++k)
            if (fast.arc_targets()[k] == fast_loop.nodes[i + 1]) arc = std::min(arc, fast.arc_costs()[k]);
          sum += arc;
        }
        EXPECT_NEAR(sum, fast_loop.cost, 1e-9 * fast_loop.cost);
      }
    }
    EXPECT_GT(found, 10u);
  }
}

TEST(DevfabSpeedSearch, LocalClosestPointIsTheGlobalOne) {
  const auto& p = torus();
  const double edge = p.surface.mean_edge_length();
  std::mt19937 generator(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_int_distribution<devfab::Index> pick(0, static_cast<devfab::Index>(p.surface.num_faces() - 1));
  double worst = 0.0;
  for (int trial = 0; trial < 300; ++trial) {
    devfab::Index face = pick(generator);
    const auto& t = p.surface.triangles[face];
    // A point of the face, and one moved from it by up to an edge length.
    const double u = 0.5 * (1.0 + unit(generator)), w = 0.5 * (1.0 + unit(generator)) * (1.0 - u);
    const Eigen::Vector3d on = p.surface.positions[t[0]] + u * (p.surface.positions[t[1]] - p.surface.positions[t[0]]) +
                               w * (p.surface.positions[t[2]] - p.surface.positions[t[0]]);
    const Eigen::Vector3d moved = on + edge * Eigen::Vector3d(unit(generator), unit(generator), unit(generator));
    const Eigen::Vector3d closest = devfab::closest_point_near(p.surface, moved, on, face);
    const double reference = devfab_test::distance_to_surface(p.surface, moved);
    worst = std::max(worst, std::abs((closest - moved).norm() - reference));
    // The answer lies on the face it names.
    const auto& s = p.surface.triangles[face];
    EXPECT_NEAR(devfab_test::point_triangle_distance(closest, p.surface.positions[s[0]], p.surface.positions[s[1]],
                                                     p.surface.positions[s[2]]),
                0.0, 1e-12);
  }
  std::printf("largest difference to the brute-force distance: %.3g edge lengths\n", worst / edge);
  EXPECT_LT(worst, 1e-12 * edge);
}

}  // namespace
