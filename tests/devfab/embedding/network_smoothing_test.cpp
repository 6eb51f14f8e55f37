// Smoothing on the embedded network: arcs straighten their zig-zags on the surface without
// sliding (a loop on a cone stays at its height, points keep their share of the arc
// length) and every node stays exactly where it was.
#include "devfab/embedding.h"
#include "devfab_test_support.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using devfab::Index;
using fabcore::pi;

constexpr int around = 48;
constexpr int rings = 30;
constexpr double height = 3.0;

const devfab::TriangleSurface& cone() {
  static const devfab::TriangleSurface s = devfab::prepare_surface(devfab::make_cone(1.5, 0.5, height, around, rings),
                                                                   "cone", [] {
                                                                     devfab::PrepareOptions options;
                                                                     options.allow_remesh = false;
                                                                     return options;
                                                                   }());
  return s;
}

Index ring_vertex(int ring, int i) { return static_cast<Index>(ring * around + ((i % around) + around) % around); }

double angle_of(const Eigen::Vector3d& p) { return std::atan2(p.y(), p.x()); }

// A loop zig-zagging between rings 12 and 13 (the offset rows make each step an edge) ends
// as the circle half way between them. The pair of steps with mu = -lambda shrinks a circle
// of N points per iteration by about lambda^2 (1 - cos(2 pi / N))^2 r, 2e-5 r here, where a
// plain Laplacian step would pull it lambda (1 - cos(2 pi / N)) r towards the axis, which
// the cone turns into 1.3e-3 of height per iteration up its slope (13 times the bound
// below over the 10 iterations).
TEST(DevfabNetworkSmoothing, ConeLoopStaysAtItsHeight) {
  const auto& s = cone();
  std::vector<devfab::SurfacePoint> points;
  for (int i = 0; i < around; ++i) {
    points.push_back(devfab::vertex_point(s, ring_vertex(12, i)));
    points.push_back(devfab::vertex_point(s, ring_vertex(13, i)));
  }
  const double middle = 0.5 * (s.positions[ring_vertex(12, 0)].z() + s.positions[ring_vertex(13, 0)].z());
  const std::vector<devfab::SurfacePoint> smoothed = devfab::smooth_surface_curve(s, points, true);
  ASSERT_EQ(smoothed.size(), points.size());
  const double step = pi / around;  // between consecutive points of the zig-zag
  for (std::size_t k = 0; k < smoothed.size(); ++k) {
    const Eigen::Vector3d p = devfab::point_position(s, smoothed[k]);
    EXPECT_NEAR(p.z(), middle, 1e-3) << k;
    EXPECT_LT(devfab_test::distance_to_surface(s, p), 1e-12);
    // No sliding along the loop: each point stays at its share of the arc length.
    EXPECT_NEAR(std::remainder(angle_of(p) - step * static_cast<double>(k), 2.0 * pi), 0.0, 0.05 * step) << k;
  }
}

// An open zig-zag up the cone (ring r alternately at angles 0 and half a step) keeps its two
// ends bit for bit and loses its zig-zag: away from the pinned ends (a few points, where the
// filter cannot reach), the points settle on the zig-zag's middle, the generator at a
// quarter step, within a tenth of its amplitude.
TEST(DevfabNetworkSmoothing, OpenArcKeepsItsEndsAndStraightens) {
  const auto& s = cone();
  std::vector<devfab::SurfacePoint> points;
  for (int ring = 0; ring < rings; ++ring) points.push_back(devfab::vertex_point(s, ring_vertex(ring, 0)));
  const std::vector<devfab::SurfacePoint> smoothed = devfab::smooth_surface_curve(s, points, false);
  ASSERT_EQ(smoothed.size(), points.size());
  EXPECT_EQ(devfab::point_position(s, smoothed.front()), s.positions[ring_vertex(0, 0)]);
  EXPECT_EQ(devfab::point_position(s, smoothed.back()), s.positions[ring_vertex(rings - 1, 0)]);
  const double amplitude = 0.5 * (pi / around);  // half of the zig-zag in angle
  for (std::size_t k = 4; k + 4 < smoothed.size(); ++k)
    EXPECT_NEAR(angle_of(devfab::point_position(s, smoothed[k])), amplitude, 0.1 * amplitude) << k;
}

// The arcs of an embedded network (a loop along ring 12 and a zig-zag path up the cone,
// crossing at one vertex) are smoothed between their nodes: each smoothed arc starts and ends
// exactly at its nodes.
TEST(DevfabNetworkSmoothing, NodesStayWhereTheyAre) {
  const auto& s = cone();
  devfab::SurfaceCurve loop, up;
  loop.closed = true;
  loop.path = 0;
  for (int i = 0; i < around; ++i) loop.points.push_back(devfab::vertex_point(s, ring_vertex(12, i)));
  up.path = 1;
  for (int ring = 0; ring < rings; ++ring) up.points.push_back(devfab::vertex_point(s, ring_vertex(ring, 5)));
  const devfab::Embedding raw = devfab::embed_curves(s, {loop, up});
  // Ends of the path on the two rims, and its crossing with the loop.
  ASSERT_EQ(raw.nodes.size(), 3u);
  ASSERT_EQ(raw.arcs.size(), 3u);
  const std::vector<devfab::SurfaceCurve> smoothed = devfab::smooth_network(s, raw);
  ASSERT_EQ(smoothed.size(), raw.arcs.size());
  for (std::size_t a = 0; a < raw.arcs.size(); ++a) {
    EXPECT_FALSE(smoothed[a].closed);
    EXPECT_EQ(smoothed[a].path, raw.arcs[a].path);
    EXPECT_EQ(devfab::point_position(s, smoothed[a].points.front()), raw.surface.positions[raw.arcs[a].vertices.front()]);
    EXPECT_EQ(devfab::point_position(s, smoothed[a].points.back()), raw.surface.positions[raw.arcs[a].vertices.back()]);
  }
  // Embedded again, the smoothed arcs meet at the same three nodes.
  const devfab::Embedding final_embedding = devfab::embed_curves(s, smoothed);
  ASSERT_EQ(final_embedding.nodes.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k)
    EXPECT_LT((final_embedding.surface.positions[final_embedding.nodes[k]] - raw.surface.positions[raw.nodes[k]]).norm(),
              1e-12);
}

}  // namespace
