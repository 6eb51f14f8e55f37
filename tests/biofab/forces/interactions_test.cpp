// Interactions between spheroids, conservation laws, thread independence, the fluid
// terms and the integrator's guards.
#include "biofab/forces.h"
#include "biofab/simulation.h"
#include "fabcore/constants.h"
#include "forces/interactions_internal.h"
#include "biofab_test_support.h"
#include "fabcore/error.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace biofab {
namespace {

using testing::jittered_block;
using testing::jittered_sphere;

// Two spheroids of `radius` whose surfaces are `gap` apart along x.
ParticleSystem two_spheroids(double radius, double gap, const Material& material) {
  ParticleSystem particles;
  particles.add_spheroid(jittered_sphere(Eigen::Vector3d::Zero(), radius, 1.0, 11), material,
                         testing::sphere_volume(radius));
  particles.add_spheroid(jittered_sphere(Eigen::Vector3d(2 * radius + gap, 0.2, -0.1), radius, 1.0, 12), material,
                         testing::sphere_volume(radius));
  return particles;
}

void randomise_velocities(ParticleSystem& particles, double speed, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> value(-speed, speed);
  for (auto& v : particles.velocities) v = Eigen::Vector3d(value(random), value(random), value(random));
}

EngineSettings all_interactions(Model model) {
  EngineSettings settings;
  settings.model = model;
  settings.medium.damping = 0.0;
  settings.interactions.contact = default_contact();
  settings.interactions.lennard_jones = default_lennard_jones(2.0);
  settings.interactions.attraction = default_attraction(2.0);
  settings.interactions.adhesion = default_adhesion();
  settings.interactions.elastic_collisions = default_elastic_collisions();
  settings.hourglass_control = 0.1;
  return settings;
}

TEST(EngineInteractions, ContactLennardJonesAndAdhesionForcesAreTheExactGradient) {
  Material material;
  material.volume_constant = 0.0;
  ParticleSystem particles;
  particles.add_spheroid(jittered_block(4, 4, 3, 1.0, 0.2, 21), material, 48.0);
  // A second block close enough that the bodies overlap (contact), some pairs sit inside the
  // Lennard-Jones core (flat) and some in its well, and particles touch (adhesion).
  particles.add_spheroid(jittered_block(4, 4, 3, 1.0, 0.2, 22, Eigen::Vector3d(0.2, 0.3, 2.35)), material, 48.0);
  EngineSettings settings;
  settings.interactions.contact = default_contact();
  settings.interactions.lennard_jones = LennardJones{0.3, 0.8, 2.5};
  settings.interactions.adhesion = Adhesion{0.7, 1.0, 0.1};
  Simulation simulation(particles, settings);
  simulation.step(1e-6);  // makes the adhesion links
  EXPECT_GT(simulation.adhesion_links(), 0u);
  const std::vector<Eigen::Vector3d> base = simulation.particles().positions;
  const auto forces = simulation.conservative_forces();
  const double scale = testing::largest_norm(forces);
  ASSERT_GT(scale, 0.0);
  double worst = 0.0;
  const double delta = 1e-6;
  for (std::size_t i = 0; i < base.size(); i += 5) {
    for (int axis = 0; axis < 3; ++axis) {
      auto x = base;
      x[i][axis] += delta;
      simulation.set_positions(x);
      const double plus = simulation.potential_energy();
      x[i][axis] -= 2 * delta;
      simulation.set_positions(x);
      const double minus = simulation.potential_energy();
      worst = std::max(worst, std::abs(-(plus - minus) / (2 * delta) - forces[i][axis]) / scale);
    }
  }
  EXPECT_LT(worst, 1e-5);
}

TEST(EngineInteractions, LennardJonesIsFlatInsideItsMinimumAndCutOff) {
  // Per unit volume squared: 4 epsilon ((sigma / r)^12 - (sigma / r)^6) shifted to zero at
  // the cutoff, constant (no force) inside the minimum 2^(1/6) sigma, zero beyond the cutoff.
  const LennardJones lj{1.0, 1.0, 2.5};
  const double minimum = std::pow(2.0, 1.0 / 6.0);
  auto raw = [](double r) { return 4.0 * (std::pow(r, -12) - std::pow(r, -6)); };
  EXPECT_DOUBLE_EQ(detail::lennard_jones_derivative(lj, 0.5), 0.0);
  EXPECT_DOUBLE_EQ(detail::lennard_jones_derivative(lj, 0.99 * minimum), 0.0);
  EXPECT_DOUBLE_EQ(detail::lennard_jones_potential(lj, 0.5), raw(minimum) - raw(2.5));
  EXPECT_NEAR(detail::lennard_jones_potential(lj, 1.5), raw(1.5) - raw(2.5), 1e-15);
  const double h = 1e-6;
  EXPECT_NEAR(detail::lennard_jones_derivative(lj, 1.5),
              (detail::lennard_jones_potential(lj, 1.5 + h) - detail::lennard_jones_potential(lj, 1.5 - h)) / (2 * h), 1e-8);
  EXPECT_GT(detail::lennard_jones_derivative(lj, 1.5), 0.0);  // attractive in the well
  EXPECT_EQ(detail::lennard_jones_potential(lj, 2.5), 0.0);
  EXPECT_EQ(detail::lennard_jones_derivative(lj, 3.0), 0.0);
  // The step's form from r^2: the derivative over r, the same function.
  for (double r : {0.5, 0.99 * minimum, 1.01 * minimum, 1.3, 1.5, 2.0, 2.49, 2.5, 3.0}) {
    EXPECT_NEAR(detail::lennard_jones_derivative_over_r(lj, r * r), detail::lennard_jones_derivative(lj, r) / r, 1e-14)
        << "r " << r;
  }
  EXPECT_EQ(detail::lennard_jones_derivative_over_r(lj, 0.0), 0.0);
  // Two far-apart spheroids do not interact at all.
  ParticleSystem far = two_spheroids(2.0, 3.0, Material{});
  EngineSettings only_lj;
  only_lj.interactions.lennard_jones = lj;
  Simulation separated(far, only_lj);
  EXPECT_EQ(testing::largest_norm(separated.conservative_forces()), 0.0);
}

TEST(EngineInteractions, FreeBodyConservesMomentum) {
  Material material;
  material.elastic_limit = 0.02;
  ParticleSystem particles = two_spheroids(2.0, 0.3, material);
  randomise_velocities(particles, 0.3, 31);
  Simulation simulation(particles, all_interactions(Model::Solid));
  const Eigen::Vector3d linear = simulation.linear_momentum();
  const Eigen::Vector3d angular = simulation.angular_momentum();
  double linear_scale = 0.0, angular_scale = 0.0;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    linear_scale += particles.masses[i] * particles.velocities[i].norm();
    angular_scale += particles.masses[i] * particles.positions[i].norm() * particles.velocities[i].norm();
  }
  for (int k = 0; k < 100; ++k) simulation.step(0.01);
  EXPECT_GT(simulation.adhesion_links(), 0u);
  EXPECT_LT((simulation.linear_momentum() - linear).norm(), 1e-10 * linear_scale);
  EXPECT_LT((simulation.angular_momentum() - angular).norm(), 1e-10 * angular_scale);
}

// With and without the kernel gradient correction: its pressure pair term stays antisymmetric.
TEST(EngineInteractions, FluidConservesLinearMomentum) {
  Material material;
  material.rest_density = 1.3;
  ParticleSystem particles = two_spheroids(2.0, 0.3, material);
  randomise_velocities(particles, 0.3, 32);
  double scale = 0.0;
  for (std::size_t i = 0; i < particles.size(); ++i) scale += particles.masses[i] * particles.velocities[i].norm();
  for (bool corrected : {false, true}) {
    EngineSettings settings = all_interactions(Model::Fluid);
    settings.gradient_correction = corrected;
    Simulation simulation(particles, settings);
    const Eigen::Vector3d linear = simulation.linear_momentum();
    for (int k = 0; k < 50; ++k) simulation.step(0.01);
    EXPECT_LT((simulation.linear_momentum() - linear).norm(), 1e-10 * scale) << "gradient correction " << corrected;
  }
}

TEST(EngineInteractions, NearbySpheroidsWithAttractionApproach) {
  ParticleSystem particles = two_spheroids(2.0, 0.8, Material{});
  EngineSettings settings;
  settings.interactions.attraction = default_attraction(2.0);  // range 1.4 for spheroids of radius 2
  Simulation simulation(particles, settings);
  const double before = testing::centre_distance(simulation.particles());
  for (int k = 0; k < 100; ++k) simulation.step(0.01);
  const double after = testing::centre_distance(simulation.particles());
  // Constant pull a = strength / 2 on each spheroid (equal masses), with damping 0.01.
  EXPECT_LT(after, before - 0.01);
  EXPECT_LT(simulation.linear_momentum().norm(), 1e-12 * simulation.particles().size());

  // Out of range: no pull.
  ParticleSystem far = two_spheroids(2.0, 5.0, Material{});
  Simulation separated(far, settings);
  for (int k = 0; k < 10; ++k) separated.step(0.01);
  EXPECT_EQ(separated.kinetic_energy(), 0.0);
}

TEST(EngineInteractions, OneAndTwoThreadsGiveIdenticalResults) {
  Material material;
  material.elastic_limit = 0.02;
  material.surface_tension = 0.05;  // the fluid model's optional term; the solid leaves it out
  ParticleSystem particles = two_spheroids(2.0, 0.3, material);
  randomise_velocities(particles, 0.3, 41);
  std::vector<Eigen::Vector3d> result[2];
  for (int threads = 1; threads <= 2; ++threads) {
    for (Model model : {Model::Solid, Model::Fluid}) {
      EngineSettings settings = all_interactions(model);
      settings.threads = threads;
      settings.medium.resistance = 0.1;
      settings.medium.damping = 0.01;
      Simulation simulation(particles, settings);
      for (int k = 0; k < 6; ++k) simulation.step(0.01);
      auto positions = simulation.particles().positions;
      result[threads - 1].insert(result[threads - 1].end(), positions.begin(), positions.end());
    }
  }
  ASSERT_EQ(result[0].size(), result[1].size());
  std::size_t differing = 0;
  for (std::size_t i = 0; i < result[0].size(); ++i) differing += result[0][i] != result[1][i] ? 1 : 0;
  EXPECT_EQ(differing, 0u);
}

// The diagnostics of a frame (potential energy, conservative forces, densities) share the
// pairs of the current positions with the next step: asking for them between steps leaves
// every step exactly as it was, and asking twice gives the same.
TEST(EngineInteractions, DiagnosticsBetweenStepsChangeNothing) {
  Material material;
  material.elastic_limit = 0.02;
  ParticleSystem particles = two_spheroids(2.0, 0.3, material);
  randomise_velocities(particles, 0.3, 43);
  for (Model model : {Model::Solid, Model::Fluid}) {
    SCOPED_TRACE(model == Model::Solid ? "solid" : "fluid");
    const EngineSettings settings = all_interactions(model);
    Simulation plain(particles, settings), observed(particles, settings);
    std::vector<double> energies;
    for (int k = 0; k < 6; ++k) {
      plain.step(0.01);
      observed.step(0.01);
      energies.push_back(observed.potential_energy());
      (void)observed.conservative_forces();
      (void)observed.particle_densities();
      EXPECT_EQ(observed.potential_energy(), energies.back());
    }
    EXPECT_EQ(plain.particles().positions, observed.particles().positions);
    EXPECT_EQ(plain.particles().velocities, observed.particles().velocities);
    EXPECT_NE(energies.front(), energies.back());  // the state moved, so the comparisons can fail
  }
}

TEST(EngineInteractions, CollisionsReverseApproachingParticles) {
  // Two single-file columns hitting head on: with restitution 1 the normal relative velocity
  // of a colliding pair is reversed and momentum is kept.
  Material material;
  ParticleSystem particles;
  particles.add_spheroid(jittered_block(3, 3, 3, 1.0, 0.0, 1), material, 27.0);
  particles.add_spheroid(jittered_block(3, 3, 3, 1.0, 0.0, 2, Eigen::Vector3d(2.4, 0, 0)), material, 27.0);
  for (std::size_t i = 0; i < particles.size(); ++i) {
    particles.velocities[i] = Eigen::Vector3d(particles.spheroid[i] == 0 ? 1.0 : -1.0, 0, 0);
  }
  EngineSettings settings;
  settings.medium.damping = 0.0;
  settings.neighbours = 8;
  settings.interactions.elastic_collisions = ElasticCollisions{1.0};  // closer than a particle radius, 0.62
  Simulation simulation(particles, settings);
  const double energy = simulation.kinetic_energy();
  simulation.step(0.01);
  // The facing layers (x = 2 and x = 2.4) are 0.4 apart and approaching: they bounce.
  const ParticleSystem& p = simulation.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double x0 = p.rest_positions[i].x();
    if (std::abs(x0 - 2.0) < 1e-12) {
      EXPECT_NEAR(p.velocities[i].x(), -1.0, 1e-12);
    } else if (std::abs(x0 - 2.4) < 1e-12) {
      EXPECT_NEAR(p.velocities[i].x(), 1.0, 1e-12);
    } else {
      EXPECT_NEAR(std::abs(p.velocities[i].x()), 1.0, 1e-12);
    }
  }
  EXPECT_NEAR(simulation.kinetic_energy(), energy, 1e-9 * energy);
  EXPECT_LT(simulation.linear_momentum().norm(), 1e-12);
}

TEST(EngineInteractions, AdhesionLinksFormOnContactAndBreakWhenOverstretched) {
  Material material;
  ParticleSystem particles;
  particles.add_spheroid(jittered_block(2, 2, 2, 1.0, 0.0, 1), material, 8.0);
  particles.add_spheroid(jittered_block(2, 2, 2, 1.0, 0.0, 2, Eigen::Vector3d(1.9, 0, 0)), material, 8.0);
  EngineSettings settings;
  settings.neighbours = 4;
  settings.interactions.adhesion = Adhesion{1.0, 0.5, 0.1};
  Simulation simulation(particles, settings);
  EXPECT_EQ(simulation.adhesion_links(), 0u);
  simulation.step(1e-3);
  // Particles of volume 1 have the radius r = (3 / (4 pi))^(1/3) = 0.6204 and touch within
  // 2 r = 1.2407: the four facing pairs are 0.9 apart, the diagonal ones sqrt(1.81) = 1.345.
  EXPECT_EQ(simulation.adhesion_links(), 4u);
  // A link stretched from 0.9 to 1.2 (strain 1/3 > yield 0.1) pulls back and creeps.
  auto x = simulation.particles().positions;
  for (std::size_t i = 8; i < 16; ++i) x[i].x() += 0.3;
  simulation.set_positions(x);
  const auto forces = simulation.conservative_forces();
  // Spheroid 1 moved rigidly, so only its link (stiffness modulus r = 0.6204, stretch 0.3)
  // pulls it back.
  const double stiffness = std::cbrt(3.0 / (4.0 * fabcore::pi));
  EXPECT_NEAR(forces[8].x(), -0.3 * stiffness, 1e-9);
  EXPECT_NEAR(forces[4].x(), 0.3 * stiffness, 1e-9);
  simulation.step(1e-3);
  EXPECT_EQ(simulation.adhesion_links(), 4u);
  // Far beyond break strain: the links go.
  x = simulation.particles().positions;
  for (std::size_t i = 8; i < 16; ++i) x[i].x() += 5.0;
  simulation.set_positions(x);
  simulation.step(1e-3);
  EXPECT_EQ(simulation.adhesion_links(), 0u);
}

TEST(EngineInteractions, FluidDensityMatchesKernelSum) {
  ParticleSystem particles;
  particles.add_spheroid(jittered_sphere(Eigen::Vector3d::Zero(), 2.5, 1.0, 3), Material{}, testing::sphere_volume(2.5));
  EngineSettings settings;
  settings.model = Model::Fluid;
  Simulation simulation(particles, settings);
  const auto densities = simulation.particle_densities();
  const auto& h = simulation.support_radii();
  const ParticleSystem& p = simulation.particles();
  for (std::size_t i = 0; i < p.size(); i += 9) {
    double expected = 0.0;
    for (std::size_t j = 0; j < p.size(); ++j) {
      expected += p.masses[j] * poly6((p.positions[i] - p.positions[j]).squaredNorm(), j == i ? h[i] : 0.5 * (h[i] + h[j]));
    }
    EXPECT_NEAR(densities[i], expected, 1e-12 * expected);
  }
}

TEST(EngineIntegration, DetectsNonFiniteStateAndRejectsBadSettings) {
  Material material;
  material.young_modulus = 1e6;
  ParticleSystem particles;
  particles.add_spheroid(jittered_block(4, 4, 4, 1.0, 0.2, 5), material, 64.0);
  randomise_velocities(particles, 1.0, 5);
  Simulation simulation(particles, EngineSettings{});
  const double stable = simulation.stable_time_step();
  EXPECT_GT(stable, 0.0);
  EXPECT_LT(stable, 1e-3);
  bool raised = false;
  try {
    for (int k = 0; k < 2000; ++k) simulation.step(100 * stable);
  } catch (const fabcore::NumericalError& error) {
    raised = true;
    EXPECT_NE(std::string(error.what()).find("particle"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("step"), std::string::npos) << error.what();
  }
  EXPECT_TRUE(raised);

  EngineSettings bad;
  bad.medium.damping = 1.5;
  EXPECT_THROW(Simulation(particles, bad), fabcore::InputError);
  EngineSettings bad_lj;
  bad_lj.interactions.lennard_jones = LennardJones{1.0, -1.0, 2.0};
  EXPECT_THROW(Simulation(particles, bad_lj), fabcore::InputError);
  EXPECT_THROW(simulation.step(-1.0), fabcore::InputError);
}

TEST(EngineIntegration, StableStepFollowsTheAcousticAndViscousLimits) {
  Material material;
  material.young_modulus = 3.0;
  material.poisson_ratio = 0.45;
  material.volume_constant = 1.4;
  material.viscosity = 5.0;
  ParticleSystem particles;
  particles.add_spheroid(jittered_sphere(Eigen::Vector3d::Zero(), 2.5, 1.0, 4), material, testing::sphere_volume(2.5));
  const double lambda = 3.0 * 0.45 / (1.45 * 0.1), mu = 3.0 / 2.9;
  const double speed = std::sqrt((lambda + 2 * mu + 1.4) / material.density);
  for (Model model : {Model::Solid, Model::Fluid}) {
    EngineSettings settings;
    settings.model = model;
    settings.hourglass_control = 0.0;  // its own limit is tested with the hourglass penalty
    Simulation simulation(particles, settings);
    const auto& h = simulation.support_radii();
    const double smallest = *std::min_element(h.begin(), h.end());
    double expected = 0.25 * (0.5 * smallest) / speed;  // at rest: no velocity, no force yet
    if (model == Model::Fluid) expected = std::min(expected, 0.125 * std::pow(0.5 * smallest, 2) / 5.0);
    EXPECT_NEAR(simulation.stable_time_step(), expected, 1e-14);
  }
}

TEST(EngineIntegration, StableStepKeepsAStiffBodyBounded) {
  Material material;
  material.young_modulus = 1000.0;
  material.poisson_ratio = 0.45;
  ParticleSystem particles;
  particles.add_spheroid(jittered_sphere(Eigen::Vector3d::Zero(), 2.5, 1.0, 8), material, testing::sphere_volume(2.5));
  randomise_velocities(particles, 0.05, 8);
  EngineSettings settings;
  settings.medium.damping = 0.0;
  Simulation simulation(particles, settings);
  const double energy = simulation.kinetic_energy();
  const std::size_t taken = simulation.advance(1.0, 0.01, 1.0);
  std::printf("stiff body: %zu sub-steps of at most %.3g, energy %.6g -> %.6g\n", taken, simulation.stable_time_step(),
              energy, simulation.kinetic_energy() + simulation.potential_energy());
  EXPECT_GT(taken, 100u);  // the thesis step 0.01 is too long for this material
  EXPECT_NEAR(simulation.time(), 1.0, 1e-12);
  // Symplectic Euler at a stable step keeps the total energy near its start.
  EXPECT_LT(simulation.kinetic_energy() + simulation.potential_energy(), 1.5 * energy);
}


// A regular lattice of fluid particles whose masses grow linearly in y has a linear pressure
// in its interior. The acceleration of the centre particle from rest is -(dp/dy) / rho_i;
// the plain spiky gradient misses it by the lattice sum (0.956 at h = 2 s, 33 neighbours),
// the kernel gradient correction (Bonet & Lok 1999) finds it to second order in the slope.
TEST(EngineInteractions, GradientCorrectionMakesALinearPressureGradientExact) {
  constexpr int side = 11, centre = side / 2;
  constexpr double slope = 0.01;
  Material material;
  material.young_modulus = 1e-4;  // the equation of state alone
  material.poisson_ratio = 0.0;
  material.volume_constant = 0.0;
  material.stiffness = 1.0;
  material.rest_density = 0.5;
  material.viscosity = 0.0;
  const std::vector<Eigen::Vector3d> points = jittered_block(side, side, side, 1.0, 0.0, 1);
  auto index = [](int i, int j, int k) { return static_cast<std::size_t>((i * side + j) * side + k); };
  double relative_error[2] = {0.0, 0.0};
  for (int corrected = 0; corrected < 2; ++corrected) {
    ParticleSystem particles;
    particles.add_spheroid(points, material, static_cast<double>(points.size()));
    for (std::size_t a = 0; a < points.size(); ++a) particles.masses[a] = 1.0 + slope * (points[a].y() - centre);
    EngineSettings settings;
    settings.model = Model::Fluid;
    settings.neighbours = 33;
    settings.medium.damping = 0.0;
    settings.gradient_correction = corrected == 1;
    settings.threads = 1;
    Simulation simulation(particles, settings);
    const std::vector<double> densities = simulation.particle_densities();
    auto pressure = [&](std::size_t a) { return material.stiffness * (densities[a] - material.rest_density); };
    const std::size_t middle = index(centre, centre, centre);
    const double gradient = 0.5 * (pressure(index(centre, centre + 1, centre)) - pressure(index(centre, centre - 1, centre)));
    ASSERT_GT(gradient, 0.0);
    const double dt = 1e-3;
    simulation.step(dt);
    const Eigen::Vector3d acceleration = simulation.particles().velocities[middle] / dt;
    const double expected = -gradient / densities[middle];
    relative_error[corrected] = std::abs(acceleration.y() - expected) / std::abs(expected);
    EXPECT_LT(std::hypot(acceleration.x(), acceleration.z()), 1e-9 * std::abs(expected));
  }
  EXPECT_GT(relative_error[0], 0.03);  // the plain lattice-sum bias, 1 - 0.956
  EXPECT_LT(relative_error[0], 0.06);
  EXPECT_LT(relative_error[1], 1e-3);
}

}  // namespace
}  // namespace biofab
