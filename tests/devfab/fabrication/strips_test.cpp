// Strips of a layout (fabrication.h): a strip whose exact unfolding would overlap itself is
// split along a ruling, never emitted overlapping.
//
// The surface: a band of a cone whose apex angle exceeds a full turn, the cone over the wavy
// curve c(t) = (cos t, sin t, a sin k t) / |.| on the unit sphere. The band s c(t), s in
// [1, 1.5], t in [0, 0.9 2 pi], is a disk that does not touch itself in space, but its exact
// development is an annular sector of angle length(c), more than 2 pi, so it overlaps itself
// in the plane. The layout's own parametrisation refuses such a patch (it overlaps too), so
// the test gives the patch a flattening that does not: the rectangle (t, s), ruled along the
// cone's generators (t constant), which are straight, so the morph barely moves them.
#include "devfab/fabrication.h"
#include "devfab/patches.h"
#include "devfab_test_support.h"

#include "fabcore/constants.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

namespace {

using devfab::Index;

constexpr double wave = 0.5;
constexpr int waves = 4;
constexpr int columns = 112;  // along t
constexpr int rows = 6;       // along s
constexpr double sweep = 0.9 * 2.0 * fabcore::pi;

Eigen::Vector3d directing(double t) {
  return Eigen::Vector3d(std::cos(t), std::sin(t), wave * std::sin(waves * t)).normalized();
}

double column_t(int i) { return sweep * i / (columns - 1); }
double row_s(int j) { return 1.0 + 0.5 * j / (rows - 1); }

fabcore::MeshData cone_band() {
  fabcore::MeshData mesh;
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < columns; ++i) mesh.positions.push_back(row_s(j) * directing(column_t(i)));
  mesh.face_offsets.push_back(0);
  auto id = [](int i, int j) { return static_cast<Index>(j * columns + i); };
  auto add = [&](Index a, Index b, Index c) {
    mesh.face_vertices.insert(mesh.face_vertices.end(), {a, b, c});
    mesh.face_offsets.push_back(static_cast<Index>(mesh.face_vertices.size()));
  };
  for (int j = 0; j + 1 < rows; ++j)
    for (int i = 0; i + 1 < columns; ++i) {
      add(id(i, j), id(i + 1, j), id(i + 1, j + 1));
      add(id(i, j), id(i + 1, j + 1), id(i, j + 1));
    }
  return mesh;
}

double area(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  return 0.5 * (b - a).cross(c - a).norm();
}

TEST(DevfabStrips, StripThatOverlapsWhenUnfoldedIsSplitAlongARuling) {
  // The development's angle: the length of the directing curve, more than a full turn.
  double turn = 0.0;
  for (int k = 0; k < 100000; ++k)
    turn += (directing(sweep * (k + 1) / 100000.0) - directing(sweep * k / 100000.0)).norm();
  ASSERT_GT(turn, 1.2 * 2.0 * fabcore::pi);

  devfab::PrepareOptions prepare;
  prepare.allow_remesh = false;
  const devfab::TriangleSurface surface = devfab::prepare_surface(cone_band(), "cone band", prepare);
  devfab::LayoutEvaluation layout;
  layout.embedding = devfab::embed_curves(surface, {});
  layout.patches = devfab::build_patches(layout.embedding);
  ASSERT_EQ(layout.patches.patches.size(), 1u);
  const devfab::Patch& patch = layout.patches.patches[0];
  ASSERT_TRUE(patch.disk);

  // The rectangle (t, s) as the flattening; a ruling along every third column.
  std::vector<Eigen::Vector3d> local;
  std::vector<Eigen::Vector2d> uv;
  for (Index v : patch.vertex_origin) {
    const Eigen::Vector3d& x = layout.embedding.surface.positions[v];
    const double s = x.norm();
    double t = std::atan2(x.y(), x.x());
    if (t < -1e-9) t += 2.0 * fabcore::pi;
    local.push_back(x);
    uv.emplace_back(t, s);
  }
  devfab::RulingChoice choice;
  choice.given = true;
  choice.family = "generators";
  for (int i = 3; i + 3 < columns; i += 3) choice.lines.push_back({Eigen::Vector2d(column_t(i), 0.0), Eigen::Vector2d(0.0, 1.0)});
  const devfab::PatchModel model = devfab::rule_patch(patch, local, uv, devfab::RulingOptions{}, choice);
  ASSERT_TRUE(model.simple);
  ASSERT_EQ(model.rulings.size(), choice.lines.size());
  layout.models = {std::make_shared<const devfab::PatchModel>(model)};
  layout.morph = devfab::morph_layout(layout.embedding, layout.patches, {&model},
                                      std::vector<double>(surface.num_faces(), 1.0));
  layout.viable = true;

  const devfab::StripSet strips = devfab::build_strips(layout);
  EXPECT_GE(strips.splits, 1u);
  EXPECT_EQ(strips.strips.size(), strips.splits + 1);
  const devfab::StripChecks checks = devfab::check_strips(strips);
  EXPECT_TRUE(checks.bijective);  // every piece's outline simple, every triangle positive
  EXPECT_TRUE(checks.developable);
  EXPECT_TRUE(checks.watertight);  // the cut is a seam both pieces share, point for point
  EXPECT_LE(checks.isometric_error, 1e-9);

  // The pieces together are the band cut at its rulings: every point on it (within the
  // morph's motion), and their area that of the planar quadrilaterals between consecutive
  // generators t_a, t_b (in the plane through the apex spanned by c(t_a) and c(t_b), of area
  // (1.5^2 - 1) |c(t_a) x c(t_b)| / 2), to within what the morph's motion can change (a
  // triangle of them lost would lose more than 1 % of it).
  std::vector<int> cuts{0};
  for (int i = 3; i + 3 < columns; i += 3) cuts.push_back(i);
  cuts.push_back(columns - 1);
  double quads = 0.0;
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k)
    quads += 0.5 * (1.5 * 1.5 - 1.0) * directing(column_t(cuts[k])).cross(directing(column_t(cuts[k + 1]))).norm();
  double strip_area = 0.0, perimeters = 0.0, farthest = 0.0;
  for (const devfab::Strip& strip : strips.strips) {
    for (const auto& t : strip.triangles) {
      const Eigen::Vector3d& a = strips.points[strip.points[t[0]]];
      const Eigen::Vector3d& b = strips.points[strip.points[t[1]]];
      const Eigen::Vector3d& c = strips.points[strip.points[t[2]]];
      strip_area += area(a, b, c);
      perimeters += (b - a).norm() + (c - b).norm() + (a - c).norm();
    }
    for (Index point : strip.points)
      farthest = std::max(farthest, devfab_test::distance_to_surface(surface, strips.points[point]));
  }
  // Moving its corners by at most d changes a triangle's area by at most d times half its
  // perimeter (to first order; twice that allowed).
  const double motion = layout.morph.max_displacement * perimeters;
  EXPECT_NEAR(strip_area, quads, motion + 1e-12);
  EXPECT_LT(motion, 0.01 * quads);
  EXPECT_LE(farthest, layout.morph.max_displacement + 1e-9);
}

}  // namespace
