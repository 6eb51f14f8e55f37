// The pull of each spheroid toward the other spheroids' centres of mass (thesis 5.1.2, 6.1),
// equal and opposite per pair, spread by mass.
#include "forces/interactions_internal.h"

#include "fabcore/constants.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iterator>

namespace biofab::detail {

void add_attraction(const Attraction& parameters, const ParticleSystem& particles, const InteractionParticles& known,
                    Vectors& forces) {
  const std::size_t spheroids = particles.num_spheroids();
  std::vector<double> mass(spheroids, 0.0), volume(spheroids, 0.0), radius(spheroids, 0.0);
  Vectors centre(spheroids, Eigen::Vector3d::Zero());
  for (std::size_t i = 0; i < particles.size(); ++i) {
    mass[particles.spheroid[i]] += particles.masses[i];
    volume[particles.spheroid[i]] += known.volumes[i];
    centre[particles.spheroid[i]] += particles.masses[i] * particles.positions[i];
  }
  // The gap between spheroids is measured with the radius of the sphere of each one's
  // volume: a length of the body, not of its particles.
  for (std::size_t s = 0; s < spheroids; ++s) {
    if (mass[s] > 0.0) centre[s] /= mass[s];
    radius[s] = std::cbrt(3.0 * volume[s] / (4.0 * fabcore::pi));
  }
  // Acceleration of each spheroid: equal and opposite pair forces along the line of centres.
  Vectors acceleration(spheroids, Eigen::Vector3d::Zero());
  for (std::size_t s = 0; s < spheroids; ++s) {
    for (std::size_t t = s + 1; t < spheroids; ++t) {
      if (!(mass[s] > 0.0 && mass[t] > 0.0)) continue;
      const Eigen::Vector3d line = centre[t] - centre[s];
      const double distance = line.norm();
      if (distance == 0.0 || distance - radius[s] - radius[t] > parameters.range) continue;
      const Eigen::Vector3d pair_force =
          (parameters.strength * mass[s] * mass[t] / (mass[s] + mass[t]) / distance) * line;
      acceleration[s] += pair_force / mass[s];
      acceleration[t] -= pair_force / mass[t];
    }
  }
  for (std::size_t i = 0; i < particles.size(); ++i) {
    forces[i] += particles.masses[i] * acceleration[particles.spheroid[i]];
  }
}

}  // namespace biofab::detail
