// Preparation serves the error bound of the layout: the remeshing edge follows emax, sharp
// edges survive the remeshing, and the distance to the input is measured.
#include "devfab/prepare.h"
#include "devfab/procedural.h"
#include "devfab_test_support.h"

#include <gtest/gtest.h>

namespace {

TEST(DevfabPrepareBound, TargetEdgeFollowsEmaxAndTheDistanceIsMeasured) {
  // 16 x 8 vertices: edges of about 0.4, over a tenth of the diagonal (sqrt(2^2 + 2^2 + 3^2)).
  const fabcore::MeshData mesh = devfab::make_cylinder(1.0, 3.0, 16, 8);
  devfab::PrepareOptions options;
  options.force_remesh = true;
  options.target_edge_fraction = 0.05;
  options.error_bound = 0.03;  // the smaller of the two decides
  devfab::PrepareReport report;
  const devfab::TriangleSurface s = devfab::prepare_surface(mesh, "cylinder", options, &report);
  const double diagonal = std::sqrt(4.0 + 4.0 + 9.0);
  ASSERT_TRUE(report.remeshed);
  EXPECT_NEAR(report.target_edge_length, 0.03 * diagonal, 1e-12);
  EXPECT_NEAR(s.mean_edge_length(), report.target_edge_length, 0.35 * report.target_edge_length);
  // The remeshed vertices lie on the input and its edges (at most 4/3 of the target) cut its
  // creases of 22.5 degrees: no point is farther from it than half such an edge times
  // tan(11.25 degrees), 0.13 target lengths.
  EXPECT_GT(report.distance, 0.0);
  EXPECT_LE(report.distance, 0.13 * report.target_edge_length);
  // Brute force from the vertices of the input to the prepared surface (one direction of
  // the distance, at the input's vertices).
  const devfab::TriangleSurface input = [&] {
    devfab::PrepareOptions plain;
    plain.allow_remesh = false;
    return devfab::prepare_surface(mesh, "cylinder", plain);
  }();
  double farthest = 0.0;
  for (const auto& p : input.positions) farthest = std::max(farthest, devfab_test::distance_to_surface(s, p));
  EXPECT_LE(farthest, report.distance + 1e-9);
}

TEST(DevfabPrepareBound, SharpEdgesSurviveTheRemeshing) {
  // A square plate folded by 90 degrees along x = 1: every remeshed face still lies in one
  // of the two planes (a crease rounded off by the remeshing would leave faces in neither).
  fabcore::MeshData mesh = devfab::make_square(2.0, 8);
  for (auto& p : mesh.positions)
    if (p.x() > 1.0) p = Eigen::Vector3d(1.0, p.y(), p.x() - 1.0);
  devfab::PrepareOptions options;
  options.force_remesh = true;
  options.target_edge_fraction = 0.05;
  devfab::PrepareReport report;
  const devfab::TriangleSurface s = devfab::prepare_surface(mesh, "fold", options, &report);
  ASSERT_TRUE(report.remeshed);
  EXPECT_GE(report.sharp_edges, 4u);
  std::size_t off_planes = 0;
  for (devfab::Index f = 0; f < s.num_faces(); ++f) {
    bool flat = true, upright = true;
    for (devfab::Index v : s.triangles[f]) {
      flat = flat && std::abs(s.positions[v].z()) < 1e-9;
      upright = upright && std::abs(s.positions[v].x() - 1.0) < 1e-9;
    }
    if (!flat && !upright) ++off_planes;
  }
  EXPECT_EQ(off_planes, 0u);
  // The same two planes: the measured distance is within the measure's error bound, a
  // tenth of the target edge.
  EXPECT_LE(report.distance, 0.1 * report.target_edge_length + 1e-12);
}

// A cube of six quadrilaterals is coarse (under minimum_faces) and all its twelve edges are
// sharp: they are its features, not noise, and every remeshed face lies on one of its six
// planes.
TEST(DevfabPrepareBound, CoarsePolyhedronKeepsItsSharpEdges) {
  fabcore::MeshData cube;
  for (int i = 0; i < 8; ++i) cube.positions.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  const devfab::Index quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  cube.face_offsets.push_back(0);
  for (const auto& q : quads) {
    cube.face_vertices.insert(cube.face_vertices.end(), q, q + 4);
    cube.face_offsets.push_back(static_cast<devfab::Index>(cube.face_vertices.size()));
  }
  devfab::PrepareOptions options;
  options.target_edge_fraction = 0.05;
  devfab::PrepareReport report;
  const devfab::TriangleSurface s = devfab::prepare_surface(cube, "cube", options, &report);
  ASSERT_TRUE(report.remeshed);
  for (const auto& repair : report.repairs) EXPECT_EQ(repair.find("noise"), std::string::npos) << repair;
  EXPECT_EQ(report.sharp_edges, 12u);  // of the input, before the splits
  std::size_t off_planes = 0;
  for (devfab::Index f = 0; f < s.num_faces(); ++f) {
    bool on_a_plane = false;
    for (int axis = 0; axis < 3; ++axis)
      for (double side : {0.0, 1.0}) {
        bool all = true;
        for (devfab::Index v : s.triangles[f]) all = all && std::abs(s.positions[v][axis] - side) < 1e-9;
        on_a_plane = on_a_plane || all;
      }
    off_planes += on_a_plane ? 0 : 1;
  }
  EXPECT_EQ(off_planes, 0u);
}

// The cube's feature lines are its twelve edges, each a chain from one corner to another
// along the edge; the fold's is its crease, from boundary to boundary.
TEST(DevfabPrepareBound, FeatureLinesAreTheCreases) {
  fabcore::MeshData cube;
  for (int i = 0; i < 8; ++i) cube.positions.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  const devfab::Index quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  cube.face_offsets.push_back(0);
  for (const auto& q : quads) {
    cube.face_vertices.insert(cube.face_vertices.end(), q, q + 4);
    cube.face_offsets.push_back(static_cast<devfab::Index>(cube.face_vertices.size()));
  }
  devfab::PrepareOptions options;
  options.target_edge_fraction = 0.05;
  const devfab::TriangleSurface s = devfab::prepare_surface(cube, "cube", options);
  const auto lines = devfab::feature_lines(s, options);
  ASSERT_EQ(lines.size(), 12u);
  for (const auto& chain : lines) {
    ASSERT_GE(chain.size(), 2u);
    const Eigen::Vector3d a = s.positions[chain.front()], b = s.positions[chain.back()];
    // Corners: every coordinate 0 or 1; one apart.
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(std::min(std::abs(a[k]), std::abs(a[k] - 1.0)), 0.0, 1e-9);
      EXPECT_NEAR(std::min(std::abs(b[k]), std::abs(b[k] - 1.0)), 0.0, 1e-9);
    }
    EXPECT_NEAR((b - a).norm(), 1.0, 1e-9);
    for (devfab::Index v : chain) {
      const Eigen::Vector3d p = s.positions[v];
      EXPECT_NEAR(((p - a) - (p - a).dot(b - a) * (b - a)).norm(), 0.0, 1e-9);
    }
  }
  // A smooth surface has none.
  EXPECT_TRUE(devfab::feature_lines(devfab_test::run_pipeline(devfab::make_torus(3.0, 1.0, 64, 20)).surface).empty());
}

}  // namespace
