// Rest volumes of the MLS solid particles, the weights of their strain energy
// (EngineSettings::rest_volumes).
#pragma once

#include "biofab/simulation.h"
#include "particles/neighbours_internal.h"

#include <vector>

namespace biofab::detail {

// One volume per particle from the rest positions, the support radii and the rest
// neighbours (self excluded) of `particles`.
std::vector<double> compute_rest_volumes(const ParticleSystem& particles, const std::vector<double>& support_radii,
                                         const NeighbourTable& neighbours, RestVolumes mode);

// `volumes` scaled per spheroid to sum to its sampled volume, sum m_i / density.
std::vector<double> scaled_to_sampled_volume(const ParticleSystem& particles, std::vector<double> volumes);

}  // namespace biofab::detail
