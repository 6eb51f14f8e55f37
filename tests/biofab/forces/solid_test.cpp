// Solid model of Müller et al. 2004: MLS gradient, rigid invariance, forces as exact
// energy gradients, the strain convention (physical E), and rest.
#include "biofab/simulation.h"
#include "biofab_test_support.h"
#include "fabcore/error.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>

namespace biofab {
namespace {

using testing::block_system;
using testing::jittered_block;

EngineSettings quiet_settings() {
  EngineSettings settings;
  settings.medium.damping = 0.0;
  return settings;
}

TEST(EngineSolid, MlsGradientIsExactForLinearDisplacement) {
  ParticleSystem particles = block_system(6, 6, 6, Material{}, 1);
  Simulation simulation(particles, quiet_settings());
  Eigen::Matrix3d gradient;
  gradient << 0.03, -0.2, 0.1, 0.05, 0.12, -0.07, 0.3, 0.01, -0.15;
  const Eigen::Vector3d shift(0.4, -1.0, 2.0);
  std::vector<Eigen::Vector3d> moved = particles.rest_positions;
  for (auto& x : moved) x += gradient * x + shift;
  simulation.set_positions(moved);
  const auto gradients = simulation.deformation_gradients();
  double error = 0.0;
  for (const auto& f : gradients) error = std::max(error, (f - Eigen::Matrix3d::Identity() - gradient).norm());
  EXPECT_LT(error, 1e-10);
  EXPECT_EQ(simulation.ill_conditioned_particles(), 0u);
}

TEST(EngineSolid, RigidMotionHasNoElasticOrVolumeForce) {
  Material material;
  material.volume_constant = 2.0;
  ParticleSystem particles = block_system(5, 5, 5, material, 2);
  EngineSettings settings = quiet_settings();
  settings.hourglass_control = 0.2;
  Simulation simulation(particles, settings);
  // Force scale: the same body under a 1 % stretch.
  std::vector<Eigen::Vector3d> stretched = particles.rest_positions;
  for (auto& x : stretched) x.x() *= 1.01;
  simulation.set_positions(stretched);
  const double scale = testing::largest_norm(simulation.conservative_forces());
  const double energy_scale = simulation.potential_energy();
  ASSERT_GT(scale, 0.0);

  const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(1.1, Eigen::Vector3d(1.0, 2.0, -0.5).normalized()).toRotationMatrix();
  std::vector<Eigen::Vector3d> moved = particles.rest_positions;
  for (auto& x : moved) x = rotation * x + Eigen::Vector3d(3.0, -2.0, 1.0);
  simulation.set_positions(moved);
  EXPECT_LT(testing::largest_norm(simulation.conservative_forces()), 1e-10 * scale);
  EXPECT_LT(std::abs(simulation.potential_energy()), 1e-10 * energy_scale);
}

// Central differences of the total energy against the forces, with plastic strain present.
void expect_forces_match_energy(Simulation& simulation, double tolerance) {
  const std::vector<Eigen::Vector3d> base = simulation.particles().positions;
  const std::vector<Eigen::Vector3d> forces = simulation.conservative_forces();
  const double scale = testing::largest_norm(forces);
  ASSERT_GT(scale, 0.0);
  const double delta = 1e-6;
  double worst = 0.0;
  for (std::size_t i = 0; i < base.size(); i += 7) {
    for (int axis = 0; axis < 3; ++axis) {
      std::vector<Eigen::Vector3d> x = base;
      x[i][axis] += delta;
      simulation.set_positions(x);
      const double plus = simulation.potential_energy();
      x[i][axis] -= 2.0 * delta;
      simulation.set_positions(x);
      const double minus = simulation.potential_energy();
      const double numeric = -(plus - minus) / (2.0 * delta);
      worst = std::max(worst, std::abs(numeric - forces[i][axis]) / scale);
    }
  }
  simulation.set_positions(base);
  EXPECT_LT(worst, tolerance);
}

TEST(EngineSolid, ForcesAreTheExactGradientOfElasticAndVolumeEnergy) {
  Material material;
  material.volume_constant = 1.4;
  material.elastic_limit = 0.01;
  ParticleSystem particles = block_system(5, 5, 4, material, 3);
  std::mt19937 random(7);
  std::uniform_real_distribution<double> noise(-0.08, 0.08);
  for (auto& x : particles.positions) {
    x += Eigen::Vector3d(0.1 * x.y() * x.y() + noise(random), 0.05 * x.x() * x.z() + noise(random),
                         -0.08 * x.z() + noise(random));
  }
  EngineSettings settings = quiet_settings();
  settings.hourglass_control = 0.2;
  Simulation simulation(particles, settings);
  simulation.step(1e-4);  // leaves a plastic strain behind
  double plastic = 0.0;
  for (double norm : simulation.plastic_strain_norms()) plastic = std::max(plastic, norm);
  EXPECT_GT(plastic, 0.0);
  expect_forces_match_energy(simulation, 1e-5);
}

TEST(EngineSolid, UniaxialStrainEnergyHasThePhysicalYoungModulus) {
  Material material;
  material.young_modulus = 2.5;
  material.poisson_ratio = 0.3;
  material.volume_constant = 0.0;
  material.plastic_creep = 0.0;
  ParticleSystem particles = block_system(10, 5, 5, material, 4);
  EngineSettings settings = quiet_settings();
  settings.rest_volumes = RestVolumes::Normalised;
  Simulation simulation(particles, settings);
  // Uniaxial stress: stretch e along x with the lateral contraction -nu e.
  const double e = 1e-4;
  std::vector<Eigen::Vector3d> moved = particles.rest_positions;
  for (auto& x : moved) x = Eigen::Vector3d(x.x() * (1 + e), x.y() * (1 - 0.3 * e), x.z() * (1 - 0.3 * e));
  simulation.set_positions(moved);
  double volume = 0.0;
  for (double v : simulation.particles().rest_volumes) volume += v;
  EXPECT_NEAR(volume, 250.0, 1e-9);  // normalised rest volumes partition the block
  const double measured = 2.0 * simulation.potential_energy() / (e * e * volume);
  std::printf("uniaxial energy: E measured %.6f, scene E %.6f\n", measured, material.young_modulus);
  EXPECT_NEAR(measured / material.young_modulus, 1.0, 0.01);
}

// A bar pulled by equal and opposite end loads, relaxed to equilibrium by damped dynamics
// on the conservative forces: stress / interior strain gives Young's modulus.
TEST(EngineSolid, BarUnderEndLoadsRecoversYoungModulus) {
  Material material;
  material.young_modulus = 2.0;
  material.poisson_ratio = 0.3;
  material.volume_constant = 0.0;
  material.plastic_creep = 0.0;
  const int nx = 12, ny = 5, nz = 5, layer = ny * nz;
  ParticleSystem particles;
  const auto rest = jittered_block(nx, ny, nz, 1.0, 0.1, 3);
  particles.add_spheroid(rest, material, static_cast<double>(rest.size()));
  Simulation simulation(particles, quiet_settings());
  const double stress = 0.002 * material.young_modulus;
  const double load = stress * ny * nz / layer;  // cross-section ny * nz spacings^2
  const double dt = 0.5 * simulation.stable_time_step();
  std::vector<Eigen::Vector3d> x = rest, v(rest.size(), Eigen::Vector3d::Zero());
  const double mass = simulation.particles().masses[0];
  for (int k = 0; k < 3000; ++k) {
    simulation.set_positions(x);
    std::vector<Eigen::Vector3d> f = simulation.conservative_forces();
    for (int a = 0; a < layer; ++a) {
      f[a].x() -= load;
      f[(nx - 1) * layer + a].x() += load;
    }
    for (std::size_t i = 0; i < x.size(); ++i) {
      v[i] = 0.995 * (v[i] + dt * f[i] / mass);
      x[i] += dt * v[i];
    }
  }
  const auto mean_x = [&](int slab, const std::vector<Eigen::Vector3d>& y) {
    double sum = 0.0;
    for (int a = 0; a < layer; ++a) sum += y[slab * layer + a].x();
    return sum / layer;
  };
  const int first = 3, last = nx - 4;  // away from the loaded ends
  const double strain = (mean_x(last, x) - mean_x(first, x)) / (mean_x(last, rest) - mean_x(first, rest)) - 1.0;
  const double measured = stress / strain;
  std::printf("bar under end loads: E measured %.4f, scene E %.4f\n", measured, material.young_modulus);
  EXPECT_NEAR(measured / material.young_modulus, 1.0, 0.05);
}

TEST(EngineSolid, SpheroidAtRestStaysAtRest) {
  ParticleSystem particles;
  const auto points = testing::jittered_sphere(Eigen::Vector3d(1, 2, 3), 3.0, 1.0, 5);
  particles.add_spheroid(points, Material{}, testing::sphere_volume(3.0));
  EngineSettings settings;
  settings.interactions.lennard_jones = default_lennard_jones(1.0);
  settings.interactions.elastic_collisions = default_elastic_collisions();
  settings.interactions.adhesion = default_adhesion();
  Simulation simulation(particles, settings);
  for (int k = 0; k < 50; ++k) simulation.step(0.01);
  double moved = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    moved = std::max(moved, (simulation.particles().positions[i] - points[i]).norm());
  }
  EXPECT_LT(moved, 1e-12);
  EXPECT_NEAR(simulation.total_volume(), testing::sphere_volume(3.0), 1e-9);
  EXPECT_NEAR(simulation.mean_density(), Material{}.density, 1e-12);
  EXPECT_EQ(simulation.steps(), 50u);
}

TEST(EngineSolid, PlasticFlowStopsAtTheYieldAndTheMaximum) {
  for (const double maximum : {10.0, 0.05}) {
    Material material;
    material.elastic_limit = 0.02;
    material.plastic_limit = maximum;
    ParticleSystem particles = block_system(5, 5, 5, material, 9);
    Simulation simulation(particles, quiet_settings());
    // Uniform simple shear: every particle sees the same exact F.
    Eigen::Matrix3d f = Eigen::Matrix3d::Identity();
    f(0, 1) = 0.2;
    std::vector<Eigen::Vector3d> moved = particles.rest_positions;
    for (auto& x : moved) x = f * x;
    simulation.set_positions(moved);
    simulation.step(1e-9);
    // The elastic log strain 1/2 log(F^T F) (no plastic strain yet); simple shear is isochoric,
    // so it is its own deviator.
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> stretch(f.transpose() * f);
    const Eigen::Vector3d logarithms = 0.5 * stretch.eigenvalues().array().log();
    const Eigen::Matrix3d strain =
        stretch.eigenvectors() * logarithms.asDiagonal() * stretch.eigenvectors().transpose();
    const Eigen::Matrix3d deviator = strain - strain.trace() / 3.0 * Eigen::Matrix3d::Identity();
    const double expected = std::min(deviator.norm() - 0.02, maximum);
    for (double norm : simulation.plastic_strain_norms()) EXPECT_NEAR(norm, expected, 1e-8);
  }
}

TEST(EngineSolid, HourglassControlPenalisesOnlyNonAffineMotion) {
  Material material;
  material.volume_constant = 0.0;
  ParticleSystem particles = block_system(5, 5, 5, material, 10);
  EngineSettings plain = quiet_settings();
  plain.hourglass_control = 0.0;
  EngineSettings controlled = quiet_settings();
  controlled.hourglass_control = 1.0;
  Simulation without(particles, plain);
  Simulation with(particles, controlled);
  // Affine: the same energy with and without the control.
  Eigen::Matrix3d f = Eigen::Matrix3d::Identity();
  f(0, 1) = 0.05;
  f(2, 2) = 1.03;
  std::vector<Eigen::Vector3d> affine = particles.rest_positions;
  for (auto& x : affine) x = f * x;
  without.set_positions(affine);
  with.set_positions(affine);
  EXPECT_NEAR(with.potential_energy(), without.potential_energy(), 1e-12 * without.potential_energy());
  // Checkerboard zig-zag: costs more with the control.
  std::vector<Eigen::Vector3d> zigzag = particles.rest_positions;
  for (std::size_t i = 0; i < zigzag.size(); ++i) zigzag[i].z() += (i % 2 == 0 ? 0.02 : -0.02);
  without.set_positions(zigzag);
  with.set_positions(zigzag);
  EXPECT_GT(with.potential_energy(), 1.05 * without.potential_energy());
}

TEST(EngineSolid, CoplanarNeighboursAreDetectedAndHandled) {
  ParticleSystem particles;
  auto points = jittered_block(6, 6, 1, 1.0, 0.2, 6);
  for (auto& x : points) x.z() = 0.0;
  particles.add_spheroid(points, Material{}, 36.0);
  Simulation simulation(particles, quiet_settings());
  EXPECT_EQ(simulation.ill_conditioned_particles(), points.size());
  // In-plane linear displacement: the in-plane gradient is still exact, the rest is I.
  Eigen::Matrix3d gradient = Eigen::Matrix3d::Zero();
  gradient.topLeftCorner<2, 2>() << 0.02, -0.1, 0.05, 0.03;
  std::vector<Eigen::Vector3d> moved = points;
  for (auto& x : moved) x += gradient * x;
  simulation.set_positions(moved);
  for (const auto& f : simulation.deformation_gradients()) {
    EXPECT_LT((f - Eigen::Matrix3d::Identity() - gradient).norm(), 1e-10);
  }
}

TEST(EngineSolid, RejectsTooFewParticles) {
  ParticleSystem particles;
  particles.add_spheroid(jittered_block(2, 2, 2, 1.0, 0.1, 1), Material{}, 8.0);
  EXPECT_THROW(Simulation(particles, EngineSettings{}), fabcore::InputError);
}

}  // namespace
}  // namespace biofab
