// Patches of embedded networks: flood fill between paths, the patch cut open along them,
// its topology (a disk has one boundary loop and Euler characteristic 1), its corners and
// sides, on surfaces where the answer is known.
#include "devfab/embedding.h"
#include "devfab/patches.h"
#include "devfab_test_support.h"

#include <gtest/gtest.h>

namespace {

using devfab::Index;

devfab::TriangleSurface prepared(const fabcore::MeshData& mesh) {
  devfab::PrepareOptions options;
  options.allow_remesh = false;
  return devfab::prepare_surface(mesh, "test", options);
}

devfab::SurfaceCurve vertex_curve(const devfab::TriangleSurface& s, const std::vector<Index>& vertices, bool closed,
                                  Index path) {
  devfab::SurfaceCurve curve;
  curve.closed = closed;
  curve.path = path;
  for (Index v : vertices) curve.points.push_back(devfab::vertex_point(s, v));
  return curve;
}

TEST(DevfabPatches, SquareIsOneDiskWithFourSides) {
  const devfab::TriangleSurface s = prepared(devfab::make_square(1.0, 8));
  const devfab::Embedding e = devfab::embed_curves(s, {});
  const devfab::PatchLayout layout = devfab::build_patches(e);
  ASSERT_EQ(layout.patches.size(), 1u);
  const devfab::Patch& patch = layout.patches[0];
  EXPECT_TRUE(patch.disk);
  EXPECT_EQ(patch.euler_characteristic, 1);
  EXPECT_EQ(patch.corners.size(), 4u);
  EXPECT_EQ(patch.arcs, 4u);
  EXPECT_EQ(patch.boundary_loops.front().size(), 32u);
}

TEST(DevfabPatches, LineAcrossTheSquareMakesTwoQuadrilaterals) {
  const devfab::TriangleSurface s = prepared(devfab::make_square(1.0, 10));
  const devfab::Embedding e =
      devfab::embed_curves(s, {devfab_test::straight_curve(s, {0.53, 0.0, 0.0}, {0.53, 1.0, 0.0}, 21, 0)});
  const devfab::PatchLayout layout = devfab::build_patches(e);
  ASSERT_EQ(layout.patches.size(), 2u);
  double areas[2] = {0.0, 0.0};
  for (std::size_t p = 0; p < 2; ++p) {
    EXPECT_TRUE(layout.patches[p].disk);
    EXPECT_EQ(layout.patches[p].arcs, 4u);
    for (Index f : layout.patches[p].faces) areas[p] += e.surface.face_area(f);
  }
  EXPECT_NEAR(std::min(areas[0], areas[1]), 0.47, 1e-9);
  EXPECT_NEAR(std::max(areas[0], areas[1]), 0.53, 1e-9);
}

constexpr int around = 32;
constexpr int rings = 12;
Index ring_vertex(int ring, int i) { return static_cast<Index>(ring * around + ((i % around) + around) % around); }

TEST(DevfabPatches, CylinderNeedsACutToBeADisk) {
  const devfab::TriangleSurface s = prepared(devfab::make_cylinder(1.0, 2.0, around, rings));
  {
    const devfab::PatchLayout layout = devfab::build_patches(devfab::embed_curves(s, {}));
    ASSERT_EQ(layout.patches.size(), 1u);
    EXPECT_FALSE(layout.patches[0].disk);  // an annulus
    EXPECT_EQ(layout.patches[0].boundary_loops.size(), 2u);
    EXPECT_EQ(layout.patches[0].euler_characteristic, 0);
  }
  std::vector<Index> up;
  for (int ring = 0; ring < rings; ++ring) up.push_back(ring_vertex(ring, 3));
  {
    // Cut open along a path from rim to rim: one disk, whose boundary passes the path twice
    // (every path vertex has two copies) and turns at the four ends.
    const devfab::Embedding e = devfab::embed_curves(s, {vertex_curve(s, up, false, 0)});
    const devfab::PatchLayout layout = devfab::build_patches(e);
    ASSERT_EQ(layout.patches.size(), 1u);
    const devfab::Patch& patch = layout.patches[0];
    EXPECT_TRUE(patch.disk);
    EXPECT_EQ(patch.vertex_origin.size(), s.num_vertices() + rings);
        // Both rims with a second copy of their junction, and both sides of the path between.
    EXPECT_EQ(patch.boundary_loops.front().size(), 2u * (around + 1) + 2u * (rings - 2));
    EXPECT_EQ(patch.corners.size(), 4u);
  }
  std::vector<Index> ring;
  for (int i = 0; i < around; ++i) ring.push_back(ring_vertex(6, i));
  {
    // A loop around it: two annuli; with the cut too, two quadrilaterals.
    const devfab::PatchLayout loop_only = devfab::build_patches(devfab::embed_curves(s, {vertex_curve(s, ring, true, 0)}));
    ASSERT_EQ(loop_only.patches.size(), 2u);
    for (const auto& patch : loop_only.patches) EXPECT_FALSE(patch.disk);
    const devfab::PatchLayout both =
        devfab::build_patches(devfab::embed_curves(s, {vertex_curve(s, ring, true, 0), vertex_curve(s, up, false, 1)}));
    ASSERT_EQ(both.patches.size(), 2u);
    for (const auto& patch : both.patches) {
      EXPECT_TRUE(patch.disk);
      EXPECT_EQ(patch.arcs, 4u);
    }
  }
}

TEST(DevfabPatches, ClosedSurfaceWithoutPathsIsNoDisk) {
  const devfab::TriangleSurface s = prepared(devfab::make_ellipsoid(1.0, 1.0, 1.0, 2));
  const devfab::PatchLayout layout = devfab::build_patches(devfab::embed_curves(s, {}));
  ASSERT_EQ(layout.patches.size(), 1u);
  EXPECT_FALSE(layout.patches[0].disk);
  EXPECT_TRUE(layout.patches[0].boundary_loops.empty());
  EXPECT_EQ(layout.patches[0].euler_characteristic, 2);
}

// The patch key depends on the patch's geometry only: the same patch in another layout
// (the part right of it cut again) has the same key and the same local numbering.
TEST(DevfabPatches, UnchangedPatchKeepsItsKey) {
  const devfab::TriangleSurface s = prepared(devfab::make_square(1.0, 10));
  const auto cut = devfab_test::straight_curve(s, {0.53, 0.0, 0.0}, {0.53, 1.0, 0.0}, 21, 0);
  const auto extra = devfab_test::straight_curve(s, {0.77, 0.0, 0.0}, {0.77, 1.0, 0.0}, 21, 1);
  const devfab::Embedding one = devfab::embed_curves(s, {cut});
  const devfab::Embedding two = devfab::embed_curves(s, {cut, extra});
  const devfab::PatchLayout a = devfab::build_patches(one), b = devfab::build_patches(two);
  ASSERT_EQ(b.patches.size(), 3u);
  // The left patch (x < 0.53) is the same in both.
  auto left = [](const devfab::Embedding& e, const devfab::PatchLayout& layout) -> const devfab::Patch& {
    for (const auto& patch : layout.patches)
      if (e.surface.face_centroid(patch.faces.front()).x() < 0.53) return patch;
    return layout.patches.front();
  };
  const devfab::Patch& pa = left(one, a);
  const devfab::Patch& pb = left(two, b);
  EXPECT_EQ(pa.key, pb.key);
  ASSERT_EQ(pa.vertex_origin.size(), pb.vertex_origin.size());
  for (std::size_t v = 0; v < pa.vertex_origin.size(); ++v)
    EXPECT_EQ(one.surface.positions[pa.vertex_origin[v]], two.surface.positions[pb.vertex_origin[v]]);
  EXPECT_EQ(pa.triangles, pb.triangles);
}

}  // namespace
