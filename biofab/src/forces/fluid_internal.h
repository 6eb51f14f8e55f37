// The fluid terms of Müller et al. 2003 (density, pressure, viscosity) and the surface
// tension of Akinci et al. 2013, over the per-step pairs. Per-particle gathers.
#pragma once

#include "biofab/particles.h"
#include "particles/neighbours_internal.h"

#include <vector>

namespace biofab::detail {

// Fluid terms of Müller et al. 2003 with pair support radius (h_i + h_j) / 2.
void fluid_densities(const ParticleSystem& particles, const std::vector<double>& support_radii,
                     const NeighbourTable& pairs, int threads, std::vector<double>& densities);
// gradient_correction: the kernel gradient correction of Bonet & Lok 1999 on the pressure
// force (EngineSettings::gradient_correction).
void add_fluid_forces(const ParticleSystem& particles, const std::vector<double>& support_radii,
                      const NeighbourTable& pairs, const std::vector<double>& densities,
                      bool gradient_correction, int threads, Vectors& forces);
// Surface tension of Akinci et al. 2013 between fluid particles whose materials have
// surface_tension > 0 (pair coefficient the mean of the two).
bool has_surface_tension(const ParticleSystem& particles);
void add_surface_tension(const ParticleSystem& particles, const std::vector<double>& support_radii,
                         const NeighbourTable& pairs, const std::vector<double>& densities, int threads,
                         Vectors& forces);

}  // namespace biofab::detail
