// Surface tension (off unless a material sets it) follows Akinci, Akinci & Teschner 2013,
// "Versatile surface tension and adhesion for SPH fluids": a cohesion force along the line
// of centres, -gamma m_i m_j C(r) r_ij / r, attractive from 0.273 h to h and repulsive
// closer, and a curvature force -gamma m_ij (n_i - n_j) on the colour-field gradients
// n_i = h sum_j V_j grad W_ij (zero inside the fluid, pointing into it at the surface),
// which pulls a bulge of the surface in and so rounds a drop; each scaled by
// K_ij = 2 rho0 / (rho_i + rho_j). With the pair mass m_ij = 2 m_i m_j / (m_i + m_j)
// (m for equal masses) both are antisymmetric and conserve linear momentum. gamma comes
// from the material's surface tension sigma (below); the drop compresses by its Laplace
// pressure 2 sigma / R over k.
#include "forces/fluid_internal.h"

#include "biofab/forces.h"

#include <cstdint>

namespace biofab::detail {

namespace {

// The coefficient of Akinci et al. is gamma = sigma / (c rho0 h^2): the surface force per
// area of their terms grows with rho0 h^2 at a fixed gamma, so a fixed sigma keeps the
// Laplace pressure 2 sigma / R (and the time a drop takes to round) independent of the
// resolution. c is set from the Laplace pressure k (rho_centre - rho0) of settled drops on
// the scene sampling (jitter 0.25, 300 to 3 000 particles): 0.88 to 1.14 times 2 sigma / R
// at sigma = 0.5 and 1 (tests/biofab/forces/surface_tension_test.cpp checks 300). The particle
// arrangement is part of the surface model: a jittered simple cubic lattice (jitter 0.1)
// reads about 1.3 times 2 sigma / R and a face-centred cubic one 2.5 times.
constexpr double surface_tension_calibration = 5.5;

// Akinci et al. 2013 eq. 2 (support h): (h - r)^3 r^3 on (h/2, h], 2 (h - r)^3 r^3 - h^6/64
// on (0, h/2], times 32 / (pi h^9).
double cohesion_spline(double r, double h) {
  if (r >= h || r <= 0.0) return 0.0;
  const double h3 = h * h * h;
  const double cube = (h - r) * (h - r) * (h - r) * r * r * r;
  const double value = 2.0 * r > h ? cube : 2.0 * cube - h3 * h3 / 64.0;
  return 32.0 / (pi * h3 * h3 * h3) * value;
}

}  // namespace

bool has_surface_tension(const ParticleSystem& particles) {
  for (const Material& material : particles.materials) {
    if (material.surface_tension > 0.0) return true;
  }
  return false;
}

void add_surface_tension(const ParticleSystem& particles, const std::vector<double>& support_radii,
                         const NeighbourTable& pairs, const std::vector<double>& densities, int threads,
                         Vectors& forces) {
  const auto n = static_cast<std::int64_t>(particles.size());
  Vectors normals(particles.size(), Eigen::Vector3d::Zero());
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::int64_t p = 0; p < n; ++p) {
    const auto i = static_cast<std::size_t>(p);
    const Eigen::Vector3d& xi = particles.positions[i];
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
    for (Index slot = pairs.offsets[i]; slot < pairs.offsets[i + 1]; ++slot) {
      const Index j = pairs.indices[slot];
      const double h = 0.5 * (support_radii[i] + support_radii[j]);
      normal += (particles.masses[j] / densities[j]) * spiky_gradient(xi - particles.positions[j], h);
    }
    normals[i] = support_radii[i] * normal;
  }
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::int64_t p = 0; p < n; ++p) {
    const auto i = static_cast<std::size_t>(p);
    const Material& material_i = particles.materials[particles.spheroid[i]];
    const Eigen::Vector3d& xi = particles.positions[i];
    const double mi = particles.masses[i];
    Eigen::Vector3d force = Eigen::Vector3d::Zero();
    for (Index slot = pairs.offsets[i]; slot < pairs.offsets[i + 1]; ++slot) {
      const Index j = pairs.indices[slot];
      const Material& material_j = particles.materials[particles.spheroid[j]];
      const double sigma = 0.5 * (material_i.surface_tension + material_j.surface_tension);
      if (sigma == 0.0) continue;
      const double h = 0.5 * (support_radii[i] + support_radii[j]);
      const Eigen::Vector3d offset = xi - particles.positions[j];
      const double r = offset.norm();
      if (r >= h) continue;
      const double mj = particles.masses[j];
      // gamma K_ij = sigma / (c rho0 h^2) 2 rho0 / (rho_i + rho_j): rho0 cancels.
      const double scale = 2.0 * sigma / (surface_tension_calibration * h * h * (densities[i] + densities[j]));
      Eigen::Vector3d term = (-2.0 * mi * mj / (mi + mj)) * (normals[i] - normals[j]);
      if (r > 0.0) term -= (mi * mj * cohesion_spline(r, h) / r) * offset;
      force += scale * term;
    }
    forces[i] += force;
  }
}

}  // namespace biofab::detail
