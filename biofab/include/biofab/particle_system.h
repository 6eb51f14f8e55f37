// The particles of a scene as a structure of arrays: current and rest positions,
// velocities, masses, the spheroid each particle belongs to and one material per spheroid.
// A scene builds it with add_spheroid(); Simulation takes it over and evolves it.
#pragma once

#include "biofab/material.h"

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace biofab {

struct ParticleSystem {
  std::vector<Eigen::Vector3d> positions;
  std::vector<Eigen::Vector3d> velocities;      // empty means all zero
  std::vector<Eigen::Vector3d> rest_positions;  // empty means equal to positions
  std::vector<double> masses;
  // Rest volume v_i of each particle. Filled by Simulation as EngineSettings::rest_volumes
  // says (by default the kernel density of Müller et al. 2004, v_i = m_i / rho_i);
  // whatever is here before is replaced.
  std::vector<double> rest_volumes;
  std::vector<std::uint32_t> spheroid;  // spheroid id per particle, indexes `materials`
  std::vector<Material> materials;      // one per spheroid

  std::size_t size() const { return positions.size(); }
  std::size_t num_spheroids() const { return materials.size(); }

  // Appends the particles of one spheroid sampled at `points` (rest shape = points, at rest).
  // `volume` is the volume of the whole spheroid (e.g. 4/3 pi r^3): every particle gets the
  // mass material.density * volume / points.size(). Returns the new spheroid id.
  // Throws fabcore::InputError when points is empty or volume is not positive.
  std::uint32_t add_spheroid(const std::vector<Eigen::Vector3d>& points, const Material& material,
                             double volume);

  // Throws fabcore::InputError when the arrays disagree in size, a spheroid id has no
  // material, a mass is not positive or a value is not finite. Fills empty velocities
  // and rest positions.
  void validate_and_complete();
};

}  // namespace biofab
