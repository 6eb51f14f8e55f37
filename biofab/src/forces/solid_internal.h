// The elastic-plastic solid of Müller et al. 2004 over fixed rest neighbours (plasticity
// of O'Brien et al. 2002, thesis algorithm 2). Every parallel loop is a per-particle
// gather, so results do not depend on the thread count.
#pragma once

#include "biofab/particles.h"
#include "biofab/simulation.h"
#include "forces/terms_internal.h"
#include "particles/neighbours_internal.h"

#include <Eigen/Core>
#include <cstddef>
#include <utility>
#include <vector>

namespace biofab::detail {

using Matrix9d = Eigen::Matrix<double, 9, 9>;
using Vector9d = Eigen::Matrix<double, 9, 1>;

// Elastic-plastic solid of Müller et al. 2004 over fixed rest neighbours.
// F_i = sum_j (x_j - x_i) c_ij^T with c_ij = w_ij A_i^-1 (x0_j - x0_i), which equals
// I + grad u_i of the MLS fit, so dF_i/dx_j = e (x) c_ij and dF_i/dx_i = -e (x) d_i with
// d_i = sum_j c_ij: forces follow exactly from the first Piola-Kirchhoff stress.
class SolidElasticity {
public:
  // Throws fabcore::InputError when a spheroid has fewer particles than `neighbours` or
  // when particles coincide.
  // hourglass: coefficient of the zero-energy-mode penalty (EngineSettings::hourglass_control);
  // order: of the moving-least-squares fit of the gradient (EngineSettings::mls_order).
  void build(const ParticleSystem& particles, int neighbours, RestVolumes rest_volumes, double hourglass,
             int order);

  std::size_t size() const { return support_radii_.size(); }
  Eigen::Matrix3d deformation_gradient(std::size_t i, const Vectors& positions) const;

  // Stresses (volume-weighted first Piola-Kirchhoff P_i) at `positions` and the forces they
  // exert, kept for add_forces(); with Plasticity::Flow the plastic strain flows afterwards (thesis
  // algorithm 2). Returns per-particle energies in `energies` when not null.
  void compute_stresses(const Vectors& positions, Plasticity plasticity, int threads, std::vector<double>* energies);
  // forces[k] += -dU/dx_k from the last compute_stresses().
  void add_forces(Vectors& forces, int threads) const;

  // Hessian of particle i's elastic and volume energy with respect to vec(F_i) (column-major),
  // times v_i, with the current plastic strain, projected to positive semi-definite by
  // clamping negative eigenvalues to zero (Teran et al. 2005). Returns whether a clamp
  // changed it (by more than round-off).
  bool energy_hessian(std::size_t i, const Vectors& positions, Matrix9d& hessian) const;
  // Hessian of particle i's hourglass penalty (quadratic in the positions, so constant):
  // coefficients(a, b) I3 is the block of the nodes a, b of i's neighbourhood, node 0 being
  // i and node a > 0 its rest neighbour a - 1. Empty when the penalty is off.
  Eigen::MatrixXd hourglass_hessian(std::size_t i) const;
  // The plastic flow of compute_stresses(..., Plasticity::Flow) alone.
  void flow_plasticity(const Vectors& positions, int threads);
  // c_ij per neighbour slot and d_i = sum_j c_ij: dF_i/dx_j = e (x) c_ij, dF_i/dx_i = -e (x) d_i.
  const Vectors& mls_weights() const { return weights_; }
  const Vectors& weight_sums() const { return weight_sums_; }

  const std::vector<double>& support_radii() const { return support_radii_; }
  const std::vector<double>& rest_volumes() const { return rest_volumes_; }
  const NeighbourTable& rest_neighbours() const { return neighbours_; }
  const std::vector<Eigen::Matrix3d>& plastic_strains() const { return plastic_strains_; }
  const std::vector<Eigen::Matrix3d>& inverse_stretches() const { return inverse_stretches_; }
  // The plastic state of a checkpoint (sizes checked by the caller).
  void restore_plastic(std::vector<Eigen::Matrix3d> strains, std::vector<Eigen::Matrix3d> inverse_stretches) {
    plastic_strains_ = std::move(strains);
    inverse_stretches_ = std::move(inverse_stretches);
  }
  std::size_t ill_conditioned() const { return ill_conditioned_; }
  // An upper bound on the angular frequency of the hourglass penalty's modes (0 without it),
  // for the explicit time step. Each neighbourhood's penalty is k_n times the complement of a
  // weighted projection of its offsets, so x^T H_n x <= k_n sum_j w_nj |x_j - x_n|^2
  // <= 2 k_n sum_j w_nj (|x_j|^2 + |x_n|^2); summed, x^T K x <= sum_q B_q |x_q|^2 and
  // omega^2 <= max_q B_q / m_q.
  double hourglass_frequency() const { return hourglass_frequency_; }

private:
  // The elastic Green strain 1/2 (A F^T F A - I), A_i the inverse plastic stretch.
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
  // From compute_stresses: per slot (i, j) the force v_i P_i c_ij + k_i w_ij r_ij of i's
  // energy on j (r_ij the offset's hourglass misfit); per particle that on itself.
  Vectors slot_forces_;
  Vectors own_forces_;
  // Per particle with hourglass control: the (pseudo-)inverse of the weighted moment matrix
  // of the quadratic basis of its rest offsets, the fit that decides each misfit.
  std::vector<Matrix9d> quadratic_inverse_;
  // The quadratic basis of a rest offset, scaled by particle i's support radius.
  Vector9d quadratic_basis(std::size_t i, const Eigen::Vector3d& rest_offset) const {
    const Eigen::Vector3d e = rest_offset / support_radii_[i];
    Vector9d basis;
    basis << e.x(), e.y(), e.z(), e.x() * e.x(), e.y() * e.y(), e.z() * e.z(), e.x() * e.y(), e.x() * e.z(),
        e.y() * e.z();
    return basis;
  }
  Vectors weight_sums_;   // d_i
  // Reverse table: the slots (i, j) with j = k are reverse_slots[reverse_offsets[k] ..].
  std::vector<Index> reverse_offsets_;
  std::vector<Index> reverse_slots_;
  std::vector<double> lambda_, mu_, volume_constant_;
  std::vector<double> yield_, plastic_max_, creep_;
  std::vector<Eigen::Matrix3d> plastic_strains_;   // eps_p, the plastic log strain (traceless)
  std::vector<Eigen::Matrix3d> inverse_stretches_;  // A = exp(-eps_p), identity without plastic flow
  std::size_t ill_conditioned_ = 0;
  double hourglass_frequency_ = 0.0;
};

// Cofactor matrix d det(F) / dF.
Eigen::Matrix3d cofactor(const Eigen::Matrix3d& f);

// The norm of the deviator of 1/2 log(C) for a symmetric C from its eigenvalues in closed
// form, without an eigensolver; negative when C is not positive definite or not finite.
double deviatoric_log_norm(const Eigen::Matrix3d& metric);
// An upper bound on it from tr C and |C - tr C / 3 I| alone (infinite where it has none).
double deviatoric_log_bound(const Eigen::Matrix3d& metric);

// One plastic flow update of thesis algorithm 2 (O'Brien et al. 2002) for a particle of
// deformation gradient F, in logarithmic strain: the elastic log strain is
// 1/2 log(A F^T F A), A = exp(-eps_p) the inverse plastic stretch; where the norm of its
// deviator exceeds the yield, creep times the excess flows into the plastic log strain eps_p,
// whose norm is then bounded by `maximum`. eps_p stays traceless, so the plastic stretch
// exp(eps_p) has determinant 1: plastic flow changes the shape, never the volume. Returns
// false (and changes nothing) for an inverted or degenerate F.
bool plastic_flow(const Eigen::Matrix3d& deformation, double yield, double maximum, double creep,
                  Eigen::Matrix3d& plastic_strain, Eigen::Matrix3d& inverse_stretch);

}  // namespace biofab::detail
