// coalescence: two equal drops of radius a = 1, cut from a face-centred cubic lattice of n
// cubes across the diameter, touching at the start, in the fluid model with surface
// tension (Akinci et al. 2013, sigma = 0.75) and a stiff equation of state (k = 100, rho0
// the drops' mean initial density within a / 2 of their centres, so that they start at
// rest), viscosity 0.3, damping 0.01, no attraction, for 10 time units. Surface tension
// merges the drops and rounds the merged one. Measured: the radius of the merged drop's
// shape, sqrt(5/3 (<|x - c|^2> + s^2 / 4)) (the radius of a uniform sphere with the same
// second moment averaged over the last 2 time units, each particle a cube of the spacing s),
// against 2^(1/3) a_N, a_N the radius of the sphere of the N lattice cells of one drop
// (a_N -> a with n), and its roundness, the ratio of the smallest to the largest principal
// value of that moment (1 for a sphere). Printed besides: the distance of the two drops'
// centres, the merged volume sum m_i / rho_i and the centre's density over rho0 (the
// Laplace pressure 2 sigma / R over k compresses it).

#include "verify/verify_internal.h"

#include "fabcore/constants.h"
#include "fabcore/stage_timer.h"
#include "output/text_format.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

namespace biofab::detail {

namespace {

using fabcore::Clock;
using fabcore::pi;
using fabcore::seconds_since;

constexpr double coalescence_duration = 10.0;
constexpr double coalescence_stiffness = 100.0;
constexpr double coalescence_viscosity = 0.3;
constexpr double coalescence_surface_tension = 0.75;
constexpr double coalescence_damping = 0.01;
constexpr double coalescence_averaged = 2.0;  // the last time units, over which the shape is averaged

VerifyLevel coalescence_level(int level, int threads) {
  static const int cubes[] = {4, 5, 6, 7, 8};
  const double radius = 1.0;
  const double cell = 2.0 * radius / cubes[level];
  const double spacing = cell / std::cbrt(4.0);
  const Clock::time_point start = Clock::now();
  Lattice lattice;
  lattice.kind = LatticeKind::FaceCentredCubic;
  lattice.cell = cell;
  lattice.offset = Eigen::Vector3d::Constant(0.25);
  const Vectors drop[2] = {lattice_ball(lattice, Eigen::Vector3d(-radius, 0.0, 0.0), radius),
                           lattice_ball(lattice, Eigen::Vector3d(radius, 0.0, 0.0), radius)};
  const double drop_volume = static_cast<double>(drop[0].size()) * spacing * spacing * spacing;
  Material material = fluid_material(coalescence_stiffness, 1.0, coalescence_viscosity);
  material.surface_tension = coalescence_surface_tension;
  EngineSettings settings = fluid_settings(threads, coalescence_damping);
  auto build = [&](const Material& fluid) {
    ParticleSystem particles;
    for (const Vectors& points : drop) particles.add_spheroid(points, fluid, drop_volume);
    return particles;
  };
  // rho0: the mean density of the particles within a / 2 of either centre at the start.
  {
    const Simulation probe(build(material), settings);
    const std::vector<double> densities = probe.particle_densities();
    double sum = 0.0;
    std::size_t inner = 0;
    for (std::size_t i = 0; i < densities.size(); ++i) {
      const Eigen::Vector3d& x = probe.particles().positions[i];
      if ((x - Eigen::Vector3d(x.x() < 0.0 ? -radius : radius, 0.0, 0.0)).norm() >= 0.5 * radius) continue;
      sum += densities[i];
      ++inner;
    }
    material.rest_density = sum / static_cast<double>(inner);
  }
  Simulation simulation(build(material), settings);
  const double dt = simulation.stable_time_step();
  const auto steps = static_cast<std::size_t>(std::ceil(coalescence_duration / dt));
  const ParticleSystem& state = simulation.particles();
  const double mass = std::accumulate(state.masses.begin(), state.masses.end(), 0.0);
  auto centre_of_mass = [&]() {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < state.size(); ++i) sum += state.masses[i] * state.positions[i];
    return Eigen::Vector3d(sum / mass);
  };
  // The mass-weighted second moment about the centre of mass of the current state.
  auto moment_now = [&]() {
    const Eigen::Vector3d centre = centre_of_mass();
    Eigen::Matrix3d moment = Eigen::Matrix3d::Zero();
    for (std::size_t i = 0; i < state.size(); ++i) {
      const Eigen::Vector3d offset = state.positions[i] - centre;
      moment += state.masses[i] / mass * offset * offset.transpose();
    }
    return moment;
  };
  // The merged drop still rings with its surface modes: its shape is the second moment
  // averaged over the last time units.
  const auto averaged_from = static_cast<std::size_t>((coalescence_duration - coalescence_averaged) / dt);
  const auto sample_every = std::max<std::size_t>(1, static_cast<std::size_t>(std::round(0.1 / dt)));
  Eigen::Matrix3d second_moment = Eigen::Matrix3d::Zero();
  std::size_t samples = 0;
  for (std::size_t step = 1; step <= steps; ++step) {
    simulation.step(dt);
    if (step < averaged_from || (step - averaged_from) % sample_every != 0) continue;
    second_moment += moment_now();
    ++samples;
  }
  second_moment /= static_cast<double>(std::max<std::size_t>(samples, 1));
  const Eigen::Vector3d centre = centre_of_mass();
  Eigen::Vector3d first = Eigen::Vector3d::Zero(), second = first;
  double first_mass = 0.0, second_mass = 0.0;
  for (std::size_t i = 0; i < state.size(); ++i) {
    (state.spheroid[i] == 0 ? first : second) += state.masses[i] * state.positions[i];
    (state.spheroid[i] == 0 ? first_mass : second_mass) += state.masses[i];
  }
  const Eigen::Vector3d moments = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(second_moment).eigenvalues();
  // Each particle stands for a cube of the spacing, whose own second moment s^2 / 4 the
  // point cloud lacks: with it a sampled uniform sphere gives its radius.
  const double shape_radius = std::sqrt(5.0 / 3.0 * (second_moment.trace() + 0.25 * spacing * spacing));
  const double reference = std::cbrt(2.0 * 3.0 * drop_volume / (4.0 * pi));
  const std::vector<double> densities = simulation.particle_densities();
  double centre_density = 0.0;
  std::size_t inner = 0;
  for (std::size_t i = 0; i < state.size(); ++i) {
    if ((state.positions[i] - centre).norm() >= 0.5 * reference) continue;
    centre_density += densities[i];
    ++inner;
  }
  centre_density /= static_cast<double>(std::max<std::size_t>(inner, 1)) * material.rest_density;
  VerifyLevel result = level_result(level, state.size(), spacing, dt, steps, seconds_since(start), reference,
                                    shape_radius);
  result.second_error = 1.0 - moments(0) / moments(2);
  result.details = "moment ratio " + format("%.3f", moments(0) / moments(2)) + ", centre distance " +
                   format("%.4f", (first / first_mass - second / second_mass).norm()) + ", volume " +
                   format("%.4f", simulation.total_volume()) + " (2 N s^3 = " + format("%.4f", 2.0 * drop_volume) +
                   "), centre density / rho0 " + format("%.4f", centre_density) + ", rho0 " +
                   format("%.4f", material.rest_density);
  return result;
}

}  // namespace

Problem coalescence_problem() {
  Problem problem;
  problem.name = "coalescence";
  problem.help = {"two touching fluid drops merged by surface tension: radius of the",
                  "merged drop's second moment against 2^(1/3) a, and its roundness"};
  problem.quantity = "radius of the merged drop's shape (its second moment)";
  problem.findings = {
      "fluid model, k = 100, rho0 the drops' initial interior density, viscosity 0.3, surface tension 0.75 (Akinci "
      "et al. 2013), E = 1e-4, k_v = 0, damping 0.01, no attraction, 10 time units; the drops start touching",
      "without surface tension the thesis' fluid keeps any shape its particles settle in; the thesis attraction (a "
      "uniform pull of each drop toward the other's centre) flattens the merged drop into a disc across the line of "
      "centres"};
  problem.target = Target{
      "radius within 3 % and round, moment ratio at least 0.9",
      [](const VerifyLevel& finest) {
        return "error " + percent(finest.error) + ", moment ratio " + format("%.3f", 1.0 - finest.second_error);
      },
      [](const VerifyLevel& finest) { return finest.error < 0.03 && 1.0 - finest.second_error >= 0.9; }};
  problem.run_level = coalescence_level;
  return problem;
}

}  // namespace biofab::detail
