// Plasticity as the thesis defines it (7.1): the elastic limit is the yield, the plastic limit
// the largest plastic strain, and plastic flow changes the shape, not the volume.
#include "biofab/simulation.h"
#include "biofab_test_support.h"
#include "forces/solid_internal.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

namespace biofab {
namespace {

// A free block of 6 x 6 x 6 particles stretched along x by an initial velocity field
// v = rate (x - centre) e_x (with the lateral contraction of an isochoric stretch), then let
// go and damped to rest. Returns its final length along x over the rest length, from the
// second moments of the particle positions (the rigid part of the motion drops out).
struct StretchResult {
  double length_ratio = 0.0;
  double volume_ratio = 0.0;  // total_volume() at the end over the start
  double largest_plastic = 0.0;
};

StretchResult stretch_and_release(double elastic_limit, double plastic_limit) {
  Material material;
  material.young_modulus = 3.0;
  material.poisson_ratio = 0.3;
  material.volume_constant = 1.0;
  material.elastic_limit = elastic_limit;
  material.plastic_limit = plastic_limit;
  ParticleSystem particles;
  const std::vector<Eigen::Vector3d> points = testing::jittered_block(6, 6, 6, 0.2, 0.1, 5);
  particles.add_spheroid(points, material, static_cast<double>(points.size()) * 0.008);
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& x : points) centre += x / static_cast<double>(points.size());
  const double rate = 1.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d d = points[i] - centre;
    particles.velocities[i] = rate * Eigen::Vector3d(d.x(), -0.5 * d.y(), -0.5 * d.z());
  }
  EngineSettings settings;
  settings.rest_volumes = RestVolumes::Sampled;
  settings.medium.damping = 0.05;
  Simulation simulation(particles, settings);
  const double start_volume = simulation.total_volume();
  auto spread = [&]() {
    const ParticleSystem& p = simulation.particles();
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& x : p.positions) mean += x / static_cast<double>(p.size());
    double sum = 0.0;
    for (const Eigen::Vector3d& x : p.positions) sum += (x - mean).x() * (x - mean).x();
    return std::sqrt(sum / static_cast<double>(p.size()));
  };
  const double rest = spread();
  simulation.advance(12.0, 0.01, 0.5);
  StretchResult result;
  result.length_ratio = spread() / rest;
  result.volume_ratio = simulation.total_volume() / start_volume;
  for (double norm : simulation.plastic_strain_norms()) result.largest_plastic = std::max(result.largest_plastic, norm);
  return result;
}

TEST(Plasticity, ALargerPlasticLimitGivesMorePermanentDeformation) {
  // PL 0 is elastic: the block returns to its rest length (the damping leaves at most a
  // residual oscillation of a fraction of a per cent).
  const StretchResult elastic = stretch_and_release(0.01, 0.0);
  std::printf("plastic limit 0: final length / rest %.4f, volume ratio %.4f\n", elastic.length_ratio,
              elastic.volume_ratio);
  EXPECT_EQ(elastic.largest_plastic, 0.0);
  EXPECT_NEAR(elastic.length_ratio, 1.0, 5e-3);
  double previous = elastic.length_ratio;
  for (double limit : {0.02, 0.05, 0.1}) {
    const StretchResult plastic = stretch_and_release(0.01, limit);
    std::printf("plastic limit %.2f: final length / rest %.4f, volume ratio %.4f, largest plastic strain %.4f\n", limit,
                plastic.length_ratio, plastic.volume_ratio, plastic.largest_plastic);
    EXPECT_LE(plastic.largest_plastic, limit * (1.0 + 1e-12));
    // Strictly more permanent stretch than with the smaller limit, by a visible amount.
    EXPECT_GT(plastic.length_ratio, previous + 5e-3) << "plastic limit " << limit;
    previous = plastic.length_ratio;
  }
}

TEST(Plasticity, PlasticFlowKeepsTheVolume) {
  // A yield of 0 lets every particle flow as far as the limit allows; the flow is isochoric,
  // so the block that settles into its new shape keeps its volume (the additive flow of the
  // Green strain of the first releases lost about a fifth of it).
  const StretchResult flowed = stretch_and_release(0.0, 0.5);
  std::printf("yield 0, plastic limit 0.5: final length / rest %.4f, volume ratio %.6f\n", flowed.length_ratio,
              flowed.volume_ratio);
  EXPECT_GT(flowed.length_ratio, 1.05);
  EXPECT_NEAR(flowed.volume_ratio, 1.0, 0.01);
}

TEST(Plasticity, ClosedFormYieldTestAgreesWithTheEigensolver) {
  // The yield test's closed-form norm of the deviatoric log strain against the iterative
  // eigensolver on metrics C = F^T F: random stretches near the identity (down to 1e-6, where the eigensolver's own round-off is 1e-10
  // relative), two
  // and three coinciding eigenvalues, large ones, and metrics that are not positive definite.
  std::mt19937 random(7);
  std::normal_distribution<double> normal;
  auto reference = [](const Eigen::Matrix3d& c) {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(c);
    const Eigen::Array3d logs = 0.5 * solver.eigenvalues().array().log();
    return std::sqrt((logs - logs.mean()).square().sum());
  };
  double worst = 0.0;
  for (double scale : {1e-6, 1e-4, 1e-2, 0.1, 1.0}) {
    for (int sample = 0; sample < 200; ++sample) {
      Eigen::Matrix3d f = Eigen::Matrix3d::Identity();
      for (int k = 0; k < 9; ++k) f(k % 3, k / 3) += scale * normal(random);
      const Eigen::Matrix3d c = f.transpose() * f;
      const double exact = reference(c);
      const double closed = detail::deviatoric_log_norm(c);
      const double error = std::abs(closed - exact) / exact;
      worst = std::max(worst, error);
      EXPECT_LT(error, 1e-7) << "scale " << scale << " sample " << sample << ": " << closed << " vs " << exact;
      // The transcendental-free bound holds, and is tight for small strains.
      const double bound = detail::deviatoric_log_bound(c);
      EXPECT_GE(bound, exact * (1.0 - 1e-12)) << "scale " << scale << " sample " << sample;
      if (scale <= 1e-4) {
        EXPECT_LT(bound, exact * (1.0 + 20.0 * scale)) << "scale " << scale << " sample " << sample;
      }
    }
  }
  std::printf("worst relative error of the closed form over 1000 metrics: %.3g\n", worst);
  // Two coinciding eigenvalues (a uniaxial stretch, rotated) and three (a dilation).
  const Eigen::Matrix3d rotation = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Matrix3d uniaxial = rotation * Eigen::Vector3d(1.21, 1.0, 1.0).asDiagonal() * rotation.transpose();
  EXPECT_NEAR(detail::deviatoric_log_norm(uniaxial), 0.5 * std::log(1.21) * std::sqrt(2.0 / 3.0), 1e-8);
  EXPECT_EQ(detail::deviatoric_log_norm(2.5 * Eigen::Matrix3d::Identity()), 0.0);
  EXPECT_LT(detail::deviatoric_log_norm(Eigen::Vector3d(1.0, 1.0, -0.1).asDiagonal()), 0.0);
  EXPECT_LT(detail::deviatoric_log_norm(Eigen::Matrix3d::Zero()), 0.0);
  Eigen::Matrix3d broken = Eigen::Matrix3d::Identity();
  broken(1, 2) = broken(2, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_LT(detail::deviatoric_log_norm(broken), 0.0);
}

}  // namespace
}  // namespace biofab
