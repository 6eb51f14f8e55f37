// torsion: the first torsional mode l = 2 of a free elastic sphere of radius a,
// u = j_2(k r) z (-y, x, 0) / r^2 with k a the first root of x j_2'(x) = j_2(x) (traction
// free surface), omega = k c_s, c_s = sqrt(mu / rho) (Lamb 1882; the mode is isochoric, so
// nu and the volume term do not enter). The sphere starts at rest shape with the mode's
// velocity; the period is read from the zero crossings of the upper hemisphere's angular
// velocity about z.

#include "verify/verify_internal.h"

#include "fabcore/constants.h"
#include "fabcore/kd_tree.h"
#include "fabcore/stage_timer.h"
#include "output/text_format.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace biofab::detail {

namespace {

using fabcore::Clock;
using fabcore::pi;
using fabcore::seconds_since;

double spherical_j1(double x) { return std::sin(x) / (x * x) - std::cos(x) / x; }
double spherical_j2(double x) { return (3.0 / (x * x) - 1.0) * std::sin(x) / x - 3.0 * std::cos(x) / (x * x); }

}  // namespace

// x j_2' - j_2 = 0 with j_2' = j_1 - 3 j_2 / x.
double torsion_root() {
  auto f = [](double x) { return x * spherical_j1(x) - 4.0 * spherical_j2(x); };
  double low = 2.0, high = 3.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (low + high);
    if ((f(low) < 0.0) == (f(mid) < 0.0)) low = mid;
    else high = mid;
  }
  return 0.5 * (low + high);
}

double torsion_shear_speed() {
  const Material material = elastic_material(torsion_young, torsion_poisson, 0.0);
  return std::sqrt(lame_mu(material) / material.density);
}

double torsion_period() { return 2.0 * pi * 1.0 / (torsion_root() * torsion_shear_speed()); }

// The sphere of `count` particles started with the mode's velocity and run for `periods`
// analytic periods without damping.
TorsionMeasure torsion_measure(const TorsionRun& run, int threads) {
  const double radius = 1.0;
  const Material material = elastic_material(torsion_young, torsion_poisson, 0.0);
  SphereSampling sampling;
  sampling.jitter = run.jitter;
  const Vectors points = sample_sphere(Eigen::Vector3d::Zero(), radius, run.count, 21, sampling);
  ParticleSystem particles;
  particles.add_spheroid(points, material, 4.0 / 3.0 * pi * radius * radius * radius);
  const double shear_speed = std::sqrt(lame_mu(material) / material.density);
  const double wave_number = torsion_root() / radius;
  // Velocity amplitude for a strain of about 1e-3: small strain, linear response.
  const double amplitude = 1e-3 * shear_speed / 0.2;
  for (std::size_t i = 0; i < run.count; ++i) {
    const Eigen::Vector3d& p = points[i];
    const double r = p.norm();
    particles.velocities[i] = r > 0.0 ? Eigen::Vector3d(amplitude * spherical_j2(wave_number * r) * p.z() / (r * r) *
                                                        Eigen::Vector3d(-p.y(), p.x(), 0.0))
                                      : Eigen::Vector3d::Zero();
  }
  Simulation simulation(std::move(particles), with_engine(quiet_settings(threads), run.engine));
  TorsionMeasure result;
  result.dt = simulation.stable_time_step();
  // At least four zero crossings for a period up to 1.4 times longer than the analytic one.
  result.steps = static_cast<std::size_t>(std::ceil(run.periods * torsion_period() / result.dt));
  auto angular_velocity = [&]() {
    const ParticleSystem& state = simulation.particles();
    double momentum = 0.0, inertia = 0.0;
    for (std::size_t i = 0; i < state.size(); ++i) {
      if (!(state.rest_positions[i].z() > 0.0)) continue;
      const Eigen::Vector3d& x = state.positions[i];
      const Eigen::Vector3d& v = state.velocities[i];
      momentum += state.masses[i] * (x.x() * v.y() - x.y() * v.x());
      inertia += state.masses[i] * (x.x() * x.x() + x.y() * x.y());
    }
    return momentum / inertia;
  };
  std::vector<double> crossings;
  double previous = angular_velocity();
  for (std::size_t s = 1; s <= result.steps; ++s) {
    simulation.step(result.dt);
    const double current = angular_velocity();
    if ((previous > 0.0) != (current > 0.0))
      crossings.push_back(simulation.time() - result.dt * current / (current - previous));
    previous = current;
  }
  result.crossings = crossings.size();
  if (crossings.size() >= 2)
    result.period = 2.0 * (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
  return result;
}

namespace {

VerifyLevel torsion_level(int level, int threads) {
  static const std::size_t counts[] = {1200, 3600, 10800, 32400, 97200};
  const std::size_t count = counts[level];
  const double radius = 1.0;
  const double shear_speed = torsion_shear_speed();
  const double period = torsion_period();
  const Clock::time_point start = Clock::now();
  TorsionRun regular;
  regular.count = count;
  const TorsionMeasure lattice = torsion_measure(regular, threads);
  const double seconds = seconds_since(start);
  TorsionRun scene = regular;
  scene.jitter = 0.25;
  const TorsionMeasure sampled = torsion_measure(scene, threads);
  TorsionRun thesis = scene;
  thesis.engine = Engine::Thesis;
  const TorsionMeasure thesis_sampled = torsion_measure(thesis, threads);
  VerifyLevel result = level_result(level, count, particle_spacing(radius, count), lattice.dt, lattice.steps, seconds,
                                    period, lattice.period);
  result.quantities = {{"scene_sampling_period", sampled.period}};
  auto relative = [&](double value) { return percent(std::abs(value - period) / period); };
  result.details = std::to_string(lattice.crossings) + " zero crossings, omega a / c_s " +
                   format("%.4f", 2.0 * pi * radius / (lattice.period * shear_speed)) +
                   "; scene sampling (jitter 0.25): period " + format("%.4f", sampled.period) + " (error " +
                   relative(sampled.period) + "); thesis engine on the scene sampling: " +
                   format("%.4f", thesis_sampled.period) + " (error " + relative(thesis_sampled.period) + ")";
  return result;
}

}  // namespace

Problem torsion_problem() {
  Problem problem;
  problem.name = "torsion";
  problem.help = {"period of the l = 2 torsional mode of a free elastic sphere against",
                  "2 pi a / (2.5011 c_s), on a lattice and on the scene sampling"};
  problem.quantity = "period of the l = 2 torsional mode";
  problem.findings = {
      "omega a / c_s analytic " + format("%.4f", torsion_root()) +
          " (E = 3, nu = 0.3, rho = 1, a = 1, volume term off), engine defaults; error and order on the regular "
          "lattice sphere (jitter 0), the scene sampling (jitter 0.25) as the second target",
      "the thesis engine (15 neighbours, no hourglass control, kernel rest volumes) leaves the jittered sphere soft "
      "non-affine modes: its period comes out 30 % to 40 % long"};
  problem.target = Target{
      "period within 5 % on the lattice and on the scene sampling",
      [](const VerifyLevel& finest) {
        return "error " + percent(finest.error) + "; scene sampling: error " +
               percent(std::abs(finest.quantity("scene_sampling_period") / finest.reference - 1.0));
      },
      [](const VerifyLevel& finest) {
        return finest.error < 0.05 && std::abs(finest.quantity("scene_sampling_period") / finest.reference - 1.0) < 0.05;
      }};
  problem.run_level = torsion_level;
  return problem;
}

}  // namespace biofab::detail
