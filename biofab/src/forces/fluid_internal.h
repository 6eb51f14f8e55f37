// The fluid terms of Müller et al. 2003 (density, pressure, viscosity) and the surface
// tension of Akinci et al. 2013, over the per-step pairs. Per-particle gathers.
#pragma once

#include "biofab/forces.h"
#include "biofab/particles.h"
#include "particles/neighbours_internal.h"

#include <vector>

namespace biofab::detail {

// Fluid terms of Müller et al. 2003 with pair support radius (h_i + h_j) / 2.
void fluid_densities(const ParticleSystem& particles, const std::vector<double>& support_radii,
                     const NeighbourTable& pairs, int threads, std::vector<double>& densities);
// The pressure and viscosity forces; with `normals` (surface_normals) also the surface
// tension's, in the same pass over the pairs. gradient_correction: the kernel gradient
// correction of Bonet & Lok 1999 on the pressure force (EngineSettings::gradient_correction).
void add_fluid_forces(const ParticleSystem& particles, const std::vector<double>& support_radii,
                      const NeighbourTable& pairs, const std::vector<double>& densities,
                      bool gradient_correction, const Vectors* normals, int threads, Vectors& forces);
// Surface tension of Akinci et al. 2013 between fluid particles whose materials have
// surface_tension > 0 (pair coefficient the mean of the two).
bool has_surface_tension(const ParticleSystem& particles);
// Its colour-field gradients n_i = h_i sum_j V_j grad W_ij (zero inside the fluid, pointing
// into it at the surface).
Vectors surface_normals(const ParticleSystem& particles, const std::vector<double>& support_radii,
                        const NeighbourTable& pairs, const std::vector<double>& densities, int threads);

// The coefficient of Akinci et al. is gamma = sigma / (c rho0 h^2): the surface force per
// area of their terms grows with rho0 h^2 at a fixed gamma, so a fixed sigma keeps the
// Laplace pressure 2 sigma / R (and the time a drop takes to round) independent of the
// resolution. c is set from the Laplace pressure k (rho_centre - rho0) of settled drops on
// the scene sampling (jitter 0.25, 300 to 3 000 particles): 0.88 to 1.14 times 2 sigma / R
// at sigma = 0.5 and 1 (tests/biofab/forces/surface_tension_test.cpp checks 300). The particle
// arrangement is part of the surface model: a jittered simple cubic lattice (jitter 0.1)
// reads about 1.3 times 2 sigma / R and a face-centred cubic one 2.5 times.
constexpr double surface_tension_calibration = 5.5;

// The kernels of one pair at distance r < h from 1 / h, with one division: the spiky
// gradient's factor (grad W = factor offset), the viscosity Laplacian and Akinci et al.'s
// cohesion spline over r (2013 eq. 2: (h - r)^3 r^3 on (h/2, h], 2 (h - r)^3 r^3 - h^6/64 on
// (0, h/2], times 32 / (pi h^9)).
struct PairKernels {
  PairKernels(double r, double h, double inverse_r) : r(r), h(h), inverse_r(inverse_r) {
    inverse_h = 1.0 / h;
    const double inverse_h2 = inverse_h * inverse_h;
    inverse_h6 = inverse_h2 * inverse_h2 * inverse_h2;
    difference = h - r;
  }
  // grad W_spiky = spiky_factor() offset, zero at r = 0.
  double spiky_factor() const { return r > 0.0 ? -45.0 / pi * inverse_h6 * difference * difference * inverse_r : 0.0; }
  double viscosity_laplacian() const { return 45.0 / pi * inverse_h6 * difference; }
  double cohesion_over_r() const {
    if (!(r > 0.0)) return 0.0;
    const double cube = difference * difference * difference * r * r * r;
    const double h3 = h * h * h;
    const double value = 2.0 * r > h ? cube : 2.0 * cube - h3 * h3 / 64.0;
    return 32.0 / pi * inverse_h6 * inverse_h * inverse_h * inverse_h * value * inverse_r;
  }
  double r, h, inverse_r, inverse_h, inverse_h6, difference;
};

}  // namespace biofab::detail
