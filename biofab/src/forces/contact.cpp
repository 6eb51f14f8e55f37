// Contact between the spheroids of the solid model (forces.h): the overlap penalty
// U = 1/2 sum_i K_i V_i phi_i^2, phi_i = max(0, c_i - 1/2), c_i = sum_j V_j W_ij over the
// particles j of other spheroids. Its exact gradient is a symmetric pair force, like an SPH
// pressure K phi: f_i = -sum_j V_i V_j (K_i phi_i + K_j phi_j) grad_i W_ij, so linear and
// angular momentum are conserved.
#include "forces/interactions_internal.h"

#include "fabcore/constants.h"

#include <cmath>
#include <cstdint>

namespace biofab::detail {

namespace {

// The smoothed indicator's kernel between particles i and j: poly6 of the mean support.
double pair_support(const InteractionParticles& known, std::size_t i, Index j) {
  return 0.5 * (known.supports[i] + known.supports[j]);
}

// grad_i W_poly6(|x_i - x_j|, h) for offset = x_i - x_j: -945 / (32 pi h^9) (h^2 - r^2)^2 offset.
Eigen::Vector3d poly6_gradient(const Eigen::Vector3d& offset, double h) {
  const double h2 = h * h;
  const double difference = h2 - offset.squaredNorm();
  if (difference <= 0.0) return Eigen::Vector3d::Zero();
  const double h3 = h2 * h;
  return (-945.0 / (32.0 * fabcore::pi * h3 * h3 * h3) * difference * difference) * offset;
}

}  // namespace

double add_contact(const Contact& parameters, const ParticleSystem& particles, const InteractionParticles& known,
                   const Vectors& positions, const NeighbourTable& pairs, int threads, Vectors* forces,
                   Energy energy, std::vector<double>& depth) {
  const std::size_t count = particles.size();
  const auto n = static_cast<std::int64_t>(count);
  depth.assign(count, 0.0);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::int64_t p = 0; p < n; ++p) {
    const auto i = static_cast<std::size_t>(p);
    double indicator = 0.0;
    for (Index slot = pairs.offsets[i]; slot < pairs.offsets[i + 1]; ++slot) {
      const Index j = pairs.indices[slot];
      if (particles.spheroid[j] == particles.spheroid[i]) continue;
      indicator += known.volumes[j] * poly6((positions[i] - positions[j]).squaredNorm(), pair_support(known, i, j));
    }
    depth[i] = indicator > 0.5 ? parameters.modulus_scale * known.moduli[i] * (indicator - 0.5) : 0.0;  // K_i phi_i
  }
  if (forces != nullptr) {
#pragma omp parallel for schedule(static) num_threads(threads)
    for (std::int64_t p = 0; p < n; ++p) {
      const auto i = static_cast<std::size_t>(p);
      Eigen::Vector3d force = Eigen::Vector3d::Zero();
      for (Index slot = pairs.offsets[i]; slot < pairs.offsets[i + 1]; ++slot) {
        const Index j = pairs.indices[slot];
        if (particles.spheroid[j] == particles.spheroid[i]) continue;
        const double pressure = depth[i] + depth[j];
        if (pressure == 0.0) continue;
        force -= (known.volumes[i] * known.volumes[j] * pressure) *
                 poly6_gradient(positions[i] - positions[j], pair_support(known, i, j));
      }
      (*forces)[i] += force;
    }
  }
  double total = 0.0;
  if (energy == Energy::Sum) {
    // 1/2 K V phi^2 = 1/2 V (K phi)^2 / K.
    for (std::size_t i = 0; i < count; ++i) {
      if (depth[i] > 0.0) total += 0.5 * known.volumes[i] * depth[i] * depth[i] / (parameters.modulus_scale * known.moduli[i]);
    }
  }
  return total;
}

}  // namespace biofab::detail
