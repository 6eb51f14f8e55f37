// Fluid terms of Müller et al. 2003 (thesis eqs. 4.2-4.9): poly6 density, the equation of
// state p = k (rho - rho0), the symmetric pressure force with the spiky gradient (eq. 4.6)
// and viscosity with the Laplacian of the viscosity kernel (eq. 4.8). Each pair uses the
// support radius (h_i + h_j) / 2, so both terms are antisymmetric in i and j and conserve
// linear momentum. With the kernel gradient correction of Bonet & Lok 1999 the pressure
// force uses L_i grad W_ij, L_i = (sum_j V_j grad W_ij (x_j - x_i)^T)^-1 (V_j = m_j / rho_j),
// which makes the SPH gradient of a linear pressure field exact; the pair term
// -m_i m_j (p_i / rho_i^2 L_i + p_j / rho_j^2 L_j) grad W_ij stays antisymmetric.
//
// The pressure is clamped at zero, p = k max(rho - rho0, 0) (Becker & Teschner 2007): the
// summation density of a particle near the free surface misses the neighbours beyond it,
// so the plain equation of state reads the surface as under tension and pulls it in (a lone
// spheroid of the thesis fluid at 100 particles shrank by 2.3 % of its radius in 500
// frames, at 400 by 1.1 %, and kept shrinking); what holds the fluid model together is its
// elasticity, not a negative pressure. A material with surface tension keeps the plain
// equation of state: the terms of Akinci et al. 2013 hold a drop only together with that
// pull (with the clamp their curvature term disperses it), so their coefficient is an open
// calibration (src/forces/surface_tension.cpp).
#include "forces/fluid_internal.h"

#include "biofab/forces.h"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace biofab::detail {

void fluid_densities(const ParticleSystem& particles, const std::vector<double>& support_radii,
                     const NeighbourTable& pairs, int threads, std::vector<double>& densities) {
  const auto n = static_cast<std::int64_t>(particles.size());
  densities.resize(particles.size());
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::int64_t p = 0; p < n; ++p) {
    const auto i = static_cast<std::size_t>(p);
    const Eigen::Vector3d& xi = particles.positions[i];
    double density = particles.masses[i] * poly6(0.0, support_radii[i]);
    for (Index slot = pairs.offsets[i]; slot < pairs.offsets[i + 1]; ++slot) {
      const Index j = pairs.indices[slot];
      const double h = 0.5 * (support_radii[i] + support_radii[j]);
      density += particles.masses[j] * poly6((particles.positions[j] - xi).squaredNorm(), h);
    }
    densities[i] = density;
  }
}

namespace {

// det(M) below this fraction of (tr M / 3)^3: the neighbours are (nearly) coplanar.
constexpr double correction_determinant_floor = 1e-3;

// L_i of Bonet & Lok 1999 for every particle (the identity where M_i is near singular).
std::vector<Eigen::Matrix3d> gradient_corrections(const ParticleSystem& particles,
                                                  const std::vector<double>& support_radii,
                                                  const NeighbourTable& pairs,
                                                  const std::vector<double>& densities, int threads) {
  const auto n = static_cast<std::int64_t>(particles.size());
  std::vector<Eigen::Matrix3d> corrections(particles.size());
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::int64_t p = 0; p < n; ++p) {
    const auto i = static_cast<std::size_t>(p);
    const Eigen::Vector3d& xi = particles.positions[i];
    Eigen::Matrix3d moment = Eigen::Matrix3d::Zero();
    for (Index slot = pairs.offsets[i]; slot < pairs.offsets[i + 1]; ++slot) {
      const Index j = pairs.indices[slot];
      const double h = 0.5 * (support_radii[i] + support_radii[j]);
      const Eigen::Vector3d offset = xi - particles.positions[j];
      // grad W_ij (x_j - x_i)^T = |W'| / r offset offset^T: symmetric, positive semi-definite.
      moment -= (particles.masses[j] / densities[j]) * spiky_gradient(offset, h) * offset.transpose();
    }
    // A particle whose neighbours do not span three dimensions (a few isolated ones) keeps
    // the plain gradient.
    const double scale = moment.trace() / 3.0;
    Eigen::Matrix3d inverse = Eigen::Matrix3d::Identity();
    if (scale > 0.0 && moment.determinant() > correction_determinant_floor * scale * scale * scale) {
      inverse = moment.inverse();
    }
    corrections[i] = inverse;
  }
  return corrections;
}

}  // namespace

void add_fluid_forces(const ParticleSystem& particles, const std::vector<double>& support_radii,
                      const NeighbourTable& pairs, const std::vector<double>& densities,
                      bool gradient_correction, const Vectors* normals, int threads, Vectors& forces) {
  const std::size_t count = particles.size();
  // Per particle: p / rho^2, 1 / rho, the viscosity and the surface tension of its material.
  std::vector<double> pressure_over_density2(count), inverse_density(count), viscosity(count), tension(count);
  const auto n = static_cast<std::int64_t>(count);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::int64_t p = 0; p < n; ++p) {
    const auto i = static_cast<std::size_t>(p);
    const Material& material = particles.materials[particles.spheroid[i]];
    const double excess = densities[i] - material.rest_density;
    const double pressure = material.stiffness * (material.surface_tension > 0.0 ? excess : std::max(excess, 0.0));
    pressure_over_density2[i] = pressure / (densities[i] * densities[i]);
    inverse_density[i] = 1.0 / densities[i];
    viscosity[i] = material.viscosity;
    tension[i] = material.surface_tension;
  }
  std::vector<Eigen::Matrix3d> corrections;
  if (gradient_correction) corrections = gradient_corrections(particles, support_radii, pairs, densities, threads);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::int64_t p = 0; p < n; ++p) {
    const auto i = static_cast<std::size_t>(p);
    const Eigen::Vector3d& xi = particles.positions[i];
    const double mi = particles.masses[i];
    Eigen::Vector3d pressure_force = Eigen::Vector3d::Zero();
    Eigen::Vector3d viscous_force = Eigen::Vector3d::Zero();
    Eigen::Vector3d tension_force = Eigen::Vector3d::Zero();
    for (Index slot = pairs.offsets[i]; slot < pairs.offsets[i + 1]; ++slot) {
      const Index j = pairs.indices[slot];
      const double h = 0.5 * (support_radii[i] + support_radii[j]);
      const Eigen::Vector3d offset = xi - particles.positions[j];
      const double r2 = offset.squaredNorm();
      if (r2 >= h * h) continue;
      // Tested on r itself as well: at the rest positions a particle's k-th neighbour lies at
      // exactly its support, and the curvature term of the surface tension does not vanish
      // there.
      const double r = std::sqrt(r2);
      if (r >= h) continue;
      const PairKernels kernels(r, h, r > 0.0 ? 1.0 / r : 0.0);
      const double mj = particles.masses[j];
      // m_i * (-grad p / rho)_i, eq. 4.6.
      const Eigen::Vector3d gradient = kernels.spiky_factor() * offset;
      if (gradient_correction) {
        pressure_force -= (mi * mj) * (pressure_over_density2[i] * (corrections[i] * gradient) +
                                       pressure_over_density2[j] * (corrections[j] * gradient));
      } else {
        pressure_force -= (mi * mj * (pressure_over_density2[i] + pressure_over_density2[j])) * gradient;
      }
      // m_i * (mu / rho_i) laplacian v, eq. 4.8, with the pair viscosity (mu_i + mu_j) / 2.
      const double pair_viscosity = 0.5 * (viscosity[i] + viscosity[j]);
      viscous_force += (pair_viscosity * mi * mj * inverse_density[i] * inverse_density[j] * kernels.viscosity_laplacian()) *
                       (particles.velocities[j] - particles.velocities[i]);
      // Surface tension (surface_tension.cpp): gamma K_ij = sigma / (c rho0 h^2) 2 rho0 /
      // (rho_i + rho_j), rho0 cancelling, times the curvature and cohesion terms.
      if (normals != nullptr) {
        const double sigma = 0.5 * (tension[i] + tension[j]);
        if (sigma == 0.0) continue;
        const double scale = 2.0 * sigma * kernels.inverse_h * kernels.inverse_h /
                             (surface_tension_calibration * (densities[i] + densities[j]));
        Eigen::Vector3d term = (-2.0 * mi * mj / (mi + mj)) * ((*normals)[i] - (*normals)[j]);
        term -= (mi * mj * kernels.cohesion_over_r()) * offset;
        tension_force += scale * term;
      }
    }
    forces[i] += pressure_force + viscous_force + tension_force;
  }
}

}  // namespace biofab::detail
