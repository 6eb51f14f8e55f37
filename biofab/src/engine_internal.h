// Building blocks of Simulation, one job each: the MLS elastic-plastic solid, the
// per-step neighbour pairs, the fluid terms and the inter-spheroid interactions. Every
// parallel loop is a per-particle gather, so results do not depend on the thread count.
#pragma once

#include "biofab/particle_system.h"
#include "biofab/simulation.h"

#include "fabcore/mesh_data.h"

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace biofab::detail {

using fabcore::Index;
using Vectors = std::vector<Eigen::Vector3d>;
using Matrix9d = Eigen::Matrix<double, 9, 9>;

// Neighbours of particle i are indices[offsets[i] .. offsets[i+1]).
struct NeighbourTable {
  std::vector<Index> offsets;
  std::vector<Index> indices;
  std::size_t count(std::size_t i) const { return offsets[i + 1] - offsets[i]; }
};

// Elastic-plastic solid of Müller et al. 2004 over fixed rest neighbours.
// F_i = sum_j (x_j - x_i) c_ij^T with c_ij = w_ij A_i^-1 (x0_j - x0_i), which equals
// I + grad u_i of the MLS fit, so dF_i/dx_j = e (x) c_ij and dF_i/dx_i = -e (x) d_i with
// d_i = sum_j c_ij: forces follow exactly from the first Piola-Kirchhoff stress.
class SolidElasticity {
public:
  // Throws fabcore::InputError when a spheroid has fewer particles than `neighbours` or
  // when particles coincide.
  // hourglass: coefficient of the zero-energy-mode penalty (EngineSettings::hourglass_control).
  void build(const ParticleSystem& particles, int neighbours, RestVolumes rest_volumes, double hourglass);

  std::size_t size() const { return support_radii_.size(); }
  Eigen::Matrix3d deformation_gradient(std::size_t i, const Vectors& positions) const;

  // Stresses (volume-weighted first Piola-Kirchhoff P_i) at `positions`, kept for
  // add_forces(); with update_plasticity the plastic strain flows afterwards (thesis
  // algorithm 2). Returns per-particle energies in `energies` when not null.
  void compute_stresses(const Vectors& positions, bool include_volume_term, bool update_plasticity,
                        int threads, std::vector<double>* energies);
  // forces[k] += -dU/dx_k from the last compute_stresses().
  void add_forces(Vectors& forces, int threads) const;

  // Hessian of particle i's elastic and volume energy with respect to vec(F_i) (column-major),
  // times v_i, with the current plastic strain, projected to positive semi-definite by
  // clamping negative eigenvalues to zero (Teran et al. 2005). Returns whether a clamp
  // changed it (by more than round-off).
  bool energy_hessian(std::size_t i, const Vectors& positions, bool include_volume_term, Matrix9d& hessian) const;
  // Hessian of particle i's hourglass penalty (quadratic in the positions, so constant):
  // coefficients(a, b) I3 is the block of the nodes a, b of i's neighbourhood, node 0 being
  // i and node a > 0 its rest neighbour a - 1. Empty when the penalty is off.
  Eigen::MatrixXd hourglass_hessian(std::size_t i) const;
  // The plastic flow of compute_stresses(..., update_plasticity = true) alone.
  void flow_plasticity(const Vectors& positions, int threads);
  // c_ij per neighbour slot and d_i = sum_j c_ij: dF_i/dx_j = e (x) c_ij, dF_i/dx_i = -e (x) d_i.
  const Vectors& mls_weights() const { return weights_; }
  const Vectors& weight_sums() const { return weight_sums_; }

  const std::vector<double>& support_radii() const { return support_radii_; }
  const std::vector<double>& rest_volumes() const { return rest_volumes_; }
  const NeighbourTable& rest_neighbours() const { return neighbours_; }
  const std::vector<Eigen::Matrix3d>& plastic_strains() const { return plastic_strains_; }
  std::size_t ill_conditioned() const { return ill_conditioned_; }

private:
  // E_i - E_p,i: the Green strain of F minus the plastic strain.
  Eigen::Matrix3d elastic_strain(std::size_t i, const Eigen::Matrix3d& f) const;
  // St Venant-Kirchhoff second Piola-Kirchhoff stress lambda tr(E) I + 2 mu E of a strain E.
  Eigen::Matrix3d kirchhoff_stress(std::size_t i, const Eigen::Matrix3d& strain) const;

  Vectors rest_positions_;
  std::vector<double> support_radii_;
  std::vector<double> rest_volumes_;
  NeighbourTable neighbours_;
  Vectors weights_;       // c_ij per neighbour slot
  std::vector<double> kernel_weights_;  // w_ij per neighbour slot
  std::vector<double> hourglass_stiffness_;  // per particle, 0 = off
  Vectors residuals_;     // k_i w_ij (x_j - x_i - F_i x0_ij) per slot, from compute_stresses
  Vectors weight_sums_;   // d_i
  // Reverse table: the slots (i, j) with j = k are reverse_slots[reverse_offsets[k] ..].
  std::vector<Index> reverse_offsets_;
  std::vector<Index> reverse_slots_;
  std::vector<Index> slot_owner_;  // i of each slot
  std::vector<double> lambda_, mu_, volume_constant_;
  std::vector<double> yield_, plastic_max_, creep_;
  std::vector<Eigen::Matrix3d> plastic_strains_;
  std::vector<Eigen::Matrix3d> stresses_;  // v_i P_i
  std::size_t ill_conditioned_ = 0;
  bool has_hourglass_ = false;
};

// Cofactor matrix d det(F) / dF.
Eigen::Matrix3d cofactor(const Eigen::Matrix3d& f);

// One plastic flow update of thesis algorithm 2 on the plastic strain of one particle.
void plastic_flow(const Eigen::Matrix3d& elastic_strain, double yield, double maximum, double creep,
                  Eigen::Matrix3d& plastic_strain);

// All particles within `radius` of each particle (itself excluded), nearest first.
NeighbourTable find_pairs(const Vectors& positions, double radius, int threads);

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

// Lennard-Jones between particles of different spheroids (capped, shifted, cut off).
double lennard_jones_potential(const LennardJones& parameters, double r);
double lennard_jones_derivative(const LennardJones& parameters, double r);  // dV/dr
// Adds forces; returns the energy (each pair once) when want_energy.
double add_lennard_jones(const LennardJones& parameters, const ParticleSystem& particles,
                         const Vectors& positions, const NeighbourTable& pairs, int threads,
                         Vectors* forces, bool want_energy);

// Persistent adhesion links between particles of different spheroids.
class AdhesionLinks {
public:
  struct Link {
    Index first;
    Index second;
    double rest_length;
  };
  // Creates links for new contacts, creeps rest lengths, breaks over-stretched links.
  void update(const Adhesion& parameters, const ParticleSystem& particles, const NeighbourTable& pairs);
  double add_forces(const Adhesion& parameters, const Vectors& positions, int threads, Vectors* forces,
                    bool want_energy) const;
  std::size_t size() const { return links_.size(); }

private:
  void rebuild_table(std::size_t particle_count);
  std::vector<Link> links_;  // sorted by (first, second), first < second
  NeighbourTable by_particle_;  // link ids per particle, ascending
};

// Pull toward the other spheroids' centres of mass.
void add_attraction(const Attraction& parameters, const ParticleSystem& particles, Vectors& forces);

// Velocity changes of eq. 4.4 from the velocities before the collisions.
void apply_collisions(const ElasticCollisions& parameters, ParticleSystem& particles,
                      const NeighbourTable& pairs, int threads);

}  // namespace biofab::detail
