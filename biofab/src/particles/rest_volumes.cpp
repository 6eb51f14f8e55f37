// Rest volumes of the MLS solid: the kernel density of Müller et al. 2004, rescaled or not,
// or each particle's share of the sampled volume.
#include "particles/rest_volumes_internal.h"

#include "biofab/forces.h"

#include <cstdint>

namespace biofab::detail {

std::vector<double> compute_rest_volumes(const ParticleSystem& particles, const std::vector<double>& support_radii,
                                         const NeighbourTable& neighbours, RestVolumes mode) {
  if (mode == RestVolumes::Sampled) return particles.sampled_volumes();
  const std::size_t n = particles.size();
  std::vector<double> volumes(n, 0.0);
  // Kernel density rho_i = sum_j m_j w_ij, the particle itself included.
  for (std::size_t i = 0; i < n; ++i) {
    const double h = support_radii[i];
    double density = particles.masses[i] * poly6(0.0, h);
    for (Index slot = neighbours.offsets[i]; slot < neighbours.offsets[i + 1]; ++slot) {
      const Index j = neighbours.indices[slot];
      density += particles.masses[j] * poly6((particles.rest_positions[j] - particles.rest_positions[i]).squaredNorm(), h);
    }
    volumes[i] = particles.masses[i] / density;
  }
  if (mode == RestVolumes::Normalised) volumes = scaled_to_sampled_volume(particles, std::move(volumes));
  return volumes;
}

std::vector<double> scaled_to_sampled_volume(const ParticleSystem& particles, std::vector<double> volumes) {
  const std::size_t spheroids = particles.num_spheroids();
  std::vector<double> sum(spheroids, 0.0), sampled(spheroids, 0.0);
  for (std::size_t i = 0; i < volumes.size(); ++i) {
    const std::uint32_t s = particles.spheroid[i];
    sum[s] += volumes[i];
    sampled[s] += particles.masses[i] / particles.materials[s].density;
  }
  for (std::size_t i = 0; i < volumes.size(); ++i) {
    const std::uint32_t s = particles.spheroid[i];
    volumes[i] *= sampled[s] / sum[s];
  }
  return volumes;
}

}  // namespace biofab::detail
