// Patch models and the morph: a flat patch flattens isometrically; the straightest family
// of lines is the surface's own rulings where it has them (the axis of a cylinder, the
// generators of a cone, the radial lines of a helicoid band); a developable layout morphs
// by no more than the mesh's own distance from its smooth surface; a sphere cannot be ruled
// without moving at least half the sagitta of its longest ruling; seams stay closed.
#include "devfab/embedding.h"
#include "devfab/patches.h"
#include "devfab_test_support.h"
#include "fabcore/error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

namespace {

using devfab::Index;
using fabcore::pi;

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

struct Modelled {
  devfab::Embedding embedding;
  devfab::PatchLayout layout;
  std::vector<devfab::PatchModel> models;
};

Modelled model_all(const devfab::TriangleSurface& s, const std::vector<devfab::SurfaceCurve>& curves, double spacing) {
  Modelled m;
  m.embedding = devfab::embed_curves(s, curves);
  m.layout = devfab::build_patches(m.embedding);
  devfab::RulingOptions options;
  options.spacing = spacing;
  for (const auto& patch : m.layout.patches) {
    std::vector<Eigen::Vector3d> local;
    for (Index v : patch.vertex_origin) local.push_back(m.embedding.surface.positions[v]);
    m.models.push_back(devfab::model_patch(patch, local, options));
  }
  return m;
}

devfab::MorphResult morph(const Modelled& m, const devfab::TriangleSurface& input) {
  std::vector<const devfab::PatchModel*> pointers;
  for (const auto& model : m.models) pointers.push_back(&model);
  return devfab::morph_layout(m.embedding, m.layout, pointers, std::vector<double>(input.num_faces(), 1.0));
}

// The unit chord direction of each ruling with at least three vertices.
std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> ruling_chords(const devfab::PatchModel& model) {
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> chords;
  for (const auto& chain : model.rulings) {
    if (chain.size() < 3) continue;
    const Eigen::Vector3d a = model.positions[chain.front()], b = model.positions[chain.back()];
    chords.emplace_back(0.5 * (a + b), (b - a).normalized());
  }
  return chords;
}

constexpr int around = 40;
// An odd count of rings puts the top ring over the bottom one (the rows in between alternate
// by half a step), so a path up the side ends above where it starts.
constexpr int rings = 25;
Index ring_vertex(int ring, int i) { return static_cast<Index>(ring * around + ((i % around) + around) % around); }

std::vector<Index> up_the_side(int i) {
  std::vector<Index> up;
  for (int ring = 0; ring < rings; ++ring) up.push_back(ring_vertex(ring, i));
  return up;
}

TEST(DevfabRulings, FlatSquareFlattensIsometrically) {
  const devfab::TriangleSurface s = prepared(devfab::make_square(1.0, 8));
  const Modelled m = model_all(s, {}, 0.3);
  ASSERT_EQ(m.models.size(), 1u);
  const devfab::PatchModel& model = m.models[0];
  EXPECT_TRUE(model.simple);
  const auto& patch = m.layout.patches[0];
  for (const auto& t : patch.triangles)
    for (int i = 0; i < 3; ++i) {
      const Index a = t[i], b = t[(i + 1) % 3];
      const double planar = (model.uv[a] - model.uv[b]).norm();
      const double spatial = (m.embedding.surface.positions[patch.vertex_origin[a]] -
                              m.embedding.surface.positions[patch.vertex_origin[b]]).norm();
      EXPECT_NEAR(planar, spatial, 1e-9);
    }
  // Lines of a flat patch are straight in space whatever the family (to the flattening's
  // accuracy, 1e-9 per edge, over the eight edges across).
  EXPECT_LT(model.sagitta, 1e-7);
  EXPECT_FALSE(model.rulings.empty());
}

TEST(DevfabRulings, CylinderRulingsRunAlongTheAxis) {
  const devfab::TriangleSurface s = prepared(devfab::make_cylinder(1.0, 3.0, around, rings));
  const Modelled m = model_all(s, {vertex_curve(s, up_the_side(0), false, 0)}, 0.4);
  ASSERT_EQ(m.models.size(), 1u);
  ASSERT_TRUE(m.models[0].simple);
  const auto chords = ruling_chords(m.models[0]);
  ASSERT_GE(chords.size(), 10u);
  for (const auto& [middle, direction] : chords) EXPECT_GT(std::abs(direction.z()), std::cos(pi / 180.0)) << middle.transpose();
}

// place_model moves the patch's own vertices where it is told and every ruling split to the
// same parameter of its edge: on the cylinder's model moved by an affine map, each vertex is
// the map of where it was (a split of an edge maps to the split of the mapped edge); placed
// back, the model is where it was; a wrong count is refused.
TEST(DevfabRulings, PlacedModelKeepsItsSplitsOnTheirEdges) {
  const devfab::TriangleSurface s = prepared(devfab::make_cylinder(1.0, 3.0, around, rings));
  const Modelled m = model_all(s, {vertex_curve(s, up_the_side(0), false, 0)}, 0.4);
  ASSERT_EQ(m.models.size(), 1u);
  const devfab::PatchModel& model = m.models[0];
  const std::size_t base = m.layout.patches[0].vertex_origin.size();
  ASSERT_GT(model.positions.size(), base);  // the rulings split edges
  Eigen::Matrix3d linear;
  linear << 1.2, 0.1, 0.0, -0.3, 0.9, 0.2, 0.05, 0.0, 1.1;
  const Eigen::Vector3d shift(0.5, -1.0, 2.0);
  std::vector<Eigen::Vector3d> moved, original;
  for (std::size_t v = 0; v < base; ++v) {
    original.push_back(model.positions[v]);
    moved.push_back(linear * model.positions[v] + shift);
  }
  devfab::PatchModel placed = model;
  devfab::place_model(placed, moved);
  for (std::size_t v = 0; v < model.positions.size(); ++v)
    EXPECT_LT((placed.positions[v] - (linear * model.positions[v] + shift)).norm(), 1e-12) << v;
  devfab::place_model(placed, original);
  for (std::size_t v = 0; v < model.positions.size(); ++v)
    EXPECT_LT((placed.positions[v] - model.positions[v]).norm(), 1e-12) << v;
  original.pop_back();
  EXPECT_THROW(devfab::place_model(placed, original), fabcore::InputError);
}

// The flattened truncated cone is an annular sector, and the sweep between the chords of its
// two rims joins points of equal share along them: lines through the apex, which in space
// are the generators, through the apex (0, 0, 4.5) of radii 1.5 -> 0.5 over height 3.
TEST(DevfabRulings, ConeRulingsAreItsGenerators) {
  const devfab::TriangleSurface s = prepared(devfab::make_cone(1.5, 0.5, 3.0, around, rings));
  const Modelled m = model_all(s, {vertex_curve(s, up_the_side(0), false, 0)}, 0.4);
  ASSERT_EQ(m.models.size(), 1u);
  ASSERT_TRUE(m.models[0].simple);
  const auto chords = ruling_chords(m.models[0]);
  ASSERT_GE(chords.size(), 10u);
  const Eigen::Vector3d apex(0.0, 0.0, 4.5);
  for (const auto& [middle, direction] : chords) {
    const Eigen::Vector3d towards = (apex - middle).normalized();
    EXPECT_GT(std::abs(direction.dot(towards)), std::cos(pi / 180.0)) << middle.transpose();
  }
}

TEST(DevfabRulings, HelicoidBandRulingsRunAcrossIt) {
  const devfab::TriangleSurface s = prepared(devfab::make_helicoid_band(1.0, 1.6, 2.0, 0.5, 7, 40));
  const Modelled m = model_all(s, {}, 0.15);
  ASSERT_EQ(m.models.size(), 1u);
  ASSERT_TRUE(m.models[0].simple);
  EXPECT_EQ(m.layout.patches[0].corners.size(), 4u);
  const auto chords = ruling_chords(m.models[0]);
  ASSERT_GE(chords.size(), 10u);
  for (const auto& [middle, direction] : chords) {
    const Eigen::Vector3d radial = Eigen::Vector3d(middle.x(), middle.y(), 0.0).normalized();
    EXPECT_GT(std::abs(direction.dot(radial)), std::cos(2.0 * pi / 180.0)) << middle.transpose();
  }
}

// A cut cylinder is developable with straight rulings along the axis on the smooth
// cylinder; the mesh's vertices are on it and its faces within the chordal distance
// r (1 - cos(pi / N)) of it, so rulings on the mesh are straight to within that, and no
// vertex needs to move farther than about it.
TEST(DevfabMorph, DevelopableCylinderBarelyMoves) {
  const devfab::TriangleSurface s = prepared(devfab::make_cylinder(1.0, 3.0, around, rings));
  const Modelled m = model_all(s, {vertex_curve(s, up_the_side(0), false, 0)}, 0.4);
  const devfab::MorphResult result = morph(m, s);
  const double chordal = 1.0 - std::cos(pi / around);
  EXPECT_LT(result.max_displacement, 2.0 * chordal);
  EXPECT_EQ(result.unknowns, m.models[0].positions.size());
}

// A flat right triangle is one patch of three sides, ruled by a fan from a corner to the
// opposite side: already flat, it needs no motion. Its fan's lines converge at the apex,
// closer there than the snapping of their crossings, so vertices near it lie on several
// rulings; they must not bend the lines towards one another. The motion left is that of the
// crossings snapped to vertices, under a tenth of the mean edge.
TEST(DevfabMorph, FlatTriangleFanBarelyMoves) {
  constexpr int n = 60;
  fabcore::MeshData mesh;
  auto at = [](int i, int j) { return static_cast<Index>(j * (n + 1) - j * (j - 1) / 2 + i); };  // i + j <= n
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i + j <= n; ++i) {
      // Inner vertices moved in the plane by up to a quarter step (as a remeshing leaves
      // them), so that the lines do not run along the grid.
      const bool inner = i > 0 && j > 0 && i + j < n;
      const double k = static_cast<double>(mesh.positions.size());
      const double du = inner ? 0.25 * std::sin(12.9898 * k) : 0.0, dv = inner ? 0.25 * std::sin(78.233 * k) : 0.0;
      mesh.positions.emplace_back((i + du) / n, (j + dv) / n, 0.0);
    }
  mesh.face_offsets.push_back(0);
  auto triangle = [&](Index a, Index b, Index c) {
    mesh.face_vertices.insert(mesh.face_vertices.end(), {a, b, c});
    mesh.face_offsets.push_back(static_cast<Index>(mesh.face_vertices.size()));
  };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i + j < n; ++i) {
      triangle(at(i, j), at(i + 1, j), at(i, j + 1));
      if (i + j + 1 < n) triangle(at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
    }
  const devfab::TriangleSurface s = prepared(mesh);
  const Modelled m = model_all(s, {}, 3.0 * s.mean_edge_length());
  ASSERT_EQ(m.layout.patches.size(), 1u);
  EXPECT_EQ(m.layout.patches[0].arcs, 3u);
  ASSERT_TRUE(m.models[0].simple);
  EXPECT_EQ(m.models[0].family.rfind("fan", 0), 0u) << m.models[0].family;
  const devfab::MorphResult result = morph(m, s);
  EXPECT_LT(result.max_displacement, 0.1 * s.mean_edge_length());
}

// The cap of the unit sphere above z = 0.3 (a disk bounded by one loop, no corners). A
// straight segment between two points of a unit sphere at distance L is at L^2 / 8 (the
// sagitta, for L small) from the sphere at its middle, and the best line through a ruling's
// points misses the farthest by at least half of it: the morph must move some vertex by
// 0.8 L^2 / 16 at least for the longest ruling L (0.8 for the sampling of the middle).
// The rulings themselves end straight.
TEST(DevfabMorph, SphereCapMustMoveByHalfTheSagitta) {
  const devfab::TriangleSurface s = prepared(devfab::make_ellipsoid(1.0, 1.0, 1.0, 4));
  // The loop: the polygon where the plane z = 0.3 crosses the edges, in order around.
  devfab::SurfaceCurve loop;
  loop.closed = true;
  const int count = 96;
  for (int k = 0; k < count; ++k) {
    const double angle = 2.0 * pi * k / count, radius = std::sqrt(1.0 - 0.09);
    loop.points.push_back(devfab_test::locate(s, {radius * std::cos(angle), radius * std::sin(angle), 0.3}));
  }
  const Modelled m = model_all(s, {loop}, 0.15);
  ASSERT_EQ(m.layout.patches.size(), 2u);
  std::size_t cap = 0;
  for (std::size_t p = 0; p < 2; ++p)
    if (m.layout.patches[p].disk) cap = p;
  ASSERT_TRUE(m.layout.patches[cap].disk);
  ASSERT_TRUE(m.models[cap].simple);
  double longest = 0.0;
  for (const auto& chain : m.models[cap].rulings)
    longest = std::max(longest, (m.models[cap].positions[chain.back()] - m.models[cap].positions[chain.front()]).norm());
  ASSERT_GT(longest, 1.0);
  std::vector<const devfab::PatchModel*> pointers(2, nullptr);
  pointers[cap] = &m.models[cap];
  const devfab::MorphResult result =
      devfab::morph_layout(m.embedding, m.layout, pointers, std::vector<double>(s.num_faces(), 1.0));
  EXPECT_GE(result.patch_displacement[cap], 0.8 * longest * longest / 16.0);
  for (const auto& chain : m.models[cap].rulings) {
    const auto& x = result.positions[cap];
    double worst = 0.0, worst_before = 0.0;
    const Eigen::Vector3d a = x[chain.front()], b = x[chain.back()];
    const Eigen::Vector3d a0 = m.models[cap].positions[chain.front()], b0 = m.models[cap].positions[chain.back()];
    for (Index v : chain) {
      const Eigen::Vector3d d = (b - a).normalized();
      worst = std::max(worst, ((x[v] - a) - (x[v] - a).dot(d) * d).norm());
      const Eigen::Vector3d d0 = (b0 - a0).normalized();
      const Eigen::Vector3d y = m.models[cap].positions[v];
      worst_before = std::max(worst_before, ((y - a0) - (y - a0).dot(d0) * d0).norm());
    }
    // E_straight (1e5 against E_approx's 1) leaves a ruling straight to about 1e-5 of how
    // curved it was.
    EXPECT_LE(worst, 1e-4 * worst_before + 1e-12);
  }
}

// Two patches of a cylinder (a loop and a cut): the copies of each vertex on the seams end
// together. The seam weight is 100 times that of the terms pulling the copies apart, of
// which a vertex has about ten: the copies stay within a tenth of the largest displacement.
TEST(DevfabMorph, SeamsStayClosed) {
  const devfab::TriangleSurface s = prepared(devfab::make_cylinder(1.0, 3.0, around, rings));
  std::vector<Index> ring;
  for (int i = 0; i < around; ++i) ring.push_back(ring_vertex(rings / 2, i));
  const Modelled m = model_all(s, {vertex_curve(s, ring, true, 0), vertex_curve(s, up_the_side(0), false, 1)}, 0.4);
  ASSERT_EQ(m.models.size(), 2u);
  const devfab::MorphResult result = morph(m, s);
  double gap = 0.0;
  std::map<Index, std::vector<Eigen::Vector3d>> copies;
  for (std::size_t p = 0; p < 2; ++p) {
    const auto& patch = m.layout.patches[p];
    for (Index local = 0; local < patch.vertex_origin.size(); ++local)
      copies[patch.vertex_origin[local]].push_back(result.positions[p][local]);
  }
  std::size_t shared = 0;
  for (const auto& [vertex, list] : copies) {
    if (list.size() < 2) continue;
    ++shared;
    for (const auto& q : list) gap = std::max(gap, (q - list.front()).norm());
  }
  EXPECT_EQ(shared, static_cast<std::size_t>(around + rings - 1));  // the crossing is one vertex
  EXPECT_LE(gap, 0.1 * result.max_displacement + 1e-12);
}

}  // namespace
