// Doublet morphology against analytic answers on dense synthetic point sets.
#include "fabcore/constants.h"
#include "biofab/morphology.h"

#include "fabcore/error.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>

namespace {

using fabcore::pi;

// `count` points spread evenly over a sphere surface (Fibonacci lattice): the projection
// of a sphere is bounded by its surface, so this measures it exactly up to the spacing.
std::vector<Eigen::Vector3d> sphere_surface(const Eigen::Vector3d& centre, double radius, int count) {
  std::vector<Eigen::Vector3d> points;
  const double golden = pi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < count; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / count;
    const double r = std::sqrt(1.0 - z * z);
    points.push_back(centre + radius * Eigen::Vector3d(r * std::cos(golden * i), r * std::sin(golden * i), z));
  }
  return points;
}

constexpr int dense = 40000;

TEST(AppMorphology, TouchingSpheres) {
  const double a = 1.0;
  const auto left = sphere_surface(Eigen::Vector3d(-a, 0, 0), a, dense);
  const auto right = sphere_surface(Eigen::Vector3d(a, 0, 0), a, dense);
  biofab::MorphologyOptions options;
  options.tolerance = 0.005;
  const auto m = biofab::measure_doublet(left, right, a, options);
  EXPECT_NEAR(m.length, 4.0 * a, 0.02);
  EXPECT_NEAR(m.width, 2.0 * a, 0.02);
  // A slab of thickness h at the touching point cuts the caps at half width sqrt(2 a h).
  EXPECT_LT(m.contact_length, 2.0 * std::sqrt(2.0 * a * 2.0 * options.tolerance) + 0.02);
  EXPECT_LT(m.sin2theta, 0.05);
}

TEST(AppMorphology, SeparatedSpheresHaveNoContact) {
  const auto left = sphere_surface(Eigen::Vector3d(-1.2, 0, 0), 1.0, 4000);
  const auto right = sphere_surface(Eigen::Vector3d(1.2, 0, 0), 1.0, 4000);
  biofab::MorphologyOptions options;
  options.tolerance = 0.02;
  const auto m = biofab::measure_doublet(left, right, 1.0, options);
  EXPECT_EQ(m.contact_length, 0.0);
  EXPECT_EQ(m.sin2theta, 0.0);
  EXPECT_NEAR(m.length, 4.4, 0.01);
}

TEST(AppMorphology, NoContactUnlessTheClosestParticlesTouch) {
  // Coarse "particles": one point per unit lattice cell in each of two cubes whose faces
  // are 1.5 apart, with a slab tolerance of 1 that reaches into both.
  std::vector<Eigen::Vector3d> first, second;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) {
        first.emplace_back(i - 2.75, j - 1.0, k - 1.0);
        second.emplace_back(i + 0.75, j - 1.0, k - 1.0);
      }
  biofab::MorphologyOptions options;
  options.tolerance = 0.7;  // closest particles 1.5 apart > 2 * 0.7
  EXPECT_EQ(biofab::measure_doublet(first, second, 1.0, options).contact_length, 0.0);
  options.tolerance = 0.8;  // 1.5 < 2 * 0.8: touching; the middle slab [-0.8, 0.8] holds
                            // the inner faces, 2 wide across
  EXPECT_NEAR(biofab::measure_doublet(first, second, 1.0, options).contact_length, 2.0, 1e-12);
}

TEST(AppMorphology, OverlappingSpheresNeck) {
  const double a = 1.0;
  for (double d : {1.2, 1.6, 0.6}) {
    const Eigen::Vector3d axis = Eigen::Vector3d(1, 2, 0.5).normalized();  // not along x
    const auto first = sphere_surface(-0.5 * d * axis, a, dense);
    const auto second = sphere_surface(0.5 * d * axis, a, dense);
    biofab::MorphologyOptions options;
    options.tolerance = 0.004;
    const auto m = biofab::measure_doublet(first, second, a, options);
    const double neck = 2.0 * std::sqrt(a * a - 0.25 * d * d);
    // Error bound: the slab reaches h/2 past the neck, where the outline is wider by
    // slope * h/2 (slope d / sqrt(4a^2 - d^2)), plus the point spacing.
    const double slope = d / std::sqrt(4 * a * a - d * d);
    const double bound = slope * options.tolerance + 0.02;
    EXPECT_NEAR(m.contact_length, neck, bound) << "d = " << d;
    EXPECT_NEAR(m.length, d + 2 * a, 0.02) << "d = " << d;
    EXPECT_NEAR(m.width, 2 * a, 0.02) << "d = " << d;
    EXPECT_NEAR(m.sin2theta, 1.0 - 0.25 * d * d, 0.03) << "d = " << d;
  }
}

TEST(AppMorphology, CompleteFusionIntoOneSphere) {
  // Two spheroids of radius a fused at constant volume into one sphere of radius 2^(1/3) a,
  // their particles intermixed: sin^2 theta = (2^(1/3))^2 = 2^(2/3).
  const double a = 1.0, big = std::cbrt(2.0) * a;
  const auto all = sphere_surface(Eigen::Vector3d(0.3, 0.1, -0.2), big, dense);
  std::vector<Eigen::Vector3d> first, second;
  for (std::size_t i = 0; i < all.size(); ++i) (i % 2 == 0 ? first : second).push_back(all[i]);
  biofab::MorphologyOptions options;
  options.tolerance = 0.02;  // two tolerances exceed the point spacing (0.022): in contact
  const auto m = biofab::measure_doublet(first, second, a, options);
  EXPECT_NEAR(m.sin2theta, std::pow(2.0, 2.0 / 3.0), 0.03);
  EXPECT_NEAR(m.length, 2 * big, 0.02);
  EXPECT_NEAR(m.width, 2 * big, 0.02);
}

TEST(AppMorphology, WidthIsMeasuredInTheMicroscopeProjection) {
  // An elongated doublet: two prolate clouds stretched along z. Seen along z the width is
  // the x-y extent; seen along y it is the z extent.
  auto stretch = [](std::vector<Eigen::Vector3d> points) {
    for (Eigen::Vector3d& p : points) p.z() *= 3.0;
    return points;
  };
  const auto first = stretch(sphere_surface(Eigen::Vector3d(-1, 0, 0), 1.0, 8000));
  const auto second = stretch(sphere_surface(Eigen::Vector3d(1, 0, 0), 1.0, 8000));
  biofab::MorphologyOptions from_above;
  from_above.tolerance = 0.01;
  EXPECT_NEAR(biofab::measure_doublet(first, second, 1.0, from_above).width, 2.0, 0.03);
  biofab::MorphologyOptions from_side = from_above;
  from_side.view = Eigen::Vector3d::UnitY();
  EXPECT_NEAR(biofab::measure_doublet(first, second, 1.0, from_side).width, 6.0, 0.03);
}

TEST(AppMorphology, PaddingEnlargesEveryExtentByTheParticleRadius) {
  const auto first = sphere_surface(Eigen::Vector3d(-0.7, 0, 0), 1.0, 8000);
  const auto second = sphere_surface(Eigen::Vector3d(0.7, 0, 0), 1.0, 8000);
  biofab::MorphologyOptions bare;
  bare.tolerance = 0.01;
  biofab::MorphologyOptions padded = bare;
  padded.padding = 0.15;
  const auto a = biofab::measure_doublet(first, second, 1.0, bare);
  const auto b = biofab::measure_doublet(first, second, 1.0, padded);
  EXPECT_NEAR(b.length - a.length, 0.3, 1e-12);
  EXPECT_NEAR(b.width - a.width, 0.3, 1e-12);
  EXPECT_NEAR(b.contact_length - a.contact_length, 0.3, 1e-12);
  EXPECT_NEAR(a.contact_length, 2 * std::sqrt(1 - 0.49), 0.03);
}

TEST(AppMorphology, AdjacentPairsFollowCentreDistance) {
  const std::vector<Eigen::Vector3d> centres = {{0, 0, 0}, {5, 0, 0}, {2, 0, 0}, {2, 2.5, 0}};
  const auto pairs = biofab::adjacent_pairs(centres);
  ASSERT_EQ(pairs.size(), 3u);
  EXPECT_EQ(pairs[0], std::make_pair(0u, 2u));
  EXPECT_EQ(pairs[1], std::make_pair(2u, 3u));
  EXPECT_EQ(pairs[2], std::make_pair(1u, 2u));
  EXPECT_TRUE(biofab::adjacent_pairs({{0, 0, 0}}).empty());
}

TEST(AppMorphology, PairsFromParticleIds) {
  const auto a = sphere_surface(Eigen::Vector3d(0, 0, 0), 1.0, 4000);
  const auto b = sphere_surface(Eigen::Vector3d(1.6, 0, 0), 1.0, 4000);
  const auto c = sphere_surface(Eigen::Vector3d(4.2, 0, 0), 2.0, 8000);
  std::vector<Eigen::Vector3d> positions;
  std::vector<std::uint32_t> ids;
  for (const auto* group : {&a, &b, &c})
    for (const Eigen::Vector3d& p : *group) {
      positions.push_back(p);
      ids.push_back(static_cast<std::uint32_t>(group == &a ? 0 : group == &b ? 1 : 2));
    }
  const auto pairs = biofab::adjacent_pairs({{0, 0, 0}, {1.6, 0, 0}, {4.2, 0, 0}});
  biofab::MorphologyOptions options;
  options.tolerance = 0.01;
  const auto m = biofab::measure_pairs(positions, ids, {1.0, 1.0, 2.0}, pairs, options);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].first, 0u);
  EXPECT_EQ(m[0].second, 1u);
  EXPECT_NEAR(m[0].contact_length, 2 * std::sqrt(1 - 0.64), 0.05);
  EXPECT_EQ(m[1].first, 1u);
  EXPECT_EQ(m[1].second, 2u);
  // Spheres of radii 1 and 2 with centres 2.6 apart: the neck is their intersection circle,
  // where x^2 + y^2 = 1 meets (x - 2.6)^2 + y^2 = 4, x = (1 - 4 + 2.6^2) / 5.2.
  const double x = (1.0 - 4.0 + 2.6 * 2.6) / 5.2;
  EXPECT_NEAR(m[1].contact_length, 2 * std::sqrt(1 - x * x), 0.06);
  EXPECT_NEAR(m[1].sin2theta, std::pow(std::sqrt(1 - x * x) / 1.5, 2), 0.03);
  EXPECT_THROW(biofab::measure_pairs(positions, ids, {1.0, 1.0}, pairs, options), fabcore::InputError);
}

}  // namespace
