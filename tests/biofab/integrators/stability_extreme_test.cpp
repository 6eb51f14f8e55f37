// Stability of the SPH engine on stiff and extreme cases (nearly incompressible and very
// soft or stiff materials, coincident particles, tiny and large spheroids, far-apart and
// packed spheroids, huge time steps): each run either stays finite with bounded energy and
// conserved momentum, or stops with a NumericalError naming the quantity, the particle and
// the step while the state before the failed step stays finite.
#include "biofab/scene.h"
#include "biofab/simulation.h"
#include "biofab_test_support.h"

#include "fabcore/error.h"

#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace biofab {
namespace {

using testing::jittered_sphere;
using testing::sphere_volume;

void randomise_velocities(ParticleSystem& particles, double speed, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> value(-speed, speed);
  for (auto& v : particles.velocities) v = Eigen::Vector3d(value(random), value(random), value(random));
}

ParticleSystem one_sphere(const Material& material, double radius, unsigned seed,
                          const Eigen::Vector3d& centre = Eigen::Vector3d::Zero()) {
  ParticleSystem particles;
  particles.add_spheroid(jittered_sphere(centre, radius, 1.0, seed), material, sphere_volume(radius));
  return particles;
}

// Every position, velocity and density is finite.
::testing::AssertionResult state_is_finite(const Simulation& simulation) {
  const ParticleSystem& p = simulation.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.positions[i].allFinite()) return ::testing::AssertionFailure() << "position " << i << " not finite";
    if (!p.velocities[i].allFinite()) return ::testing::AssertionFailure() << "velocity " << i << " not finite";
  }
  const std::vector<double> densities = simulation.particle_densities();
  for (std::size_t i = 0; i < densities.size(); ++i) {
    if (!std::isfinite(densities[i])) return ::testing::AssertionFailure() << "density " << i << " not finite";
  }
  return ::testing::AssertionSuccess();
}

double momentum_scale(const Simulation& simulation) {
  const ParticleSystem& p = simulation.particles();
  double scale = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) scale += p.masses[i] * p.velocities[i].norm();
  return scale;
}

// Whether `message` reads "<quantity> of particle <i> is <value> at step <n>...", the
// quantity one of position, velocity, force, density or pressure.
bool well_formed_failure(const std::string& message) {
  std::size_t at = std::string::npos;
  for (const char* quantity : {"position", "velocity", "force", "density", "pressure"}) {
    const std::string start = std::string(quantity) + " of particle ";
    if (message.compare(0, start.size(), start) == 0) at = start.size();
  }
  if (at == std::string::npos) return false;
  auto digits = [&](std::size_t& position) {
    const std::size_t first = position;
    while (position < message.size() && std::isdigit(static_cast<unsigned char>(message[position]))) ++position;
    return position > first;
  };
  auto literal = [&](std::size_t& position, const std::string& text) {
    if (message.compare(position, text.size(), text) != 0) return false;
    position += text.size();
    return true;
  };
  if (!digits(at) || !literal(at, " is ")) return false;
  const std::size_t value_end = message.find(' ', at);
  if (value_end == std::string::npos || value_end == at) return false;
  at = value_end;
  return literal(at, " at step ") && digits(at);
}

// Runs `steps` steps of dt; returns true when it ran through, false when it stopped with a
// well-formed NumericalError and a finite state.
bool runs_or_fails_cleanly(Simulation& simulation, int steps, double dt) {
  try {
    for (int k = 0; k < steps; ++k) simulation.step(dt);
  } catch (const fabcore::NumericalError& error) {
    std::printf("  stopped: %s\n", error.what());
    EXPECT_TRUE(well_formed_failure(error.what())) << error.what();
    EXPECT_TRUE(state_is_finite(simulation));
    EXPECT_TRUE(std::isfinite(simulation.kinetic_energy()));
    EXPECT_TRUE(std::isfinite(simulation.potential_energy()));
    return false;
  }
  EXPECT_TRUE(state_is_finite(simulation));
  return true;
}

Material with_poisson(double nu) {
  Material material;
  material.poisson_ratio = nu;
  return material;
}

// Nearly incompressible solids are stable with the estimated stable step (sub-stepping as
// "dt": "auto" does): energy stays within 10 % and momentum is conserved.
TEST(StabilityPoisson, NearlyIncompressibleIsStableWithAutoStep) {
  for (double nu : {0.49, 0.499, 0.4999}) {
    ParticleSystem particles = one_sphere(with_poisson(nu), 2.5, 11);
    randomise_velocities(particles, 0.01, 11);
    EngineSettings settings;
    settings.medium.damping = 0.0;
    Simulation simulation(particles, settings);
    const double energy = simulation.kinetic_energy() + simulation.potential_energy();
    const Eigen::Vector3d momentum = simulation.linear_momentum();
    const double scale = momentum_scale(simulation);
    const std::size_t taken = simulation.advance(0.3, 0.01);
    const double final_energy = simulation.kinetic_energy() + simulation.potential_energy();
    std::printf("nu %.4f: %zu sub-steps (dt %.3g), energy %.6g -> %.6g\n", nu, taken, simulation.stable_time_step(),
                energy, final_energy);
    EXPECT_TRUE(state_is_finite(simulation));
    EXPECT_LT(final_energy, 1.1 * energy) << nu;
    EXPECT_LT((simulation.linear_momentum() - momentum).norm(), 1e-12 * scale) << nu;
  }
}

// At a fixed step far above the stable limit the run is either still finite or stops with a
// clean NumericalError; never silently non-finite.
TEST(StabilityPoisson, FixedStepFarAboveTheLimitFailsCleanly) {
  int failures = 0;
  for (double nu : {0.49, 0.499, 0.4999}) {
    ParticleSystem particles = one_sphere(with_poisson(nu), 2.5, 12);
    randomise_velocities(particles, 0.01, 12);
    EngineSettings settings;
    settings.medium.damping = 0.0;
    Simulation simulation(particles, settings);
    const double energy = simulation.kinetic_energy() + simulation.potential_energy();
    const double dt = 30.0 * simulation.stable_time_step();
    if (!runs_or_fails_cleanly(simulation, 3000, dt)) {
      ++failures;
    } else {  // ran through: then it must not have gained energy either
      EXPECT_LT(simulation.kinetic_energy() + simulation.potential_energy(), 1.1 * energy) << nu;
    }
  }
  std::printf("fixed dt 30 x stable: %d of 3 runs stopped with a NumericalError\n", failures);
}

// Very soft and very stiff materials (thesis units) are stable with the estimated step.
TEST(StabilityYoungModulus, SoftAndStiffAreStableWithAutoStep) {
  for (double modulus : {1e-3, 1.0, 1e4}) {
    Material material;
    material.young_modulus = modulus;
    ParticleSystem particles = one_sphere(material, 2.5, 13);
    randomise_velocities(particles, 0.01, 13);
    EngineSettings settings;
    settings.medium.damping = 0.0;
    Simulation simulation(particles, settings);
    const double energy = simulation.kinetic_energy() + simulation.potential_energy();
    const Eigen::Vector3d momentum = simulation.linear_momentum();
    const double scale = momentum_scale(simulation);
    const std::size_t taken = simulation.advance(0.2, 0.01);
    const double final_energy = simulation.kinetic_energy() + simulation.potential_energy();
    std::printf("E %.0e: %zu sub-steps, energy %.6g -> %.6g\n", modulus, taken, energy, final_energy);
    EXPECT_TRUE(state_is_finite(simulation));
    EXPECT_LT(final_energy, 1.1 * energy) << modulus;
    EXPECT_LT((simulation.linear_momentum() - momentum).norm(), 1e-12 * scale) << modulus;
  }
}

// Two particles of one spheroid at exactly the same position: the MLS moment matrix and the
// kernels see a zero offset; nothing divides by it.
TEST(StabilityCoincident, TwoParticlesAtOnePointInOneSpheroid) {
  for (Model model : {Model::Solid, Model::Fluid}) {
    std::vector<Eigen::Vector3d> points = jittered_sphere(Eigen::Vector3d::Zero(), 2.5, 1.0, 14);
    const std::size_t copied = 7;
    points.push_back(points[copied]);
    ParticleSystem particles;
    particles.add_spheroid(points, Material{}, sphere_volume(2.5));
    randomise_velocities(particles, 0.01, 14);
    EngineSettings settings;
    settings.model = model;
    settings.medium.damping = 0.0;
    Simulation simulation(particles, settings);
    EXPECT_TRUE(state_is_finite(simulation));
    const double energy = simulation.kinetic_energy() + simulation.potential_energy();
    const Eigen::Vector3d momentum = simulation.linear_momentum();
    const double scale = momentum_scale(simulation);
    simulation.advance(0.2, 0.01);
    EXPECT_TRUE(state_is_finite(simulation));
    EXPECT_LT((simulation.linear_momentum() - momentum).norm(), 1e-12 * scale);
    if (model == Model::Solid) {
      EXPECT_LT(simulation.kinetic_energy() + simulation.potential_energy(), 1.1 * energy);
    }
  }
}

// A particle of one spheroid exactly on a particle of another, with Lennard-Jones,
// adhesion and collisions on (all of which divide by the pair distance).
TEST(StabilityCoincident, TwoParticlesAtOnePointInTwoSpheroids) {
  for (Model model : {Model::Solid, Model::Fluid}) {
    const std::vector<Eigen::Vector3d> first = jittered_sphere(Eigen::Vector3d::Zero(), 2.5, 1.0, 15);
    std::vector<Eigen::Vector3d> second = jittered_sphere(Eigen::Vector3d(4.5, 0, 0), 2.5, 1.0, 16);
    std::size_t rightmost = 0, leftmost = 0;
    for (std::size_t i = 0; i < first.size(); ++i) rightmost = first[i].x() > first[rightmost].x() ? i : rightmost;
    for (std::size_t i = 0; i < second.size(); ++i) leftmost = second[i].x() < second[leftmost].x() ? i : leftmost;
    second[leftmost] = first[rightmost];
    ParticleSystem particles;
    particles.add_spheroid(first, Material{}, sphere_volume(2.5));
    particles.add_spheroid(second, Material{}, sphere_volume(2.5));
    randomise_velocities(particles, 0.01, 15);
    EngineSettings settings;
    settings.model = model;
    settings.medium.damping = 0.0;
    settings.interactions.lennard_jones = default_lennard_jones(1.0);
    settings.interactions.adhesion = default_adhesion();
    settings.interactions.elastic_collisions = default_elastic_collisions();
    settings.interactions.attraction = default_attraction(1.0);
    Simulation simulation(particles, settings);
    const Eigen::Vector3d momentum = simulation.linear_momentum();
    const double scale = momentum_scale(simulation);
    EXPECT_TRUE(std::isfinite(simulation.potential_energy()));
    for (const Eigen::Vector3d& force : simulation.conservative_forces()) EXPECT_TRUE(force.allFinite());
    simulation.advance(0.2, 0.01);
    EXPECT_TRUE(state_is_finite(simulation));
    EXPECT_TRUE(std::isfinite(simulation.potential_energy()));
    EXPECT_GT(simulation.adhesion_links(), 0u);
    EXPECT_LT((simulation.linear_momentum() - momentum).norm(), 1e-10 * std::max(scale, 1.0));
  }
}

// A spheroid of one particle has no neighbours to fix a support radius: it is refused with
// an InputError naming the spheroid and the number of particles needed.
TEST(StabilitySize, SpheroidOfOneParticleIsRefused) {
  ParticleSystem particles = one_sphere(Material{}, 2.5, 17);
  particles.add_spheroid({Eigen::Vector3d(10, 0, 0)}, Material{}, 0.5);
  for (int neighbours : {4, 15}) {
    EngineSettings settings;
    settings.neighbours = neighbours;
    try {
      Simulation simulation(particles, settings);
      ADD_FAILURE() << "a spheroid of one particle was accepted";
    } catch (const fabcore::InputError& error) {
      const std::string message = error.what();
      EXPECT_NE(message.find("spheroid 1"), std::string::npos) << message;
      EXPECT_NE(message.find("has 1 particle,"), std::string::npos) << message;
      EXPECT_NE(message.find("fewer than the " + std::to_string(neighbours) + " "), std::string::npos) << message;
    }
  }
  // Exactly `neighbours` particles is enough.
  ParticleSystem small;
  small.add_spheroid(testing::jittered_block(2, 2, 1, 1.0, 0.1, 17), Material{}, 4.0);
  EngineSettings settings;
  settings.neighbours = 4;
  Simulation simulation(small, settings);
  simulation.step(0.01);
  EXPECT_TRUE(state_is_finite(simulation));
}

// A large spheroid (200 000 particles) builds and steps; at rest it stays exactly at rest.
TEST(StabilitySize, LargeSpheroidBuildsAndSteps) {
  const double radius = 36.3;
  ParticleSystem particles = one_sphere(Material{}, radius, 18);
  ASSERT_GT(particles.size(), 200000u);
  const std::vector<Eigen::Vector3d> start = particles.positions;
  Simulation simulation(particles, EngineSettings{});
  for (int k = 0; k < 2; ++k) simulation.step(0.01);
  EXPECT_TRUE(state_is_finite(simulation));
  double moved = 0.0;
  for (std::size_t i = 0; i < start.size(); ++i) {
    moved = std::max(moved, (simulation.particles().positions[i] - start[i]).norm());
  }
  std::printf("large spheroid: %zu particles, largest displacement %.3g\n", start.size(), moved);
  EXPECT_LT(moved, 1e-12);
  // In motion (a uniform translation) it moves rigidly: every particle by dt v, less the
  // medium's default damping of 1 % per 0.01 time units.
  std::vector<Eigen::Vector3d> velocities(start.size(), Eigen::Vector3d(0.1, -0.2, 0.3));
  simulation.set_velocities(velocities);
  const std::vector<Eigen::Vector3d> before = simulation.particles().positions;
  simulation.step(0.01);
  double error = 0.0;
  for (std::size_t i = 0; i < start.size(); ++i) {
    error = std::max(error, (simulation.particles().positions[i] - before[i] - 0.01 * 0.99 * velocities[i]).norm());
  }
  EXPECT_LT(error, 1e-12);
}

EngineSettings every_interaction() {
  EngineSettings settings;
  settings.medium.damping = 0.0;
  settings.interactions.lennard_jones = default_lennard_jones(1.0);
  settings.interactions.attraction = default_attraction(1.0);
  settings.interactions.adhesion = default_adhesion();
  settings.interactions.elastic_collisions = default_elastic_collisions();
  return settings;
}

double largest_displacement(const Simulation& simulation, const std::vector<Eigen::Vector3d>& start) {
  double moved = 0.0;
  for (std::size_t i = 0; i < start.size(); ++i) {
    moved = std::max(moved, (simulation.particles().positions[i] - start[i]).norm());
  }
  return moved;
}

// Spheroids far beyond the attraction range and the Lennard-Jones cutoff do not move at all.
TEST(StabilityInteractions, FarApartSpheroidsDoNotMove) {
  for (Model model : {Model::Solid, Model::Fluid}) {
    ParticleSystem particles = one_sphere(Material{}, 2.5, 19);
    particles.add_spheroid(jittered_sphere(Eigen::Vector3d(50, 0, 0), 2.5, 1.0, 20), Material{}, sphere_volume(2.5));
    EngineSettings settings = every_interaction();
    settings.model = model;
    Simulation simulation(particles, settings);
    for (int k = 0; k < 200; ++k) simulation.step(0.01);
    // Neither model moves a particle: the solid is at rest, and the fluid's sampled density
    // is below its rest density everywhere, where the clamped equation of state exerts no
    // pressure (forces/fluid_pressure.cpp).
    EXPECT_LT(largest_displacement(simulation, particles.positions), 1e-12) << model_name(model);
    EXPECT_LT(simulation.linear_momentum().norm(), 1e-12) << model_name(model);
    EXPECT_EQ(simulation.adhesion_links(), 0u);
    EXPECT_TRUE(state_is_finite(simulation));
  }
}

// With zero attraction strength, separated spheroids within the attraction range stay put.
TEST(StabilityInteractions, ZeroAttractionMovesNothing) {
  ParticleSystem particles = one_sphere(Material{}, 2.5, 21);
  particles.add_spheroid(jittered_sphere(Eigen::Vector3d(6.5, 0, 0), 2.5, 1.0, 22), Material{}, sphere_volume(2.5));
  EngineSettings settings;
  settings.medium.damping = 0.0;
  settings.interactions.attraction = Attraction{0.0, 10.0};
  Simulation simulation(particles, settings);
  for (int k = 0; k < 200; ++k) simulation.step(0.01);
  EXPECT_LT(largest_displacement(simulation, particles.positions), 1e-12);
  EXPECT_LT(simulation.linear_momentum().norm(), 1e-12);
  // The same pair with a non-zero strength does approach (the test above can fail).
  settings.interactions.attraction = Attraction{0.1, 10.0};
  Simulation pulled(particles, settings);
  for (int k = 0; k < 200; ++k) pulled.step(0.01);
  EXPECT_GT(largest_displacement(pulled, particles.positions), 1e-3);
}

// Ten spheroids in a hexagonal layout (rows of 4, 3 and 3), every interaction on and no
// damping: finite and with conserved linear momentum.
TEST(StabilityInteractions, TenSpheroidsInAHexagonalLayout) {
  const double radius = 2.0, pitch = 4.5;
  ParticleSystem particles;
  unsigned seed = 30;
  const int rows[3] = {4, 3, 3};
  for (int row = 0; row < 3; ++row) {
    for (int column = 0; column < rows[row]; ++column) {
      const Eigen::Vector3d centre(pitch * (column + 0.5 * (row % 2)), pitch * std::sqrt(0.75) * row, 0.0);
      particles.add_spheroid(jittered_sphere(centre, radius, 1.0, seed++), Material{}, sphere_volume(radius));
    }
  }
  ASSERT_EQ(particles.num_spheroids(), 10u);
  randomise_velocities(particles, 0.01, 31);
  Simulation simulation(particles, every_interaction());
  const Eigen::Vector3d momentum = simulation.linear_momentum();
  const double scale = momentum_scale(simulation);
  const std::size_t taken = simulation.advance(1.0, 0.01);
  std::printf("ten spheroids (%zu particles): %zu steps, %zu adhesion links, momentum drift %.3g of %.3g\n",
              particles.size(), taken, simulation.adhesion_links(), (simulation.linear_momentum() - momentum).norm(),
              scale);
  EXPECT_TRUE(state_is_finite(simulation));
  EXPECT_LT((simulation.linear_momentum() - momentum).norm(), 1e-10 * scale);
}

// The packed layout with coincident contacts gives bit-identical results on 1 and 2 threads.
TEST(StabilityInteractions, PackedLayoutDoesNotDependOnTheThreadCount) {
  ParticleSystem particles;
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d centre(4.2 * (k % 2), 4.2 * (k / 2), 0.0);
    particles.add_spheroid(jittered_sphere(centre, 2.0, 1.0, 40 + k), Material{}, sphere_volume(2.0));
  }
  particles.positions[particles.size() - 1] = particles.positions[0];  // a coincident pair
  particles.rest_positions = particles.positions;
  randomise_velocities(particles, 0.05, 41);
  std::vector<std::vector<Eigen::Vector3d>> results;
  for (Model model : {Model::Solid, Model::Fluid}) {
    for (int threads = 1; threads <= 2; ++threads) {
      EngineSettings settings = every_interaction();
      settings.model = model;
      settings.threads = threads;
      Simulation simulation(particles, settings);
      const std::size_t taken = simulation.advance(0.2, 0.01);
      std::printf("packed layout, %s, %d thread(s): %zu steps\n", model == Model::Solid ? "solid" : "fluid", threads, taken);
      EXPECT_TRUE(state_is_finite(simulation));
      results.push_back(simulation.particles().positions);
      results.back().insert(results.back().end(), simulation.particles().velocities.begin(),
                            simulation.particles().velocities.end());
    }
  }
  for (std::size_t k = 0; k < results.size(); k += 2) {
    ASSERT_EQ(results[k].size(), results[k + 1].size());
    for (std::size_t i = 0; i < results[k].size(); ++i) EXPECT_EQ(results[k][i], results[k + 1][i]) << i;
  }
  EXPECT_NE(results[0], results[2]);  // the solid and fluid runs differ, so the comparison can fail
}

// A huge step (10 time units, a thousand thesis steps): at rest nothing happens; in motion
// the run stays finite or stops cleanly; sub-stepped it is stable.
TEST(StabilityTimeStep, HugeStep) {
  ParticleSystem particles = one_sphere(Material{}, 2.5, 23);
  {
    Simulation simulation(particles, EngineSettings{});
    for (int k = 0; k < 5; ++k) simulation.step(10.0);
    EXPECT_LT(largest_displacement(simulation, particles.positions), 1e-12);
  }
  randomise_velocities(particles, 0.01, 23);
  for (Model model : {Model::Solid, Model::Fluid}) {
    EngineSettings settings = every_interaction();
    settings.model = model;
    Simulation simulation(particles, settings);
    const bool ran = runs_or_fails_cleanly(simulation, 200, 10.0);
    std::printf("dt = 10 (%s): %s after %zu steps\n", model == Model::Solid ? "solid" : "fluid",
                ran ? "finite" : "NumericalError", simulation.steps());
  }
  EngineSettings settings;
  settings.medium.damping = 0.0;
  Simulation simulation(particles, settings);
  const double energy = simulation.kinetic_energy();
  simulation.advance(10.0, 10.0);
  EXPECT_TRUE(state_is_finite(simulation));
  EXPECT_LT(simulation.kinetic_energy() + simulation.potential_energy(), 1.1 * energy);
}

// 2 / omega_max of the discrete elastic operator, omega_max^2 the largest eigenvalue of
// M^-1 K, by power iteration on M^-1/2 K M^-1/2 (its Rayleigh quotient rises to the
// eigenvalue from below, converged in far fewer than the iterations run).
double explicit_limit_of_the_operator(const Simulation& simulation) {
  const ParticleSystem& p = simulation.particles();
  const std::size_t n = p.size();
  std::mt19937 random(5);
  std::normal_distribution<double> normal;
  std::vector<Eigen::Vector3d> v(n), scaled(n);
  for (auto& x : v) x = Eigen::Vector3d(normal(random), normal(random), normal(random));
  double largest = 0.0;
  for (int iteration = 0; iteration < 80; ++iteration) {
    double norm = 0.0;
    for (const auto& x : v) norm += x.squaredNorm();
    norm = std::sqrt(norm);
    for (std::size_t i = 0; i < n; ++i) scaled[i] = v[i] / (norm * std::sqrt(p.masses[i]));
    const std::vector<Eigen::Vector3d> product = simulation.stiffness_product(scaled);
    largest = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      v[i] = product[i] / std::sqrt(p.masses[i]);
      largest += v[i].dot(scaled[i]) * std::sqrt(p.masses[i]);
    }
  }
  return largest > 0.0 ? 2.0 / std::sqrt(largest) : 0.0;
}

// The explicit step estimate lies below the limit of the discrete elastic operator itself
// (symplectic Euler is stable for dt < 2 / omega_max). On the scene sampling with the
// thesis' 15 neighbours the quadratic MLS gradient of one-sided surface neighbourhoods used
// to amplify particle-scale modes: at 2 x 1 000 particles 2 / omega_max was 0.0048 against an
// estimate of 0.0115, and a run at that step diverged. Also the shipped fusion_pair.json at
// its own resolution and defaults (2 x 250 particles, 30 neighbours).
TEST(StabilityTimeStep, EstimateIsWithinTheLimitOfTheDiscreteElasticOperator) {
  const Scene fifteen = parse_scene(R"({"model": "solid", "neighbours": 15,
      "material": {"young_modulus": 1, "poisson_ratio": 0.45, "volume_constant": 1.4},
      "spheroids": [{"center": [-1, 0, 0], "radius": 1, "particles": 1000},
                    {"center": [1, 0, 0], "radius": 1, "particles": 1000}],
      "interactions": {"contact": false}})",
                                    "stability test scene");
  const Scene shipped = load_scene(testing::source_dir() + "/examples/scenes/fusion_pair.json");
  for (const Scene* scene : {&fifteen, &shipped}) {
    SCOPED_TRACE(scene->source);
    const Simulation simulation(build_particles(*scene), scene->engine);
    const double limit = explicit_limit_of_the_operator(simulation);
    std::printf("%s: stable_time_step %.5g, 2 / omega_max %.5g\n", scene->source.c_str(),
                simulation.stable_time_step(), limit);
    EXPECT_LT(simulation.stable_time_step(), limit);
  }
}

// The checks name the quantity, the particle and the step, and leave the state finite.
TEST(StabilityChecks, NonFiniteValuesAreReportedWithParticleAndStep) {
  EXPECT_TRUE(well_formed_failure("force of particle 3 is -nan at step 12 (time 0.1)"));
  EXPECT_FALSE(well_formed_failure("force of particle 3 at step 12 (time 0.1) is not finite"));
  EXPECT_FALSE(well_formed_failure("mass of particle 3 is nan at step 12"));
  ParticleSystem particles = one_sphere(Material{}, 2.5, 24);
  const std::size_t bad = 9;
  for (double value : {std::nan(""), std::numeric_limits<double>::infinity()}) {
    Simulation simulation(particles, EngineSettings{});
    simulation.step(0.01);
    std::vector<Eigen::Vector3d> velocities = simulation.particles().velocities;
    velocities[bad].y() = value;
    simulation.set_velocities(velocities);
    try {
      simulation.step(0.01);
      ADD_FAILURE() << "a non-finite velocity went unnoticed";
    } catch (const fabcore::NumericalError& error) {
      const std::string message = error.what();
      EXPECT_TRUE(well_formed_failure(message)) << message;
      EXPECT_EQ(message.rfind("velocity of particle " + std::to_string(bad) + " is ", 0), 0u) << message;
      EXPECT_NE(message.find(" at step 1"), std::string::npos) << message;
      EXPECT_NE(message.find(std::isnan(value) ? "nan" : "inf"), std::string::npos) << message;
    }
    // The positions are those before the failed step.
    for (const Eigen::Vector3d& x : simulation.particles().positions) EXPECT_TRUE(x.allFinite());
    EXPECT_EQ(simulation.steps(), 1u);
  }
  // A fluid whose pressure overflows (an absurd equation-of-state stiffness) is caught at the
  // pressure, before any force is applied.
  Material stiff;
  stiff.stiffness = 1e308;
  stiff.density = 10.0;
  stiff.rest_density = 1e-3;
  ParticleSystem stiff_particles = one_sphere(stiff, 2.5, 25);
  EngineSettings fluid;
  fluid.model = Model::Fluid;
  Simulation simulation(stiff_particles, fluid);
  try {
    simulation.step(0.01);
    ADD_FAILURE() << "an infinite pressure went unnoticed";
  } catch (const fabcore::NumericalError& error) {
    const std::string message = error.what();
    EXPECT_TRUE(well_formed_failure(message)) << message;
    EXPECT_EQ(message.rfind("pressure of particle ", 0), 0u) << message;
    EXPECT_NE(message.find(" is inf at step 0"), std::string::npos) << message;
  }
  EXPECT_EQ(simulation.steps(), 0u);
  EXPECT_LT(largest_displacement(simulation, stiff_particles.positions), 1e-300);
  for (const Eigen::Vector3d& x : simulation.particles().positions) EXPECT_TRUE(x.allFinite());
}

}  // namespace
}  // namespace biofab
