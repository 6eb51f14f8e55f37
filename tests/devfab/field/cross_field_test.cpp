// The cross-field against the known principal directions of cylinder, cone and torus,
// against the boundary of a flat disk, and the Poincare-Hopf sums of its singularities.
#include "devfab/field.h"
#include "devfab_test_support.h"

#include <gtest/gtest.h>

namespace {

using fabcore::pi;

// Fraction of faces whose field lies within `degrees` of the analytic principal
// frame given by `axis_direction(centroid, normal)`.
template <class Reference>
double aligned_fraction(const devfab_test::Pipeline& p, double degrees, Reference reference, double* worst_angle) {
  std::size_t aligned = 0;
  *worst_angle = 0.0;
  for (devfab::Index f = 0; f < p.surface.num_faces(); ++f) {
    const Eigen::Vector3d expected = reference(p.surface.face_centroid(f));
    const double angle = devfab::cross_angle(p.field.face_direction[f], expected, p.field.face_normal[f]);
    *worst_angle = std::max(*worst_angle, angle);
    if (angle <= degrees * pi / 180.0) ++aligned;
  }
  return static_cast<double>(aligned) / p.surface.num_faces();
}

TEST(DevfabCrossField, FollowsTheCylinderAxis) {
  const auto p = devfab_test::run_pipeline(devfab::make_cylinder(1.0, 3.0, 40, 24));
  double worst = 0.0;
  const double fraction = aligned_fraction(p, 3.0, [](const Eigen::Vector3d&) { return Eigen::Vector3d::UnitZ(); }, &worst);
  std::printf("cylinder: %.1f %% of faces within 3 degrees, worst %.2f degrees\n", 100 * fraction, worst * 180 / pi);
  EXPECT_GE(fraction, 0.95);
  EXPECT_EQ(p.field.index_sum(), 0);
}

TEST(DevfabCrossField, FollowsTheConeGenerators) {
  const double bottom = 1.5, top = 0.5, height = 3.0;
  const auto p = devfab_test::run_pipeline(devfab::make_cone(bottom, top, height, 48, 30));
  double worst = 0.0;
  const double fraction = aligned_fraction(
      p, 3.0,
      [&](const Eigen::Vector3d& c) {
        Eigen::Vector3d radial(c.x(), c.y(), 0.0);
        radial.normalize();
        return Eigen::Vector3d((top - bottom) * radial + height * Eigen::Vector3d::UnitZ()).normalized();
      },
      &worst);
  std::printf("cone: %.1f %% of faces within 3 degrees, worst %.2f degrees\n", 100 * fraction, worst * 180 / pi);
  EXPECT_GE(fraction, 0.95);
}

TEST(DevfabCrossField, FollowsTheTorusPrincipalDirectionsWithoutSingularities) {
  const auto p = devfab_test::run_pipeline(devfab::make_torus(3.0, 1.0, 72, 24));
  double worst = 0.0;
  const double fraction = aligned_fraction(
      p, 3.0, [](const Eigen::Vector3d& c) { return Eigen::Vector3d(-c.y(), c.x(), 0.0).normalized(); }, &worst);
  std::printf("torus: %.1f %% of faces within 3 degrees, worst %.2f degrees, %zu singularities\n", 100 * fraction,
              worst * 180 / pi, p.field.singularities.size());
  EXPECT_GE(fraction, 0.95);
  EXPECT_EQ(p.field.index_sum(), 0);
}

TEST(DevfabCrossField, GenusZeroSingularitiesSumToEightQuarters) {
  const auto p = devfab_test::run_pipeline(devfab::make_ellipsoid(1.6, 1.0, 0.6, 4));
  int positive = 0;
  for (const auto& s : p.field.singularities) positive += s.index > 0 ? 1 : 0;
  std::printf("ellipsoid: %zu singularities (%d positive), index sum %d quarters\n", p.field.singularities.size(),
              positive, p.field.index_sum());
  EXPECT_EQ(p.field.index_sum(), 8);  // Euler characteristic 2 in quarter turns
}

TEST(DevfabCrossField, FollowsTheBoundaryOfAFlatDisk) {
  const auto p = devfab_test::run_pipeline(devfab::make_disk(1.0, 20));
  // Flat: no curvature to follow, so only smoothness and the boundary decide.
  for (double a : p.curvature.face_anisotropy) ASSERT_EQ(a, 0.0);
  std::size_t checked = 0, aligned = 0;
  double worst_fixed = 0.0;
  for (devfab::Index f = 0; f < p.surface.num_faces(); ++f) {
    const Eigen::Vector3d c = p.surface.face_centroid(f);
    const Eigen::Vector3d tangent(-c.y(), c.x(), 0.0);
    const double angle = devfab::cross_angle(p.field.face_direction[f], tangent, Eigen::Vector3d::UnitZ());
    if (p.field.face_fixed[f]) worst_fixed = std::max(worst_fixed, angle);
    // The band next to the boundary, not fixed itself.
    if (!p.field.face_fixed[f] && c.norm() > 0.85) {
      ++checked;
      if (angle < 5.0 * pi / 180.0) ++aligned;
    }
  }
  ASSERT_GT(checked, 100u);
  std::printf("disk: %zu of %zu faces of the outer band within 5 degrees of the boundary\n", aligned, checked);
  EXPECT_LT(worst_fixed, 0.1);  // the boundary faces hold their (nearly tangent) edge
  EXPECT_GE(static_cast<double>(aligned) / checked, 0.95);
  // Poincare-Hopf with a boundary-aligned field: Euler characteristic 1 = 4 quarters.
  EXPECT_EQ(p.field.index_sum(), 4);
}

TEST(DevfabCrossField, CrossAngleIgnoresQuarterTurns) {
  const Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d a(1, 0, 0);
  EXPECT_NEAR(devfab::cross_angle(a, Eigen::Vector3d(0, 1, 0), n), 0.0, 1e-12);
  EXPECT_NEAR(devfab::cross_angle(a, Eigen::Vector3d(-1, 0, 0), n), 0.0, 1e-12);
  EXPECT_NEAR(devfab::cross_angle(a, Eigen::Vector3d(1, 1, 0), n), pi / 4, 1e-12);
  EXPECT_NEAR(devfab::cross_angle(a, Eigen::Vector3d(std::cos(0.3), std::sin(0.3), 0), n), 0.3, 1e-12);
  EXPECT_NEAR(devfab::cross_angle(a, Eigen::Vector3d(std::cos(1.4), std::sin(1.4), 0), n), pi / 2 - 1.4, 1e-12);
}

}  // namespace

namespace {

TEST(DevfabCrossField, EachComponentGetsItsOwnField) {
  // A disk and a cylinder side by side: one solve, two independent fields.
  fabcore::MeshData mesh = devfab::make_disk(1.0, 10);
  const fabcore::MeshData cylinder = devfab::make_cylinder(1.0, 3.0, 40, 24);
  const auto offset = static_cast<fabcore::Index>(mesh.positions.size());
  for (const auto& p : cylinder.positions) mesh.positions.push_back(p + Eigen::Vector3d(5.0, 0.0, 0.0));
  for (std::size_t f = 0; f < cylinder.num_faces(); ++f)
    mesh.add_face({cylinder.face_vertices[3 * f] + offset, cylinder.face_vertices[3 * f + 1] + offset,
                   cylinder.face_vertices[3 * f + 2] + offset});
  const auto p = devfab_test::run_pipeline(mesh);
  ASSERT_EQ(p.surface.num_faces(), mesh.num_faces());
  EXPECT_EQ(p.field.index_sum(), 4);  // the disk's 4 quarters, none on the cylinder
  std::size_t cylinder_faces = 0, aligned = 0;
  for (devfab::Index f = 0; f < p.surface.num_faces(); ++f) {
    if (p.surface.face_centroid(f).x() < 3.0) continue;
    ++cylinder_faces;
    if (devfab::cross_angle(p.field.face_direction[f], Eigen::Vector3d::UnitZ(), p.field.face_normal[f]) <
        3.0 * fabcore::pi / 180.0)
      ++aligned;
  }
  EXPECT_EQ(cylinder_faces, cylinder.num_faces());
  EXPECT_GE(static_cast<double>(aligned) / cylinder_faces, 0.95);
}

// A sphere with noise a tenth of an edge deep on its vertices: the curvature directions
// follow the noise, and a field aligned to them has singularity pairs of opposite sign a few
// faces apart. Releasing the alignment around the close pairs leaves fewer singularities
// (at most half) and keeps the index sum of a genus-0 surface, 8 quarters.
TEST(DevfabCrossField, NoiseSingularityPairsAreReleased) {
  fabcore::MeshData mesh = devfab::make_ellipsoid(1.0, 1.0, 1.0, 4);
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    const double noise = 0.006 * std::sin(12.9898 * static_cast<double>(v) + 78.233 * std::cos(static_cast<double>(v)));
    mesh.positions[v] *= 1.0 + noise;
  }
  devfab::FieldOptions keep_all;
  keep_all.cancel_distance = 0.0;
  const auto noisy = devfab_test::run_pipeline(mesh, keep_all);
  const auto released = devfab_test::run_pipeline(mesh);
  std::printf("noisy sphere: %zu singularities kept all, %zu after releasing %zu pairs\n", noisy.field.singularities.size(),
              released.field.singularities.size(), released.field.released_pairs);
  EXPECT_EQ(noisy.field.index_sum(), 8);
  EXPECT_EQ(released.field.index_sum(), 8);
  EXPECT_EQ(released.field.initial_singularities, noisy.field.singularities.size());
  EXPECT_GE(noisy.field.singularities.size(), 30u);  // the noise does make pairs
  EXPECT_LE(2 * released.field.singularities.size(), noisy.field.singularities.size());
}

// Without any re-solve, the close pairs are merged: no two singularities of opposite sign
// are left closer than two curvature radii, and the merges keep the index sum.
TEST(DevfabCrossField, CloseSingularityPairsLeftAreMerged) {
  fabcore::MeshData mesh = devfab::make_ellipsoid(1.0, 1.0, 1.0, 4);
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    const double noise = 0.01 * std::sin(12.9898 * static_cast<double>(v) + 78.233 * std::cos(static_cast<double>(v)));
    mesh.positions[v] *= 1.0 + noise;
  }
  devfab::FieldOptions keep_all;
  keep_all.cancel_distance = 0.0;
  devfab::FieldOptions merge_only;
  merge_only.cancel_rounds = 0;
  const auto noisy = devfab_test::run_pipeline(mesh, keep_all);
  const auto merged = devfab_test::run_pipeline(mesh, merge_only);
  EXPECT_EQ(merged.field.released_pairs, 0u);
  EXPECT_GT(merged.field.merged_pairs, 0u);
  EXPECT_EQ(merged.field.initial_singularities, noisy.field.singularities.size());
  EXPECT_EQ(merged.field.index_sum(), 8);
  const double reach = merge_only.cancel_distance * merged.curvature.radius;
  const auto& s = merged.field.singularities;
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_NE(s[i].index, 0);
    for (std::size_t j = i + 1; j < s.size(); ++j) {
      if (s[i].index * s[j].index >= 0) continue;
      EXPECT_GE((merged.surface.positions[s[i].vertex] - merged.surface.positions[s[j].vertex]).norm(), reach);
    }
  }
}

}  // namespace
