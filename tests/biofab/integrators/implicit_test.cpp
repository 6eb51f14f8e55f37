// Implicit (backward Euler) integration of the solid: the assembled stiffness against the
// derivative of the forces, stability of a stiff, nearly incompressible block at the
// thesis' dt = 0.01 (where the explicit scheme diverges), agreement with the explicit
// scheme on a soft block, and the reuse of one symbolic factorisation.
#include "biofab/simulation.h"
#include "biofab_test_support.h"
#include "fabcore/error.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

namespace biofab {
namespace {

using Vectors = std::vector<Eigen::Vector3d>;

ParticleSystem block(int side, const Material& material, unsigned seed) {
  return testing::block_system(side, side, side, material, seed);
}

// Thesis material (YM 3, PR 0.45, VolC 1.4) made a thousand times stiffer and nearly
// incompressible.
Material stiff_material() {
  Material material;
  material.young_modulus = 3000.0;
  material.poisson_ratio = 0.499;
  return material;
}

EngineSettings settings_for(Integrator integrator) {
  EngineSettings settings;
  settings.medium.damping = 0.0;
  settings.integrator = integrator;
  return settings;
}

double largest_difference(const Vectors& a, const Vectors& b) {
  double largest = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) largest = std::max(largest, (a[i] - b[i]).norm());
  return largest;
}

// A rigid drift, a spin and a shear rate: every kind of motion the solid must carry.
Vectors initial_velocities(const ParticleSystem& particles, double scale) {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& x : particles.rest_positions) centre += x;
  centre /= static_cast<double>(particles.size());
  Vectors velocities;
  for (const auto& x : particles.rest_positions) {
    const Eigen::Vector3d r = x - centre;
    velocities.push_back(scale * (Eigen::Vector3d(0.3, -0.2, 0.1) + Eigen::Vector3d(0.0, 0.0, 0.4).cross(r) +
                                  Eigen::Vector3d(0.2 * r.y(), 0.0, 0.0)));
  }
  return velocities;
}

void check_stiffness_against_forces(double hourglass) {
  ParticleSystem particles = block(5, Material{}, 3);
  EngineSettings settings = settings_for(Integrator::Implicit);
  settings.hourglass_control = hourglass;
  Simulation simulation(particles, settings);
  // A small stretch in every direction (with shear and some noise): every particle's stress
  // is tensile, so no Hessian is indefinite and K is exact.
  Eigen::Matrix3d gradient;
  gradient << 0.012, 0.002, -0.001, 0.002, 0.008, 0.001, -0.001, 0.001, 0.010;
  Vectors deformed = particles.rest_positions;
  std::mt19937 random(5);
  std::uniform_real_distribution<double> noise(-1.0, 1.0);
  for (auto& x : deformed) x += gradient * x + 1e-4 * Eigen::Vector3d(noise(random), noise(random), noise(random));
  Vectors direction(deformed.size());
  for (auto& d : direction) d = Eigen::Vector3d(noise(random), noise(random), noise(random));
  simulation.set_positions(deformed);
  const Vectors product = simulation.stiffness_product(direction);
  ASSERT_EQ(simulation.implicit_statistics().projected_particles, 0u);

  const double step = 1e-6;
  Vectors plus = deformed, minus = deformed;
  for (std::size_t i = 0; i < deformed.size(); ++i) {
    plus[i] += step * direction[i];
    minus[i] -= step * direction[i];
  }
  simulation.set_positions(plus);
  const Vectors forces_plus = simulation.conservative_forces();
  simulation.set_positions(minus);
  const Vectors forces_minus = simulation.conservative_forces();
  double error = 0.0;
  for (std::size_t i = 0; i < deformed.size(); ++i) {
    const Eigen::Vector3d derivative = (forces_plus[i] - forces_minus[i]) / (2.0 * step);
    error = std::max(error, (product[i] + derivative).norm());
  }
  const double scale = testing::largest_norm(product);
  std::printf("hourglass %.2f: |K d| max %.6g, |K d + df/dx d| max %.3g\n", hourglass, scale, error);
  ASSERT_GT(scale, 0.0);
  // Central differences: O(step^2) truncation plus round-off |f| eps / step.
  EXPECT_LT(error, 1e-6 * scale);
}

TEST(ImplicitIntegrator, StiffnessIsTheDerivativeOfTheForces) { check_stiffness_against_forces(0.0); }

TEST(ImplicitIntegrator, StiffnessIncludesTheHourglassPenalty) { check_stiffness_against_forces(0.1); }

TEST(ImplicitIntegrator, StiffnessVanishesOnRigidMotionAtRest) {
  ParticleSystem particles = block(4, stiff_material(), 4);
  Simulation simulation(particles, settings_for(Integrator::Implicit));
  const Vectors translation(particles.size(), Eigen::Vector3d(1.0, -2.0, 0.5));
  Vectors stretch;
  for (const auto& x : particles.rest_positions) stretch.push_back(Eigen::Vector3d(x.x(), 0.0, 0.0));
  const double scale = testing::largest_norm(simulation.stiffness_product(stretch));
  ASSERT_GT(scale, 0.0);
  EXPECT_LT(testing::largest_norm(simulation.stiffness_product(translation)), 1e-9 * scale);
}

struct StiffRun {
  double largest_energy = 0.0;
  double initial_energy = 0.0;
  double largest_momentum_error = 0.0;
  double momentum_scale = 0.0;
  double largest_volume_error = 0.0;
  bool finite = true;
};

TEST(ImplicitIntegrator, StiffBlockIsStableAtTheThesisStep) {
  const ParticleSystem particles = block(5, stiff_material(), 6);
  Simulation simulation(particles, settings_for(Integrator::Implicit));
  simulation.set_velocities(initial_velocities(particles, 1.0));
  const double rest_volume = simulation.total_volume();
  const Eigen::Vector3d momentum = simulation.linear_momentum();
  StiffRun run;
  run.initial_energy = simulation.kinetic_energy() + simulation.potential_energy();
  double mass = 0.0;
  for (double m : simulation.particles().masses) mass += m;
  run.momentum_scale = mass * testing::largest_norm(simulation.particles().velocities);
  for (int step = 0; step < 300; ++step) {
    simulation.step(0.01);
    const double energy = simulation.kinetic_energy() + simulation.potential_energy();
    run.finite = run.finite && std::isfinite(energy);
    run.largest_energy = std::max(run.largest_energy, energy);
    run.largest_momentum_error =
        std::max(run.largest_momentum_error, (simulation.linear_momentum() - momentum).norm());
    run.largest_volume_error =
        std::max(run.largest_volume_error, std::abs(simulation.total_volume() / rest_volume - 1.0));
  }
  const Simulation::ImplicitStatistics statistics = simulation.implicit_statistics();
  std::printf("stiff block, 300 steps of 0.01: energy %.6g -> max %.6g, "
              "momentum error %.3g of %.3g, volume error %.3g, Newton iterations %zu\n",
              run.initial_energy, run.largest_energy, run.largest_momentum_error, run.momentum_scale,
              run.largest_volume_error, statistics.newton_iterations);
  ASSERT_TRUE(run.finite);
  for (const auto& x : simulation.particles().positions) ASSERT_TRUE(x.allFinite());
  // Backward Euler only dissipates: the energy never exceeds the initial one (plus round-off).
  EXPECT_LE(run.largest_energy, run.initial_energy * (1.0 + 1e-9));
  // Internal forces and K have the translations in their null space: momentum is exact.
  EXPECT_LT(run.largest_momentum_error, 1e-10 * run.momentum_scale);
  // Nearly incompressible: the volume energy 1/2 K_b (dV / V)^2 V (bulk modulus
  // K_b = lambda + 2 mu / 3 + k_v) cannot exceed the initial energy, which bounds dV / V.
  const Material material = stiff_material();
  const double bulk = lame_lambda(material) + 2.0 / 3.0 * lame_mu(material) + material.volume_constant;
  const double bound = std::sqrt(2.0 * run.initial_energy / (bulk * rest_volume));
  std::printf("volume bound from the energy: %.3g\n", bound);
  for (const auto& [name, seconds] : simulation.stage_seconds()) std::printf("  %s %.3f s\n", name.c_str(), seconds);
  EXPECT_LT(run.largest_volume_error, bound);
}

TEST(ImplicitIntegrator, StiffBlockDivergesExplicitlyAtTheThesisStep) {
  const ParticleSystem particles = block(5, stiff_material(), 6);
  Simulation simulation(particles, settings_for(Integrator::Explicit));
  simulation.set_velocities(initial_velocities(particles, 1.0));
  const double stable = simulation.stable_time_step();
  std::printf("explicit stable time step of the stiff block: %.3g (dt = 0.01 is %.0f times more)\n", stable,
              0.01 / stable);
  EXPECT_LT(stable, 0.01 / 10.0);
  bool failed = false;
  std::string message;
  for (int step = 0; step < 300 && !failed; ++step) {
    try {
      simulation.step(0.01);
    } catch (const fabcore::NumericalError& error) {
      failed = true;
      message = error.what();
    }
  }
  EXPECT_TRUE(failed);
  EXPECT_NE(message.find("at step"), std::string::npos) << message;
}

TEST(ImplicitIntegrator, StableTimeStepIgnoresTheSolid) {
  const ParticleSystem particles = block(4, stiff_material(), 7);
  Simulation implicit(particles, settings_for(Integrator::Implicit));
  EXPECT_TRUE(std::isinf(implicit.stable_time_step()));  // at rest, no explicit term
  const Vectors velocities(particles.size(), Eigen::Vector3d(2.0, 0.0, 0.0));
  implicit.set_velocities(velocities);
  double smallest_support = implicit.support_radii().front();
  for (double h : implicit.support_radii()) smallest_support = std::min(smallest_support, h);
  // Only the motion limit 0.25 hs / |v| remains.
  EXPECT_NEAR(implicit.stable_time_step(), 0.25 * 0.5 * smallest_support / 2.0, 1e-14);
  Simulation explicit_run(particles, settings_for(Integrator::Explicit));
  explicit_run.set_velocities(velocities);
  EXPECT_LT(explicit_run.stable_time_step(), 0.01 * implicit.stable_time_step());

  // The explicit pair springs remain: unit particle masses and volumes, Lennard-Jones with
  // epsilon 0.05 and sigma 1 (curvature 36 2^(2/3) 0.05 = 2.857 per volume squared at its
  // steepest): 0.5 / sqrt(2 k / m).
  EngineSettings settings = settings_for(Integrator::Implicit);
  settings.interactions.lennard_jones = LennardJones{0.05, 1.0, 2.5};
  Simulation springs(particles, settings);
  EXPECT_NEAR(springs.stable_time_step(), 0.5 / std::sqrt(2.0 * 36.0 * std::pow(2.0, 2.0 / 3.0) * 0.05), 1e-12);
}

// A soft block compressed by 3 % along x relaxing for one time unit, against symplectic
// Euler at dt = 5e-4. Backward Euler's error is first order: a mode of frequency w decays
// by exp(-t w^2 dt / 2) (about 2 % at t = 1 for the block's lowest mode, w ~ 3, with
// dt = 0.005; more for the higher modes the compression excites), so the difference stays
// below a tenth of the initial displacement and halves with dt once w dt < 1 for the modes
// that carry it (at dt = 0.01 the stiff particle-scale modes of the hourglass penalty are
// not yet there).
TEST(ImplicitIntegrator, AgreesWithExplicitOnASoftBlock) {
  const ParticleSystem particles = block(5, Material{}, 8);
  Vectors compressed = particles.rest_positions;
  for (auto& x : compressed) x.x() = 2.0 + 0.97 * (x.x() - 2.0);
  double amplitude = 0.0;
  for (std::size_t i = 0; i < compressed.size(); ++i) {
    amplitude = std::max(amplitude, (compressed[i] - particles.rest_positions[i]).norm());
  }
  Simulation reference(particles, settings_for(Integrator::Explicit));
  reference.set_positions(compressed);
  reference.advance(1.0, 5e-4);
  double motion = 0.0;
  for (std::size_t i = 0; i < compressed.size(); ++i) {
    motion = std::max(motion, (reference.particles().positions[i] - compressed[i]).norm());
  }
  double errors[2] = {0.0, 0.0};
  const double steps[2] = {0.005, 0.0025};
  for (int k = 0; k < 2; ++k) {
    Simulation implicit(particles, settings_for(Integrator::Implicit));
    implicit.set_positions(compressed);
    const int count = static_cast<int>(std::lround(1.0 / steps[k]));
    for (int step = 0; step < count; ++step) implicit.step(steps[k]);
    errors[k] = largest_difference(implicit.particles().positions, reference.particles().positions);
  }
  std::printf("soft block: initial displacement %.4g, motion %.4g, implicit - explicit %.4g (dt 0.005), "
              "%.4g (dt 0.0025)\n",
              amplitude, motion, errors[0], errors[1]);
  ASSERT_GT(motion, 0.3 * amplitude);  // the block did move: the comparison means something
  EXPECT_LT(errors[0], 0.1 * amplitude);
  EXPECT_GT(errors[1] / errors[0], 0.35);  // first order: the error halves with dt
  EXPECT_LT(errors[1] / errors[0], 0.65);
}

TEST(ImplicitIntegrator, AnalysesOnceAndRefactorises) {
  const ParticleSystem particles = block(4, stiff_material(), 9);
  EngineSettings settings = settings_for(Integrator::Implicit);
  Simulation simulation(particles, settings);
  simulation.set_velocities(initial_velocities(particles, 1.0));
  for (int step = 0; step < 5; ++step) simulation.step(0.01);
  const Simulation::ImplicitStatistics statistics = simulation.implicit_statistics();
  EXPECT_EQ(statistics.analyses, 1u);
  EXPECT_EQ(statistics.newton_iterations, 5u);
  EXPECT_EQ(statistics.factorisations, 5u);
  EXPECT_EQ(statistics.refactorisations, 4u);
  // More Newton iterations refactorise the same pattern.
  settings.newton_iterations = 4;
  Simulation newton(particles, settings);
  newton.set_velocities(initial_velocities(particles, 1.0));
  for (int step = 0; step < 5; ++step) newton.step(0.01);
  const Simulation::ImplicitStatistics more = newton.implicit_statistics();
  EXPECT_EQ(more.analyses, 1u);
  EXPECT_GT(more.newton_iterations, 5u);
  EXPECT_EQ(more.factorisations, more.newton_iterations);
  EXPECT_EQ(more.refactorisations, more.factorisations - 1);
  EXPECT_EQ(Simulation(particles, settings_for(Integrator::Explicit)).implicit_statistics().factorisations, 0u);
}

TEST(ImplicitIntegrator, ResultsDoNotDependOnThreads) {
  const ParticleSystem particles = block(5, stiff_material(), 10);
  Vectors final_positions[2];
  for (int k = 0; k < 2; ++k) {
    EngineSettings settings = settings_for(Integrator::Implicit);
    settings.threads = k + 1;
    settings.newton_iterations = 2;
    settings.hourglass_control = 0.1;
    Simulation simulation(particles, settings);
    simulation.set_velocities(initial_velocities(particles, 1.0));
    for (int step = 0; step < 5; ++step) simulation.step(0.01);
    final_positions[k] = simulation.particles().positions;
  }
  for (std::size_t i = 0; i < final_positions[0].size(); ++i) {
    ASSERT_EQ(final_positions[0][i], final_positions[1][i]) << "particle " << i;
  }
}

TEST(ImplicitIntegrator, FailedStepKeepsTheStartingState) {
  const ParticleSystem particles = block(4, stiff_material(), 11);
  Simulation simulation(particles, settings_for(Integrator::Implicit));
  Vectors velocities = initial_velocities(particles, 1.0);
  simulation.set_velocities(velocities);
  simulation.step(0.01);
  const Vectors positions = simulation.particles().positions;
  velocities = simulation.particles().velocities;
  velocities[7].y() = std::nan("");
  simulation.set_velocities(velocities);
  try {
    simulation.step(0.01);
    FAIL() << "a NaN velocity must fail the step";
  } catch (const fabcore::NumericalError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("velocity of particle 7"), std::string::npos) << message;
    EXPECT_NE(message.find("at step 1"), std::string::npos) << message;
  }
  EXPECT_EQ(simulation.steps(), 1u);
  for (std::size_t i = 0; i < positions.size(); ++i) ASSERT_EQ(simulation.particles().positions[i], positions[i]);
}

// Gravity, medium resistance and damping act on the centre of mass exactly as in the
// explicit scheme: per step v <- keep (v + dt g) / (1 + dt r / m) for a rigid translation.
TEST(ImplicitIntegrator, GravityResistanceAndDampingMatchTheExplicitScheme) {
  const ParticleSystem particles = block(4, Material{}, 13);  // unit masses
  EngineSettings settings = settings_for(Integrator::Implicit);
  settings.gravity = Eigen::Vector3d(0.0, 0.0, -2.0);
  settings.medium.resistance = 0.5;
  settings.medium.damping = 0.02;
  Simulation simulation(particles, settings);
  const double dt = 0.01;
  const double keep = std::pow(1.0 - 0.02, dt / 0.01);
  double velocity = 0.0;
  for (int step = 0; step < 50; ++step) {
    simulation.step(dt);
    velocity = keep * (velocity + dt * -2.0) / (1.0 + dt * 0.5);
  }
  const Eigen::Vector3d momentum = simulation.linear_momentum();
  const double mass = static_cast<double>(particles.size());
  std::printf("falling block: momentum z %.15g, expected %.15g\n", momentum.z(), mass * velocity);
  EXPECT_NEAR(momentum.z(), mass * velocity, 1e-10 * mass * std::abs(velocity));
  EXPECT_LT(std::hypot(momentum.x(), momentum.y()), 1e-10 * mass * std::abs(velocity));
  EXPECT_LT(testing::largest_norm(simulation.conservative_forces()), 1e-8);  // it fell without deforming
}

// Two stiff spheroids (outer lattice layers about one spacing apart) pulled together with
// Lennard-Jones, attraction and adhesion (the explicit terms of a fusion scene): stable at
// dt = 0.01, and every term conserves momentum.
TEST(ImplicitIntegrator, StiffSpheroidsFuseStablyWithExplicitInteractions) {
  ParticleSystem particles;
  const double spacing = 0.35;
  for (int side = 0; side < 2; ++side) {
    const Vectors points =
        testing::jittered_sphere(Eigen::Vector3d(side == 0 ? -0.88 : 0.88, 0.0, 0.0), 1.0, spacing, 20 + side);
    particles.add_spheroid(points, stiff_material(), testing::sphere_volume(1.0));
  }
  EngineSettings settings = settings_for(Integrator::Implicit);
  settings.interactions.contact = default_contact();
  settings.interactions.lennard_jones = default_lennard_jones(1.0);
  settings.interactions.attraction = Attraction{0.3, 0.7};
  settings.interactions.adhesion = default_adhesion();
  Simulation simulation(particles, settings);
  ASSERT_GE(simulation.stable_time_step(), 0.01);
  double mass = 0.0;
  for (std::size_t i = 0; i < particles.size(); ++i) mass += particles.masses[i];
  const double gap_before = testing::centre_distance(simulation.particles());
  double largest_momentum = 0.0;
  double fastest = 0.0;
  for (int step = 0; step < 100; ++step) {
    simulation.step(0.01);
    largest_momentum = std::max(largest_momentum, simulation.linear_momentum().norm());
    fastest = std::max(fastest, testing::largest_norm(simulation.particles().velocities));
  }
  const double gap_after = testing::centre_distance(simulation.particles());
  std::printf("stiff spheroids: centre distance %.6g -> %.6g, largest |momentum| %.3g (mass %.3g, fastest %.3g), "
              "%zu adhesion links\n",
              gap_before, gap_after, largest_momentum, mass, fastest, simulation.adhesion_links());
  for (const auto& x : simulation.particles().positions) ASSERT_TRUE(x.allFinite());
  EXPECT_LT(gap_after, gap_before);  // the attraction pulls them together
  EXPECT_LT(largest_momentum, 1e-10 * mass * fastest);
  EXPECT_GT(simulation.adhesion_links(), 0u);
}

TEST(ImplicitIntegrator, RejectsBadNewtonIterations) {
  EngineSettings settings = settings_for(Integrator::Implicit);
  settings.newton_iterations = 0;
  EXPECT_THROW(Simulation(block(4, Material{}, 12), settings), fabcore::InputError);
}

}  // namespace
}  // namespace biofab
