// Building and checking the particle arrays of a scene.
#include "biofab/particles.h"

#include "fabcore/error.h"

#include <cmath>
#include <string>

namespace biofab {

std::vector<double> ParticleSystem::sampled_volumes() const {
  std::vector<double> volumes(size());
  for (std::size_t i = 0; i < size(); ++i) volumes[i] = masses[i] / materials[spheroid[i]].density;
  return volumes;
}

std::uint32_t ParticleSystem::add_spheroid(const std::vector<Eigen::Vector3d>& points,
                                           const Material& material, double volume) {
  const std::string where = "spheroid " + std::to_string(materials.size());
  if (points.empty()) throw fabcore::InputError(where + ": has no particles; give it a radius and spacing that sample at least one point");
  if (!(std::isfinite(volume) && volume > 0.0)) {
    throw fabcore::InputError(where + ": volume must be a finite number > 0");
  }
  validate(material, where + ".material");
  const auto id = static_cast<std::uint32_t>(materials.size());
  materials.push_back(material);
  const double mass = material.density * volume / static_cast<double>(points.size());
  // Bring the optional arrays to full length before appending, so they stay parallel.
  velocities.resize(positions.size(), Eigen::Vector3d::Zero());
  if (rest_positions.size() != positions.size()) rest_positions = positions;
  for (const Eigen::Vector3d& point : points) {
    positions.push_back(point);
    rest_positions.push_back(point);
    velocities.push_back(Eigen::Vector3d::Zero());
    masses.push_back(mass);
    spheroid.push_back(id);
  }
  rest_volumes.clear();
  return id;
}

void ParticleSystem::validate_and_complete() {
  const std::size_t n = positions.size();
  if (n == 0) throw fabcore::InputError("particles: the scene has no particles");
  if (velocities.empty()) velocities.assign(n, Eigen::Vector3d::Zero());
  if (rest_positions.empty()) rest_positions = positions;
  if (velocities.size() != n || rest_positions.size() != n || masses.size() != n ||
      spheroid.size() != n) {
    throw fabcore::InputError("particles: positions, velocities, rest positions, masses and spheroid ids must have one entry per particle");
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::string where = "particle " + std::to_string(i);
    if (!positions[i].allFinite() || !rest_positions[i].allFinite() || !velocities[i].allFinite()) {
      throw fabcore::InputError(where + ": position, rest position or velocity is not finite");
    }
    if (!(std::isfinite(masses[i]) && masses[i] > 0.0)) {
      throw fabcore::InputError(where + ": mass must be a finite number > 0");
    }
    if (spheroid[i] >= materials.size()) {
      throw fabcore::InputError(where + ": spheroid id " + std::to_string(spheroid[i]) + " has no material");
    }
  }
  for (std::size_t s = 0; s < materials.size(); ++s) {
    validate(materials[s], "spheroid " + std::to_string(s) + ".material");
  }
}

}  // namespace biofab
