// What the interactions between spheroids know of each particle (interactions_internal.h).
#include "forces/interactions_internal.h"

#include "fabcore/constants.h"

#include <cmath>

namespace biofab::detail {

InteractionParticles::InteractionParticles(const ParticleSystem& particles, const std::vector<double>& support_radii)
    : supports(support_radii) {
  const std::size_t n = particles.size();
  volumes.resize(n);
  radii.resize(n);
  moduli.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Material& material = particles.materials[particles.spheroid[i]];
    volumes[i] = particles.masses[i] / material.density;
    radii[i] = std::cbrt(3.0 * volumes[i] / (4.0 * fabcore::pi));
    moduli[i] = lame_lambda(material) + 2.0 * lame_mu(material) + material.volume_constant;
  }
}

}  // namespace biofab::detail
