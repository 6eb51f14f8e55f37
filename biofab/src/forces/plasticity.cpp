// Plastic flow of thesis algorithm 2 (O'Brien et al. 2002, as used by Müller et al. 2004) in
// logarithmic strain: the deviatoric part of the elastic log strain beyond the yield gamma1
// flows into the plastic log strain, whose norm is then bounded by gamma2. A traceless
// plastic log strain is an isochoric plastic stretch, so plastic flow keeps the volume
// (additive flow of the Green strain, as in the first releases, does not: its plastic part
// has det(I + 2 eps_p) != 1, and a solid that yields everywhere lost a fifth of its volume).
#include "forces/solid_internal.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace biofab::detail {

bool plastic_flow(const Eigen::Matrix3d& deformation, double yield, double maximum, double creep,
                  Eigen::Matrix3d& plastic_strain, Eigen::Matrix3d& inverse_stretch) {
  const Eigen::Matrix3d metric = inverse_stretch * deformation.transpose() * deformation * inverse_stretch;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> elastic(metric);
  const Eigen::Vector3d stretches = elastic.eigenvalues();
  if (!(stretches.minCoeff() > 0.0) || !stretches.allFinite()) return false;
  const Eigen::Matrix3d logarithm =
      elastic.eigenvectors() * (0.5 * stretches.array().log()).matrix().asDiagonal() * elastic.eigenvectors().transpose();
  const Eigen::Matrix3d deviator = logarithm - (logarithm.trace() / 3.0) * Eigen::Matrix3d::Identity();
  const double norm = deviator.norm();  // Frobenius norm
  if (!(norm > yield) || norm == 0.0) return true;
  plastic_strain += (creep * (norm - yield) / norm) * deviator;
  // Round-off aside the increments are traceless; keep the plastic stretch isochoric exactly.
  plastic_strain -= (plastic_strain.trace() / 3.0) * Eigen::Matrix3d::Identity();
  plastic_strain = 0.5 * (plastic_strain + plastic_strain.transpose()).eval();
  const double plastic_norm = plastic_strain.norm();
  if (plastic_norm > maximum) plastic_strain *= maximum / plastic_norm;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> plastic(plastic_strain);
  inverse_stretch = plastic.eigenvectors() * (-plastic.eigenvalues().array()).exp().matrix().asDiagonal() *
                    plastic.eigenvectors().transpose();
  return true;
}

}  // namespace biofab::detail
