// Surface tension of the fluid model (Akinci et al. 2013, Material::surface_tension): it
// rounds a stretched drop that the plain fluid leaves stretched, its Laplace pressure
// follows 2 sigma / R, it conserves linear momentum, and the stable step honours the
// capillary limit.
#include "biofab/particles.h"
#include "biofab/simulation.h"
#include "biofab_test_support.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace biofab {
namespace {

using Vectors = std::vector<Eigen::Vector3d>;

constexpr double spacing = 0.25;

// The lattice sphere of radius 1 (spacing 1/4, about 260 particles), stretched by `stretch`
// along x and by 1 / sqrt(stretch) across, so that its volume stays.
Vectors stretched_drop(double stretch) {
  Vectors points = testing::jittered_sphere(Eigen::Vector3d::Zero(), 1.0, spacing, 5);
  for (Eigen::Vector3d& x : points) x = Eigen::Vector3d(stretch * x.x(), x.y() / std::sqrt(stretch), x.z() / std::sqrt(stretch));
  return points;
}

Material drop_material(double surface_tension) {
  Material material;
  material.young_modulus = 1e-4;
  material.poisson_ratio = 0.0;
  material.volume_constant = 0.0;
  material.plastic_creep = 0.0;
  material.stiffness = 100.0;
  material.viscosity = 0.3;
  material.surface_tension = surface_tension;
  return material;
}

EngineSettings drop_settings() {
  EngineSettings settings;
  settings.model = Model::Fluid;
  settings.medium.damping = 0.01;
  settings.medium.resistance = 0.0;
  settings.threads = 1;
  return settings;
}

// The mean of `values` over the particles within `radius` of the centre of mass.
double central_mean(const ParticleSystem& particles, const std::vector<double>& values, double radius) {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double mass = 0.0;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    centre += particles.masses[i] * particles.positions[i];
    mass += particles.masses[i];
  }
  centre /= mass;
  double sum = 0.0;
  int count = 0;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    if ((particles.positions[i] - centre).norm() >= radius) continue;
    sum += values[i];
    ++count;
  }
  return sum / count;
}

// A drop whose rest density is its initial central density (so that it starts at rest);
// volume 0: one lattice cell per point.
Simulation drop(const Vectors& points, Material material, double volume = 0.0) {
  if (volume == 0.0) volume = static_cast<double>(points.size()) * std::pow(spacing, 3);
  ParticleSystem particles;
  particles.add_spheroid(points, material, volume);
  const Simulation probe(particles, drop_settings());
  material.rest_density = central_mean(probe.particles(), probe.particle_densities(), 0.5);
  ParticleSystem rested;
  rested.add_spheroid(points, material, volume);
  return Simulation(std::move(rested), drop_settings());
}

void run(Simulation& simulation, double duration) {
  const double dt = simulation.stable_time_step();
  const auto steps = static_cast<int>(std::ceil(duration / dt));
  for (int k = 0; k < steps; ++k) simulation.step(dt);
}

// The ratio of the smallest to the largest principal second moment (1 for a sphere).
double moment_ratio(const ParticleSystem& particles) {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& x : particles.positions) centre += x / static_cast<double>(particles.size());
  Eigen::Matrix3d moment = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& x : particles.positions) moment += (x - centre) * (x - centre).transpose();
  const Eigen::Vector3d values = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(moment).eigenvalues();
  return values(0) / values(2);
}

TEST(SurfaceTension, RoundsAStretchedDropThatThePlainFluidLeavesStretched) {
  const Vectors points = stretched_drop(1.5);
  Simulation plain = drop(points, drop_material(0.0));
  ASSERT_LT(moment_ratio(plain.particles()), 0.35);
  Simulation tension = drop(points, drop_material(0.75));
  run(plain, 4.0);
  run(tension, 4.0);
  // Without surface tension nothing drives the drop round (0.21 on this build, from 0.29),
  // with it the drop rounds (0.92).
  EXPECT_LT(moment_ratio(plain.particles()), 0.5);
  EXPECT_GT(moment_ratio(tension.particles()), 0.85);
  for (const Eigen::Vector3d& x : tension.particles().positions) ASSERT_TRUE(x.allFinite());
}

TEST(SurfaceTension, LaplacePressureFollowsTwiceSigmaOverTheRadius) {
  // The settled drop's central pressure k (rho_c - rho0) above the plain drop's, against
  // 2 sigma / R, on the scene sampling the term is calibrated on (300 particles, jitter
  // 0.25, radius 1): within 25 % (1.136 and 2.257 for 1 and 2 on this build), and linear
  // in sigma.
  const Vectors points = sample_sphere(Eigen::Vector3d::Zero(), 1.0, 300, spheroid_seed(1, 0));
  const double volume = testing::sphere_volume(1.0);
  // The plain drop has the equation of state of the drops with surface tension (which keep
  // the unclamped one, forces/fluid_pressure.cpp) and a negligible tension.
  Simulation plain = drop(points, drop_material(1e-9), volume);
  run(plain, 2.0);
  const double stiffness = drop_material(0.0).stiffness;
  const double base = central_mean(plain.particles(), plain.particle_densities(), 0.5);
  double pressures[2] = {0.0, 0.0};
  const double sigmas[2] = {0.5, 1.0};
  for (int k = 0; k < 2; ++k) {
    Simulation tension = drop(points, drop_material(sigmas[k]), volume);
    run(tension, 2.0);
    pressures[k] = stiffness * (central_mean(tension.particles(), tension.particle_densities(), 0.5) - base);
    EXPECT_NEAR(pressures[k], 2.0 * sigmas[k], 0.25 * 2.0 * sigmas[k]) << "sigma " << sigmas[k];
  }
  EXPECT_NEAR(pressures[1] / pressures[0], 2.0, 0.3);
}

TEST(SurfaceTension, ConservesLinearMomentumBetweenTwoDrops) {
  ParticleSystem particles;
  particles.add_spheroid(testing::jittered_sphere(Eigen::Vector3d::Zero(), 1.0, spacing, 7), drop_material(0.75), 4.0);
  Material other = drop_material(0.25);
  other.rest_density = 1.2;
  particles.add_spheroid(testing::jittered_sphere(Eigen::Vector3d(2.1, 0.1, 0.0), 0.8, spacing, 8), other, 2.0);
  std::mt19937 random(3);
  std::uniform_real_distribution<double> value(-0.2, 0.2);
  double scale = 0.0;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    particles.velocities[i] = Eigen::Vector3d(value(random), value(random), value(random));
    scale += particles.masses[i] * particles.velocities[i].norm();
  }
  EngineSettings settings = drop_settings();
  settings.medium.damping = 0.0;
  Simulation simulation(particles, settings);
  const Eigen::Vector3d start = simulation.linear_momentum();
  for (int k = 0; k < 50; ++k) simulation.step(0.002);
  EXPECT_LT((simulation.linear_momentum() - start).norm(), 1e-10 * scale);
}

TEST(SurfaceTension, StableStepHonoursTheCapillaryLimit) {
  Material material = drop_material(1e4);
  material.stiffness = 1.0;
  material.viscosity = 0.0;
  ParticleSystem particles;
  particles.add_spheroid(testing::jittered_sphere(Eigen::Vector3d::Zero(), 1.0, spacing, 9), material, 4.0);
  const Simulation simulation(particles, drop_settings());
  const std::vector<double>& h = simulation.support_radii();
  const double smoothing = 0.5 * *std::min_element(h.begin(), h.end());
  // sqrt(rho h^3 / (2 pi sigma)) (Brackbill et al. 1992), below the acoustic 0.25 h / sqrt(k).
  const double expected = std::sqrt(std::pow(smoothing, 3) / (2.0 * fabcore::pi * 1e4));
  ASSERT_LT(expected, 0.25 * smoothing);
  EXPECT_NEAR(simulation.stable_time_step(), expected, 1e-12);
}

}  // namespace
}  // namespace biofab
