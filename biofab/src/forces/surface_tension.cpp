// Surface tension (off unless a material sets it) follows Akinci, Akinci & Teschner 2013,
// "Versatile surface tension and adhesion for SPH fluids": a cohesion force along the line
// of centres, -gamma m_i m_j C(r) r_ij / r, attractive from 0.273 h to h and repulsive
// closer, and a curvature force -gamma m_ij (n_i - n_j) on the colour-field gradients
// n_i = h sum_j V_j grad W_ij (zero inside the fluid, pointing into it at the surface),
// which pulls a bulge of the surface in and so rounds a drop; each scaled by
// K_ij = 2 rho0 / (rho_i + rho_j). With the pair mass m_ij = 2 m_i m_j / (m_i + m_j)
// (m for equal masses) both are antisymmetric and conserve linear momentum. gamma comes
// from the material's surface tension sigma (fluid_internal.h); the drop compresses by its Laplace
// pressure 2 sigma / R over k.
#include "forces/fluid_internal.h"

#include "biofab/forces.h"

#include <cmath>
#include <cstdint>

namespace biofab::detail {

bool has_surface_tension(const ParticleSystem& particles) {
  for (const Material& material : particles.materials) {
    if (material.surface_tension > 0.0) return true;
  }
  return false;
}

Vectors surface_normals(const ParticleSystem& particles, const std::vector<double>& support_radii,
                        const NeighbourTable& pairs, const std::vector<double>& densities, int threads) {
  const auto n = static_cast<std::int64_t>(particles.size());
  Vectors normals(particles.size(), Eigen::Vector3d::Zero());
  std::vector<double> volumes(particles.size());  // V_j = m_j / rho_j, a division per particle, not per pair
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::int64_t p = 0; p < n; ++p) {
    volumes[static_cast<std::size_t>(p)] = particles.masses[static_cast<std::size_t>(p)] / densities[static_cast<std::size_t>(p)];
  }
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::int64_t p = 0; p < n; ++p) {
    const auto i = static_cast<std::size_t>(p);
    const Eigen::Vector3d& xi = particles.positions[i];
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
    for (Index slot = pairs.offsets[i]; slot < pairs.offsets[i + 1]; ++slot) {
      const Index j = pairs.indices[slot];
      const double h = 0.5 * (support_radii[i] + support_radii[j]);
      const Eigen::Vector3d offset = xi - particles.positions[j];
      const double r2 = offset.squaredNorm();
      if (r2 >= h * h || r2 == 0.0) continue;
      const double r = std::sqrt(r2);
      const PairKernels kernels(r, h, 1.0 / r);
      normal += (volumes[j] * kernels.spiky_factor()) * offset;
    }
    normals[i] = support_radii[i] * normal;
  }
  return normals;
}

}  // namespace biofab::detail
