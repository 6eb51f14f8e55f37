// Accuracy indicators of a run (see output.h).
#include "biofab/output.h"

#include "output/state_io.h"
#include "particles/neighbours_internal.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace biofab {

namespace {

double momentum_magnitude(const ParticleSystem& particles) {
  double sum = 0.0;
  for (std::size_t i = 0; i < particles.size(); ++i) sum += particles.masses[i] * particles.velocities[i].norm();
  return sum;
}

}  // namespace

StateMeasures measure_state(const Simulation& simulation) {
  const ParticleSystem& p = simulation.particles();
  StateMeasures state;
  if (simulation.settings().model == Model::Fluid) {
    const std::vector<double> densities = simulation.particle_densities();
    double weighted = 0.0, mass = 0.0;
    for (std::size_t i = 0; i < densities.size(); ++i) {
      state.total_volume += p.masses[i] / densities[i];
      weighted += p.masses[i] * densities[i];
      mass += p.masses[i];
    }
    state.weighted_density = weighted / mass;
  } else {
    state.total_volume = simulation.total_volume();
  }
  state.kinetic_energy = simulation.kinetic_energy();
  state.momentum = simulation.linear_momentum();
  return state;
}

std::vector<std::size_t> neighbour_counts(const std::vector<Eigen::Vector3d>& positions,
                                          const std::vector<std::uint32_t>& spheroid,
                                          const std::vector<double>& support_radii, int threads) {
  std::vector<std::size_t> counts(positions.size(), 0);
  if (positions.empty()) return counts;
  // The support radius is the distance to the farthest of the nearest neighbours, which
  // sits on the sphere: a radius a little inside keeps round-off from counting it in and out.
  std::vector<double> radii(support_radii.size());
  double largest = 0.0;
  for (std::size_t i = 0; i < radii.size(); ++i) {
    radii[i] = (1.0 - 1e-6) * support_radii[i];
    largest = std::max(largest, radii[i]);
  }
  const std::size_t spheroids = *std::max_element(spheroid.begin(), spheroid.end()) + std::size_t{1};
  const detail::NeighbourTable table =
      detail::find_pairs(positions, spheroid, spheroids, largest, 0.0, threads, &radii, detail::SameRule::OwnSupport);
  for (std::size_t i = 0; i < counts.size(); ++i) counts[i] = table.count(i);
  return counts;
}

AccuracyIndicators::AccuracyIndicators(const Simulation& simulation)
    : fluid_(simulation.settings().model == Model::Fluid) {
  const ParticleSystem& p = simulation.particles();
  rest_counts_ = neighbour_counts(p.rest_positions, p.spheroid, simulation.support_radii(), simulation.threads());
  summary_.smallest_stable_dt = simulation.stable_time_step();
}

FrameIndicators AccuracyIndicators::measure(const Simulation& simulation, const StateMeasures& state,
                                            std::size_t steps, double dt, double dt_over_stable) {
  const ParticleSystem& p = simulation.particles();
  if (first_) {
    volume0_ = state.total_volume;
    density0_ = state.weighted_density;
    momentum0_ = state.momentum;
  }
  FrameIndicators frame;
  frame.potential_energy = simulation.potential_energy();
  const Eigen::Vector3d& gravity = simulation.settings().gravity;
  for (std::size_t i = 0; i < p.size(); ++i) frame.potential_energy -= p.masses[i] * gravity.dot(p.positions[i]);
  frame.total_energy = state.kinetic_energy + frame.potential_energy;
  if (!first_ && steps > 0) frame.energy_change_per_step = (frame.total_energy - energy_) / static_cast<double>(steps);
  energy_ = frame.total_energy;
  if (fluid_) frame.density_drift = state.weighted_density / density0_ - 1.0;
  else frame.volume_drift = state.total_volume / volume0_ - 1.0;
  frame.momentum_drift = (state.momentum - momentum0_).norm();
  const std::vector<std::size_t> counts =
      neighbour_counts(p.positions, p.spheroid, simulation.support_radii(), simulation.threads());
  for (std::size_t i = 0; i < counts.size(); ++i) {
    const std::size_t change = counts[i] > rest_counts_[i] ? counts[i] - rest_counts_[i] : rest_counts_[i] - counts[i];
    frame.neighbour_change = std::max(frame.neighbour_change, change);
  }
  frame.dt = dt;
  frame.stable_dt = simulation.stable_time_step();
  frame.dt_over_stable = dt_over_stable;

  RunIndicators& s = summary_;
  s.largest_volume_drift = std::max(s.largest_volume_drift, std::abs(frame.volume_drift));
  s.largest_density_drift = std::max(s.largest_density_drift, std::abs(frame.density_drift));
  s.final_drift = fluid_ ? frame.density_drift : frame.volume_drift;
  s.largest_momentum_drift = std::max(s.largest_momentum_drift, frame.momentum_drift);
  s.momentum_scale = std::max(s.momentum_scale, momentum_magnitude(p));
  s.largest_energy_increase_per_step = std::max(s.largest_energy_increase_per_step, frame.energy_change_per_step);
  s.largest_neighbour_change = std::max(s.largest_neighbour_change, frame.neighbour_change);
  s.largest_dt_over_stable = std::max(s.largest_dt_over_stable, dt_over_stable);
  s.smallest_stable_dt = std::min(s.smallest_stable_dt, frame.stable_dt);
  first_ = false;
  return frame;
}

std::string AccuracyIndicators::save_state() const {
  detail::StateWriter out;
  out.put(fluid_);
  out.put(volume0_);
  out.put(density0_);
  out.put(energy_);
  out.put(momentum0_);
  std::vector<std::uint64_t> counts(rest_counts_.begin(), rest_counts_.end());
  out.put(counts);
  detail::put_record(out, summary_);
  out.put(first_);
  return out.bytes();
}

void AccuracyIndicators::restore_state(const std::string& bytes, const std::string& source) {
  detail::StateReader in(bytes, source);
  in.get(fluid_);
  in.get(volume0_);
  in.get(density0_);
  in.get(energy_);
  in.get(momentum0_);
  std::vector<std::uint64_t> counts;
  in.get(counts);
  if (counts.size() != rest_counts_.size()) in.fail("accuracy references of another particle count");
  rest_counts_.assign(counts.begin(), counts.end());
  detail::get_record(in, summary_);
  in.get(first_);
  if (!in.at_end()) in.fail("bytes after the accuracy references");
}

}  // namespace biofab
