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

namespace {

// Fraction of the relative velocities of each particle's `neighbours` nearest rest
// neighbours that no local affine velocity field explains, sqrt(sum |residual|^2 / sum
// |v_j - v_i|^2) over all particles: small for a smooth field (the residual is of order
// (h k)^2), of order one for particle-scale zig-zag (zero-energy) motion.
class NonAffineMeter {
public:
  NonAffineMeter(const Vectors& rest, std::size_t neighbours) : rest_(rest) {
    const fabcore::KdTree tree(rest);
    std::vector<fabcore::Neighbour> found;
    offsets_.push_back(0);
    for (const Eigen::Vector3d& point : rest) {
      tree.knn(point, neighbours + 1, found);
      for (const fabcore::Neighbour& neighbour : found)
        if (rest[neighbour.index] != point) indices_.push_back(neighbour.index);
      offsets_.push_back(indices_.size());
    }
  }

  double operator()(const Vectors& velocities) const {
    double residual = 0.0, total = 0.0;
    for (std::size_t i = 0; i + 1 < offsets_.size(); ++i) {
      Eigen::Matrix3d moment = Eigen::Matrix3d::Zero(), cross = Eigen::Matrix3d::Zero();
      for (std::size_t slot = offsets_[i]; slot < offsets_[i + 1]; ++slot) {
        const Eigen::Vector3d offset = rest_[indices_[slot]] - rest_[i];
        moment += offset * offset.transpose();
        cross += (velocities[indices_[slot]] - velocities[i]) * offset.transpose();
      }
      const Eigen::Matrix3d gradient = cross * moment.inverse();
      for (std::size_t slot = offsets_[i]; slot < offsets_[i + 1]; ++slot) {
        const Eigen::Vector3d relative = velocities[indices_[slot]] - velocities[i];
        residual += (relative - gradient * (rest_[indices_[slot]] - rest_[i])).squaredNorm();
        total += relative.squaredNorm();
      }
    }
    return total > 0.0 ? std::sqrt(residual / total) : 0.0;
  }

private:
  const Vectors& rest_;
  std::vector<std::size_t> offsets_;
  std::vector<fabcore::Index> indices_;
};

}  // namespace

// The sphere of `count` particles started with the mode's velocity and run for `periods`
// analytic periods without damping; with `track_modes` the amplitude and non-affine
// fraction of the first and last period are recorded as well.
TorsionMeasure torsion_measure(const TorsionRun& run, int threads) {
  const std::size_t count = run.count;
  const double periods = run.periods;
  const bool track_modes = run.track_modes;
  const double reference_period = torsion_period();
  const double radius = 1.0;
  const Material material = elastic_material(torsion_young, torsion_poisson, 0.0);
  SphereSampling sampling;
  sampling.jitter = run.jitter;
  const Vectors points = sample_sphere(Eigen::Vector3d::Zero(), radius, count, 21, sampling);
  ParticleSystem particles;
  particles.add_spheroid(points, material, 4.0 / 3.0 * pi * radius * radius * radius);
  const double shear_speed = std::sqrt(lame_mu(material) / material.density);
  const double wave_number = torsion_root() / radius;
  // Velocity amplitude for a strain of about 1e-3: small strain, linear response.
  const double amplitude = 1e-3 * shear_speed / 0.2;
  Vectors velocities(count);
  for (std::size_t i = 0; i < count; ++i) {
    const Eigen::Vector3d& p = points[i];
    const double r = p.norm();
    velocities[i] = r > 0.0 ? Eigen::Vector3d(amplitude * spherical_j2(wave_number * r) * p.z() / (r * r) *
                                              Eigen::Vector3d(-p.y(), p.x(), 0.0))
                            : Eigen::Vector3d::Zero();
  }
  particles.velocities = velocities;
  EngineSettings settings = solid_settings(threads, run.volumes);
  settings.hourglass_control = run.hourglass;
  Simulation simulation(std::move(particles), disordered(settings, run.disorder_settings));
  TorsionMeasure result;
  result.dt = simulation.stable_time_step();
  // Three analytic periods: at least four zero crossings for a period up to 1.4 times longer.
  result.steps = static_cast<std::size_t>(std::ceil(periods * reference_period / result.dt));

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
  const double end_time = static_cast<double>(result.steps) * result.dt;
  std::unique_ptr<NonAffineMeter> meter;
  if (track_modes) {
    meter = std::make_unique<NonAffineMeter>(points, 15);
    result.initial_non_affine = (*meter)(velocities);
  }
  // 32 samples of the non-affine fraction per period.
  const auto sample_every = std::max<std::size_t>(1, static_cast<std::size_t>(reference_period / (32.0 * result.dt)));
  std::size_t first_samples = 0, last_samples = 0;
  for (std::size_t s = 1; s <= result.steps; ++s) {
    simulation.step(result.dt);
    const double current = angular_velocity();
    if ((previous > 0.0) != (current > 0.0))
      crossings.push_back(simulation.time() - result.dt * current / (current - previous));
    previous = current;
    if (!track_modes) continue;
    const double t = simulation.time();
    const bool first = t <= reference_period, last = t >= end_time - reference_period;
    if (first) result.first_amplitude = std::max(result.first_amplitude, std::abs(current));
    if (last) result.last_amplitude = std::max(result.last_amplitude, std::abs(current));
    if ((first || last) && s % sample_every == 0) {
      const double fraction = (*meter)(simulation.particles().velocities);
      if (first) {
        result.first_non_affine += fraction;
        ++first_samples;
      } else {
        result.last_non_affine += fraction;
        ++last_samples;
      }
    }
  }
  if (first_samples > 0) result.first_non_affine /= static_cast<double>(first_samples);
  if (last_samples > 0) result.last_non_affine /= static_cast<double>(last_samples);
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
  regular.volumes = RestVolumes::Sampled;
  const TorsionMeasure sampled = torsion_measure(regular, threads);
  const double seconds = seconds_since(start);
  TorsionRun kernel_run = regular;
  kernel_run.volumes = RestVolumes::Kernel;
  const TorsionMeasure kernel = torsion_measure(kernel_run, threads);
  TorsionRun jittered_run = kernel_run;
  jittered_run.jitter = 0.25;
  const TorsionMeasure jittered = torsion_measure(jittered_run, threads);
  TorsionRun remedied_run = jittered_run;
  remedied_run.disorder_settings = true;
  const TorsionMeasure remedied = torsion_measure(remedied_run, threads);
  VerifyLevel result = level_result(level, count, particle_spacing(radius, count), sampled.dt, sampled.steps, seconds,
                                    period, sampled.period);
  auto relative = [&](double value) { return format("%.2f", 100.0 * std::abs(value - period) / period) + " %"; };
  result.details = std::to_string(sampled.crossings) + " zero crossings, omega a / c_s " +
                   format("%.4f", 2.0 * pi * radius / (sampled.period * shear_speed)) +
                   "; kernel rest volumes: period " + format("%.4f", kernel.period) + " (error " +
                   relative(kernel.period) + "); jitter 0.25, kernel volumes: " + format("%.4f", jittered.period) +
                   " (error " + relative(jittered.period) + "), with 30 neighbours and hourglass control 1: " +
                   format("%.4f", remedied.period) + " (error " + relative(remedied.period) + ")";
  return result;
}

}  // namespace

Problem torsion_problem() {
  Problem problem;
  problem.name = "torsion";
  problem.help = {"period of the l = 2 torsional mode of a free elastic sphere", "against 2 pi a / (2.5011 c_s)"};
  problem.quantity = "period of the l = 2 torsional mode";
  problem.findings = {
      "omega a / c_s analytic " + format("%.4f", torsion_root()) +
          " (E = 3, nu = 0.3, rho = 1, a = 1, volume term off); error and order: regular lattice sphere (jitter 0) "
          "with rest volumes Sampled (the lattice cell, as tension and cantilever); the engine default kernel "
          "volumes and the scene default jitter 0.25 in the details",
      "kernel rest volumes v_i = m_i / rho_i (the engine default) inflate the surface particles; their period "
      "stays about 2 % short from 1 200 to 32 400 particles instead of converging",
      "on the jittered sphere the engine's 15 neighbours leave soft non-affine modes (the period slows with "
      "resolution); 30 neighbours with hourglass control 1 remove them"};
  problem.target = Target{"period within 5 %",
                          [](const VerifyLevel& finest) { return "error " + percent(finest.error); },
                          [](const VerifyLevel& finest) { return finest.error < 0.05; }};
  problem.run_level = torsion_level;
  return problem;
}

}  // namespace biofab::detail
