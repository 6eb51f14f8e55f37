// Elastic collisions between particles of different spheroids (thesis eq. 4.4), from the
// velocities before any collision of the step.
#include "forces/interactions_internal.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iterator>

namespace biofab::detail {

void apply_collisions(const ElasticCollisions& parameters, ParticleSystem& particles,
                      const InteractionParticles& known, const NeighbourTable& pairs, int threads) {
  const std::size_t count = particles.size();
  Vectors change(count, Eigen::Vector3d::Zero());
  const auto n = static_cast<std::int64_t>(count);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::int64_t p = 0; p < n; ++p) {
    const auto i = static_cast<std::size_t>(p);
    Eigen::Vector3d dv = Eigen::Vector3d::Zero();
    for (Index slot = pairs.offsets[i]; slot < pairs.offsets[i + 1]; ++slot) {
      const Index j = pairs.indices[slot];
      if (particles.spheroid[j] == particles.spheroid[i]) continue;
      const Eigen::Vector3d offset = particles.positions[i] - particles.positions[j];
      const double r2 = offset.squaredNorm();
      const double contact = 0.5 * (known.radii[i] + known.radii[j]);  // "the radius of one of the particles"
      if (r2 >= contact * contact || r2 == 0.0) continue;
      const double approach = (particles.velocities[i] - particles.velocities[j]).dot(offset);
      if (approach >= 0.0) continue;  // separating pairs do not collide
      const double mi = particles.masses[i];
      const double mj = particles.masses[j];
      dv -= ((1.0 + parameters.restitution) * mj / (mi + mj) * approach / r2) * offset;
    }
    change[i] = dv;
  }
  for (std::size_t i = 0; i < count; ++i) particles.velocities[i] += change[i];
}

}  // namespace biofab::detail
