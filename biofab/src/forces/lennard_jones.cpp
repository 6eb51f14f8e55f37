// Lennard-Jones (thesis eq. 4.1) between the volume elements of different spheroids
// (forces.h): particles i and j share V_i V_j psi(r), psi shifted to zero at the cutoff and
// flat inside its minimum, so it only attracts; a gather over the pairs.
#include "forces/interactions_internal.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace biofab::detail {

namespace {

// (sigma / r)^6 by multiplication (std::pow was a tenth of a solid step).
double sixth_power(double sigma, double r) {
  const double ratio = sigma / r;
  const double squared = ratio * ratio;
  return squared * squared * squared;
}

double raw_potential(const LennardJones& parameters, double r) {
  const double ratio6 = sixth_power(parameters.sigma, r);
  return 4.0 * parameters.epsilon * (ratio6 * ratio6 - ratio6);
}

double raw_derivative(const LennardJones& parameters, double r) {
  const double ratio6 = sixth_power(parameters.sigma, r);
  return 24.0 * parameters.epsilon / r * (ratio6 - 2.0 * ratio6 * ratio6);
}

// 2^(1/6) sigma, where psi is least.
double minimum(const LennardJones& parameters) { return 1.12246204830937298143 * parameters.sigma; }

}  // namespace

double lennard_jones_potential(const LennardJones& parameters, double r) {
  if (r >= parameters.cutoff) return 0.0;
  return raw_potential(parameters, std::max(r, minimum(parameters))) - raw_potential(parameters, parameters.cutoff);
}

double lennard_jones_derivative(const LennardJones& parameters, double r) {
  if (r >= parameters.cutoff || r <= minimum(parameters)) return 0.0;
  return raw_derivative(parameters, r);
}

double lennard_jones_derivative_over_r(const LennardJones& parameters, double squared_distance) {
  const double minimum_distance = minimum(parameters);
  if (squared_distance >= parameters.cutoff * parameters.cutoff ||
      squared_distance <= minimum_distance * minimum_distance)
    return 0.0;
  // From r^2 alone: (sigma^2 / r^2)^3 and 24 eps / r^2 (ratio6 - 2 ratio6^2), one division.
  const double inverse = 1.0 / squared_distance;
  const double ratio2 = parameters.sigma * parameters.sigma * inverse;
  const double ratio6 = ratio2 * ratio2 * ratio2;
  return 24.0 * parameters.epsilon * inverse * (ratio6 - 2.0 * ratio6 * ratio6);
}

double add_lennard_jones(const LennardJones& parameters, const ParticleSystem& particles,
                         const InteractionParticles& known, const Vectors& positions, const NeighbourTable& pairs,
                         int threads, Vectors* forces, Energy want) {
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
      const double r2 = offset.squaredNorm();
      if (r2 >= parameters.cutoff * parameters.cutoff) continue;
      const double volumes = known.volumes[i] * known.volumes[j];
      if (want_energy) energy += 0.5 * volumes * lennard_jones_potential(parameters, std::sqrt(r2));
      force -= (volumes * lennard_jones_derivative_over_r(parameters, r2)) * offset;
    }
    if (forces != nullptr) (*forces)[i] += force;
    if (want_energy) energies[i] = energy;
  }
  double total = 0.0;
  for (double e : energies) total += e;
  return total;
}

}  // namespace biofab::detail
