// hydrostatic: a fluid column (Model::Fluid) of height H = 1 and cross section 1/2 x 1/2,
// sampled on a face-centred cubic lattice (n cubes of side 1/n up the height, four points
// per cube: mean spacing s = 1 / (4^(1/3) n)), filling a closed box of fixed boundary
// particles ("dynamic boundary particles", Crespo et al. 2007): the lattice points within
// three mean spacings of the fluid, in the same spheroid, whose positions and velocities are
// reset to rest after every step, so that they enter the density and pressure sums like
// fluid particles. The close-packed lattice keeps its order under the load; a compressed
// simple cubic SPH lattice does not, and the disordered packing it collapses into leaves
// errors of several per cent that change from one resolution to the next. The rest density
// is 0.95 of the mass density, so the fluid is in compression everywhere (p about 5 rho g H):
// at p < 0 the SPH fluid is tensile-unstable (Swegle et al. 1995). Elastic and volume terms
// are off (E = 1e-4, k_v = 0), so the measured pressure is the equation of state
// p_i = k (rho_i - rho0) alone. The pressure force uses the kernel gradient correction
// (EngineSettings::gradient_correction) and 50 neighbours per support. The column settles
// under gravity g = 1 with damping 0.1 for 3 time units (at 8 cubes the fluid speed is
// below 1e-5 by t = 2; with damping 0.5 the slope is still approaching the same value at
// t = 11), and p is fitted linearly in the height over the fluid particles at least one
// support radius from the floor and the lid, the slope averaged over the last time unit
// (every 0.1). Reference: the hydrostatic gradient dp/dy = -rho g of p = p_top + rho g (H - y),
// rho = fluid mass / box volume = 1 (g H / k = 0.01, so the compressibility changes it by
// 0.5 % at most). Without the correction, at equilibrium on the lattice the gradient of the
// equation-of-state pressure is rho g times sum_j W_ij / sum_j |W'_ij| y_ij^2 / r_ij (lattice
// sums of poly6 and the spiky gradient), a bias that depends on the neighbour count, not on
// the resolution; plain_lattice_bias() computes it.

#include "verify/verify_internal.h"

#include "fabcore/constants.h"
#include "fabcore/stage_timer.h"
#include "output/text_format.h"

#include "biofab/forces.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace biofab::detail {

namespace {

using fabcore::Clock;
using fabcore::seconds_since;

constexpr double hydrostatic_gravity = 1.0;
constexpr double hydrostatic_stiffness = 100.0;
constexpr double hydrostatic_viscosity = 0.01;
constexpr double hydrostatic_damping = 0.1;
constexpr double hydrostatic_wall_reach = 3.0;  // mean spacings
constexpr int hydrostatic_neighbours = 50;
constexpr double hydrostatic_duration = 3.0;
constexpr double hydrostatic_averaged = 1.0;  // the last time units, averaged
constexpr double hydrostatic_sample_interval = 0.1;
constexpr double hydrostatic_rest_density = 0.95;

// The plain SPH pressure gradient over rho g on the face-centred cubic lattice of cube side 1
// with support radius h: sum_j W_poly6(r_ij) / sum_j |W'_spiky(r_ij)| y_ij^2 / r_ij.
double plain_lattice_bias(double h) {
  const int reach = static_cast<int>(std::ceil(h)) + 1;
  Lattice lattice;
  lattice.kind = LatticeKind::FaceCentredCubic;
  double density = 0.0, gradient = 0.0;
  for_each_lattice_point(lattice, Eigen::Vector3i::Constant(-reach), Eigen::Vector3i::Constant(reach),
                         [&](const Eigen::Vector3i&, const Eigen::Vector3d& offset) {
                           density += poly6(offset.squaredNorm(), h);
                           gradient -= spiky_gradient(offset, h).y() * offset.y();
                         });
  return density / gradient;
}

// The pressure and height samples of one state: fluid particles at least `margin` from the
// floor and the top fluid particle.
struct ColumnFit {
  double slope = 0.0;
  double lid_pressure = 0.0;
  std::size_t fitted = 0;
  double fastest = 0.0;
};

ColumnFit fit_column(const Simulation& simulation, const std::vector<char>& wall, double margin,
                     double stiffness, double rest_density) {
  const Vectors& positions = simulation.particles().positions;
  const Vectors& velocities = simulation.particles().velocities;
  const std::vector<double> densities = simulation.particle_densities();
  ColumnFit fit;
  double top = -std::numeric_limits<double>::infinity();
  for (std::size_t a = 0; a < positions.size(); ++a) {
    if (wall[a]) continue;
    top = std::max(top, positions[a].y());
    fit.fastest = std::max(fit.fastest, velocities[a].norm());
  }
  std::vector<double> heights, pressures;
  for (std::size_t a = 0; a < positions.size(); ++a) {
    if (wall[a]) continue;
    const double y = positions[a].y();
    if (y < margin || y > top - margin) continue;
    heights.push_back(y);
    pressures.push_back(stiffness * (densities[a] - rest_density));
  }
  fit.slope = fitted_slope(heights, pressures);
  double mean_y = 0.0, mean_p = 0.0;
  for (std::size_t a = 0; a < heights.size(); ++a) {
    mean_y += heights[a] / static_cast<double>(heights.size());
    mean_p += pressures[a] / static_cast<double>(heights.size());
  }
  fit.lid_pressure = mean_p + fit.slope * (1.0 - mean_y);
  fit.fitted = heights.size();
  return fit;
}

// The points of a face-centred cubic lattice of cube side `cell` (four points per cube, the
// mean spacing cell / 4^(1/3)) offset by cell / 4 from the origin, within `reach` of the box
// [0, box]: those inside the box, and those outside (`outside` set) within `reach` of it.
struct BoxLattice {
  Vectors points;
  std::vector<char> outside;
};

BoxLattice fcc_box_lattice(const Eigen::Vector3d& box, double cell, double reach) {
  const Eigen::Vector3i low = (-Eigen::Vector3d::Constant(reach / cell + 1.0)).array().floor().cast<int>();
  const Eigen::Vector3i high = ((box.array() + reach) / cell + 1.0).ceil().cast<int>();
  Lattice fcc;
  fcc.kind = LatticeKind::FaceCentredCubic;
  fcc.cell = cell;
  fcc.offset = Eigen::Vector3d::Constant(0.25);
  BoxLattice lattice;
  for_each_lattice_point(fcc, low, high, [&](const Eigen::Vector3i&, const Eigen::Vector3d& point) {
    const Eigen::Vector3d beyond = (-point).cwiseMax(point - box).cwiseMax(Eigen::Vector3d::Zero());
    const double distance = beyond.norm();
    if (distance > reach) return;
    lattice.points.push_back(point);
    lattice.outside.push_back(distance > 0.0 ? 1 : 0);
  });
  return lattice;
}

VerifyLevel hydrostatic_level(int level, int threads) {
  static const int cells[] = {4, 6, 8, 10, 12};
  const int n = cells[level];
  const double spacing = 1.0 / (n * std::cbrt(4.0));
  // The wall: lattice points within three mean spacings of the fluid box, so that its edges
  // and corners are rounded (their support radii, and with them the pair search radius, stay
  // small).
  const BoxLattice lattice = fcc_box_lattice(Eigen::Vector3d(0.5, 1.0, 0.5), 1.0 / n, hydrostatic_wall_reach * spacing);
  const Vectors& points = lattice.points;
  const std::vector<char>& wall = lattice.outside;
  const Clock::time_point start = Clock::now();
  const Material material = fluid_material(hydrostatic_stiffness, hydrostatic_rest_density, hydrostatic_viscosity);
  ParticleSystem particles;
  particles.add_spheroid(points, material, static_cast<double>(points.size()) * spacing * spacing * spacing);
  EngineSettings settings = fluid_settings(threads, hydrostatic_damping);
  settings.neighbours = hydrostatic_neighbours;
  settings.gravity = Eigen::Vector3d(0.0, -hydrostatic_gravity, 0.0);
  settings.gradient_correction = true;
  Simulation simulation(std::move(particles), settings);
  const double dt = simulation.stable_time_step();
  const auto steps = static_cast<std::size_t>(std::ceil(hydrostatic_duration / dt));
  const auto sample_every = static_cast<std::size_t>(std::max(1.0, std::round(hydrostatic_sample_interval / dt)));
  const auto averaged_from = static_cast<std::size_t>((hydrostatic_duration - hydrostatic_averaged) / dt);
  double largest_support = 0.0;
  for (std::size_t a = 0; a < points.size(); ++a)
    if (!wall[a] && points[a].y() < 0.5) largest_support = std::max(largest_support, simulation.support_radii()[a]);
  Vectors positions, velocities;
  double slope_sum = 0.0, lid_sum = 0.0, fastest = 0.0;
  std::size_t samples = 0, fitted = 0;
  for (std::size_t step = 0; step < steps; ++step) {
    simulation.step(dt);
    positions = simulation.particles().positions;
    velocities = simulation.particles().velocities;
    for (std::size_t a = 0; a < points.size(); ++a) {
      if (!wall[a]) continue;
      positions[a] = points[a];
      velocities[a].setZero();
    }
    simulation.set_positions(positions);
    simulation.set_velocities(velocities);
    if (step + 1 >= averaged_from && (steps - 1 - step) % sample_every == 0) {
      const ColumnFit fit =
          fit_column(simulation, wall, largest_support, material.stiffness, material.rest_density);
      slope_sum += fit.slope;
      lid_sum += fit.lid_pressure;
      fastest = std::max(fastest, fit.fastest);
      fitted = fit.fitted;
      ++samples;
    }
  }
  const double reference = material.density * hydrostatic_gravity;
  const double slope = slope_sum / static_cast<double>(samples);
  VerifyLevel result =
      level_result(level, points.size(), spacing, dt, steps, seconds_since(start), reference, -slope);
  result.details = std::to_string(fitted) + " fluid particles fitted, " + std::to_string(samples) +
                   " states averaged, p at the lid y = 1: " + format("%.4f", lid_sum / static_cast<double>(samples)) +
                   ", largest fluid speed over them " + format("%.2e", fastest);
  return result;
}

}  // namespace

Problem hydrostatic_problem() {
  Problem problem;
  problem.name = "hydrostatic";
  problem.help = {"pressure gradient of a fluid column settled in a closed box of",
                  "boundary particles against rho g (gradient correction on)"};
  problem.quantity = "pressure gradient -dp/dy of the settled column";
  problem.findings = {
      "face-centred cubic lattice, k = 100, rho0 = 0.95, rho = 1, viscosity 0.01, E = 1e-4, k_v = 0, g = 1, damping "
      "0.1, neighbours 50, gradient correction on, settled for 3 time units, the gradient averaged over the last 1; "
      "measured p = k (rho_i - rho0)",
      "without the gradient correction, SPH lattice sums give -dp/dy = " +
          format("%.4f", plain_lattice_bias(std::sqrt(2.0))) +
          " rho g at h = sqrt(2) a (the 50th neighbour, this problem's) at any resolution"};
  problem.target = Target{"within 2 %", [](const VerifyLevel& finest) { return "error " + percent(finest.error); },
                          [](const VerifyLevel& finest) { return finest.error < 0.02; }};
  problem.run_level = hydrostatic_level;
  return problem;
}

}  // namespace biofab::detail
