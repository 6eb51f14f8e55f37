// Lennard-Jones between particles of different spheroids (thesis eq. 4.1), capped below
// lennard_jones_cap_ratio sigma, shifted to zero at the cutoff, a gather over the pairs.
#include "forces/interactions_internal.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iterator>

namespace biofab::detail {

namespace {

double raw_potential(const LennardJones& parameters, double r) {
  const double ratio6 = std::pow(parameters.sigma / r, 6);
  return 4.0 * parameters.epsilon * (ratio6 * ratio6 - ratio6);
}

double raw_derivative(const LennardJones& parameters, double r) {
  const double ratio6 = std::pow(parameters.sigma / r, 6);
  return 24.0 * parameters.epsilon / r * (ratio6 - 2.0 * ratio6 * ratio6);
}

}  // namespace

double lennard_jones_potential(const LennardJones& parameters, double r) {
  if (r >= parameters.cutoff) return 0.0;
  const double shift = raw_potential(parameters, parameters.cutoff);
  const double cap = lennard_jones_cap_ratio * parameters.sigma;
  if (r < cap) {
    return raw_potential(parameters, cap) + raw_derivative(parameters, cap) * (r - cap) - shift;
  }
  return raw_potential(parameters, r) - shift;
}

double lennard_jones_derivative(const LennardJones& parameters, double r) {
  if (r >= parameters.cutoff) return 0.0;
  return raw_derivative(parameters, std::max(r, lennard_jones_cap_ratio * parameters.sigma));
}

double add_lennard_jones(const LennardJones& parameters, const ParticleSystem& particles,
                         const Vectors& positions, const NeighbourTable& pairs, int threads,
                         Vectors* forces, Energy want) {
  const bool want_energy = want == Energy::Sum;
  const std::size_t count = particles.size();
  std::vector<double> energies(want_energy ? count : 0, 0.0);
  const auto n = static_cast<std::int64_t>(count);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::int64_t p = 0; p < n; ++p) {
    const auto i = static_cast<std::size_t>(p);
    Eigen::Vector3d force = Eigen::Vector3d::Zero();
    double energy = 0.0;
    for (Index slot = pairs.offsets[i]; slot < pairs.offsets[i + 1]; ++slot) {
      const Index j = pairs.indices[slot];
      if (particles.spheroid[j] == particles.spheroid[i]) continue;
      const Eigen::Vector3d offset = positions[i] - positions[j];
      const double r = offset.norm();
      if (r >= parameters.cutoff) continue;
      if (want_energy) energy += 0.5 * lennard_jones_potential(parameters, r);
      // Coincident particles have no direction to push along; the cap bounds the rest.
      if (r > 0.0) force -= (lennard_jones_derivative(parameters, r) / r) * offset;
    }
    if (forces != nullptr) (*forces)[i] += force;
    if (want_energy) energies[i] = energy;
  }
  double total = 0.0;
  for (double e : energies) total += e;
  return total;
}

}  // namespace biofab::detail
