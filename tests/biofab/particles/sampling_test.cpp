// Sampling of spheroids: exact counts, points inside the sphere, reproducible from the
// seed, masses from density and volume.
#include "fabcore/constants.h"
#include "biofab/particles.h"

#include "fabcore/error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace {

using fabcore::pi;

TEST(AppSampling, GeneratorFollowsTheStandardMersenneTwister) {
  // The C++ standard fixes the 10000th output of a default-seeded std::mt19937_64.
  biofab::UniformRandom random(5489u);
  double value = 0.0;
  for (int i = 0; i < 10000; ++i) value = random.next();
  EXPECT_EQ(value, static_cast<double>(9981545732273789042ull >> 11) * 0x1.0p-53);
  for (int i = 0; i < 1000; ++i) {
    const double u = random.next(-2.0, 3.0);
    ASSERT_GE(u, -2.0);
    ASSERT_LT(u, 3.0);
  }
}

TEST(AppSampling, ExactCountInsideTheSphere) {
  const Eigen::Vector3d centre(0.5, -1.0, 2.0);
  for (std::size_t count : {1u, 2u, 7u, 100u, 1000u, 5000u}) {
    for (double radius : {0.3, 1.0, 25.0}) {
      const auto points = biofab::sample_sphere(centre, radius, count, 42);
      ASSERT_EQ(points.size(), count);
      for (const Eigen::Vector3d& p : points) ASSERT_LE((p - centre).norm(), radius * (1.0 + 1e-12));
    }
  }
}

TEST(AppSampling, ReproducibleFromTheSeed) {
  const auto a = biofab::sample_sphere(Eigen::Vector3d::Zero(), 1.0, 500, 7);
  const auto b = biofab::sample_sphere(Eigen::Vector3d::Zero(), 1.0, 500, 7);
  const auto c = biofab::sample_sphere(Eigen::Vector3d::Zero(), 1.0, 500, 8);
  ASSERT_EQ(a.size(), b.size());
  double difference = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i], b[i]);
    difference = std::max(difference, (a[i] - c[i]).norm());
  }
  EXPECT_GT(difference, 1e-3);  // another seed gives another jitter
  EXPECT_NE(biofab::spheroid_seed(1, 0), biofab::spheroid_seed(1, 1));
  EXPECT_NE(biofab::spheroid_seed(1, 0), biofab::spheroid_seed(2, 0));
}

TEST(AppSampling, FillsTheSphereUniformly) {
  const double radius = 2.0;
  const std::size_t count = 4000;
  const auto points = biofab::sample_sphere(Eigen::Vector3d::Zero(), radius, count, 3);
  const double spacing = biofab::particle_spacing(radius, count);
  EXPECT_NEAR(spacing, std::cbrt(4.0 / 3.0 * pi * 8.0 / 4000.0), 1e-12);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  std::size_t inner = 0;
  double outermost = 0.0;
  for (const Eigen::Vector3d& p : points) {
    mean += p;
    if (p.norm() < 0.5 * radius) ++inner;
    outermost = std::max(outermost, p.norm());
  }
  mean /= static_cast<double>(count);
  EXPECT_LT(mean.norm(), 0.1 * spacing);
  // A uniform fill puts 1/8 of the points inside half the radius.
  EXPECT_NEAR(static_cast<double>(inner) / static_cast<double>(count), 0.125, 0.0125);
  // The outer layer reaches the surface to within one spacing.
  EXPECT_GT(outermost, radius - spacing);
  // Nearest-neighbour distances stay close to the lattice spacing.
  double nearest_sum = 0.0, nearest_min = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < count; ++i) {
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < count; ++j)
      if (i != j) nearest = std::min(nearest, (points[i] - points[j]).norm());
    nearest_sum += nearest;
    nearest_min = std::min(nearest_min, nearest);
  }
  EXPECT_GT(nearest_sum / static_cast<double>(count), 0.6 * spacing);
  EXPECT_LT(nearest_sum / static_cast<double>(count), spacing);
  EXPECT_GT(nearest_min, 0.1 * spacing);
}

TEST(AppSampling, WithoutJitterTheLatticeIsRegular) {
  biofab::SphereSampling regular;
  regular.jitter = 0.0;
  const double radius = 1.0;
  const std::size_t count = 800;
  const auto points = biofab::sample_sphere(Eigen::Vector3d::Zero(), radius, count, 1, regular);
  // One nearest distance for every point: the lattice spacing, less the few per cent by
  // which the outermost nodes are pulled inside the sphere.
  const double spacing = biofab::particle_spacing(radius, count);
  std::vector<double> nearest(count, std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < count; ++i)
    for (std::size_t j = 0; j < count; ++j)
      if (i != j) nearest[i] = std::min(nearest[i], (points[i] - points[j]).norm());
  EXPECT_NEAR(nearest[0], spacing, 0.03 * spacing);
  for (std::size_t i = 0; i < count; ++i) ASSERT_NEAR(nearest[i], nearest[0], 1e-12);
}

TEST(AppSampling, MassesAddUpToDensityTimesVolume) {
  for (std::size_t count : {1u, 10u, 333u}) {
    const double radius = 1.7, density = 2.5;
    const double total = biofab::particle_mass(radius, count, density) * static_cast<double>(count);
    EXPECT_NEAR(total, density * 4.0 / 3.0 * pi * std::pow(radius, 3), 1e-12 * total);
    EXPECT_NEAR(biofab::particle_volume(radius, count) * static_cast<double>(count),
                4.0 / 3.0 * pi * std::pow(radius, 3), 1e-12);
  }
}

TEST(AppSampling, RejectsMeaninglessInput) {
  EXPECT_THROW(biofab::sample_sphere(Eigen::Vector3d::Zero(), 0.0, 10, 1), fabcore::InputError);
  EXPECT_THROW(biofab::sample_sphere(Eigen::Vector3d::Zero(), -1.0, 10, 1), fabcore::InputError);
  EXPECT_THROW(biofab::sample_sphere(Eigen::Vector3d::Zero(), 1.0, 0, 1), fabcore::InputError);
  biofab::SphereSampling wild;
  wild.jitter = 0.8;
  EXPECT_THROW(biofab::sample_sphere(Eigen::Vector3d::Zero(), 1.0, 10, 1, wild), fabcore::InputError);
}

}  // namespace
