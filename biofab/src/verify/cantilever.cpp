// cantilever: a beam of n x n x 10 n particles on a regular lattice (spacing s = 1 / n,
// cross section 1 x 1, length L = 10) clamped by two layers of particles inside the wall
// (x < 0, every coordinate prescribed) and loaded by its own weight q = rho g A, solved
// for static equilibrium. Reference: Euler-Bernoulli w(x) = q x^2 (6 L^2 - 4 L x + x^2) /
// (24 E I), I = 1 / 12, at the last layer x = L - s / 2; measured: that layer's mean
// deflection. The gravity (2e-5, deflection about 1e-3 L) is applied as the body force of
// the static problem; the engine's gravity setting acts only in time stepping.

#include "verify/verify_internal.h"

#include "fabcore/stage_timer.h"
#include "output/text_format.h"

#include <cmath>
#include <string>
#include <vector>

namespace biofab::detail {

namespace {

using fabcore::Clock;
using fabcore::seconds_since;

constexpr double cantilever_young = 3.0;
constexpr double cantilever_poisson = 0.45;
constexpr double cantilever_gravity = 2e-5;
constexpr double cantilever_length = 10.0;

VerifyLevel cantilever_level(int level, int threads) {
  static const int across[] = {4, 6, 8, 10, 12};
  const int n = across[level];
  const double spacing = 1.0 / n;
  const int free_layers = 10 * n, clamped_layers = 2;
  // The cell-centred simple cubic lattice of the beam: layers x = (i + 1/2) s, centred across.
  Lattice lattice;
  lattice.cell = spacing;
  lattice.offset = Eigen::Vector3d(0.5, -0.5 * (n - 1), -0.5 * (n - 1));
  const Vectors points =
      lattice_points(lattice, Eigen::Vector3i(-clamped_layers, 0, 0), Eigen::Vector3i(free_layers - 1, n - 1, n - 1));
  const Clock::time_point start = Clock::now();
  const Material material = elastic_material(cantilever_young, cantilever_poisson, 0.0);
  ParticleSystem particles;
  particles.add_spheroid(points, material, (free_layers + clamped_layers) * spacing);
  const std::vector<double> masses = particles.masses;
  Simulation simulation(std::move(particles), quiet_settings(threads));
  const std::size_t count = points.size();
  std::vector<char> fixed(3 * count, 0);
  Vectors weight(count, Eigen::Vector3d::Zero());
  for (std::size_t a = 0; a < count; ++a) {
    if (points[a].x() < 0.0) fixed[3 * a] = fixed[3 * a + 1] = fixed[3 * a + 2] = 1;
    weight[a].z() = -masses[a] * cantilever_gravity;
  }
  StaticSolver solver(simulation, fixed, weight, spacing);
  const Vectors solution = solver.solve(points);
  const double tip = cantilever_length - 0.5 * spacing;
  double deflection = 0.0;
  int tip_particles = 0;
  for (std::size_t a = 0; a < count; ++a) {
    if (std::abs(points[a].x() - tip) < 0.25 * spacing) {
      deflection += points[a].z() - solution[a].z();
      ++tip_particles;
    }
  }
  deflection /= tip_particles;
  const double load = material.density * cantilever_gravity * 1.0;  // per unit length
  const double inertia = 1.0 / 12.0;
  const double length = cantilever_length;
  const double reference =
      load * tip * tip * (6.0 * length * length - 4.0 * length * tip + tip * tip) / (24.0 * cantilever_young * inertia);
  VerifyLevel result =
      level_result(level, count, spacing, 0.0, solver.evaluations(), seconds_since(start), reference, deflection);
  result.details = "q L^4 / (8 E I) = " + format("%.6g", load * std::pow(length, 4) / (8.0 * cantilever_young * inertia)) +
                   ", measured / Euler-Bernoulli " + format("%.4f", deflection / reference);
  return result;
}

}  // namespace

Problem cantilever_problem() {
  // Timoshenko's shear deflection q L^2 / (2 kappa G A), kappa = 5/6, relative to Euler-Bernoulli.
  const double shear = 4.0 * cantilever_young * (1.0 / 12.0) /
                       (5.0 / 6.0 * lame_mu(elastic_material(cantilever_young, cantilever_poisson, 0.0)) *
                        cantilever_length * cantilever_length);
  Problem problem;
  problem.name = "cantilever";
  problem.help = {"tip deflection of a clamped 1 x 1 x 10 beam under its own weight",
                  "against Euler-Bernoulli q L^4 / (8 E I)"};
  problem.quantity = "tip deflection of the clamped beam";
  problem.findings = {
      "E = 3, nu = 0.45, volume term off, rho = 1, g = 2e-5, rest volumes Sampled, hourglass control off; "
      "Timoshenko shear adds " + format("%.2f", 100.0 * shear) + " % to the Euler-Bernoulli deflection",
      "the particle lattice has the second moment I (1 - 1/n^2) (n particles across) and the one-sided MLS "
      "gradient of the surface particles sees the strain of their neighbourhood's centroid: the beam is soft and "
      "converges from above"};
  problem.target = Target{"tip deflection within 5 %",
                          [](const VerifyLevel& finest) { return "error " + percent(finest.error); },
                          [](const VerifyLevel& finest) { return finest.error < 0.05; }};
  problem.run_level = cantilever_level;
  return problem;
}

}  // namespace biofab::detail
