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
#include <limits>

namespace biofab::detail {

namespace {

// Relative margin below the yield within which the closed form defers to the eigensolver.
constexpr double closed_form_margin = 1e-6;

// C = q I + (C - q I) with q = tr C / 3 and p = |C - q I| / sqrt(6), which the bound and
// the closed form both start from.
struct Spread {
  double q, p;
  Eigen::Matrix3d shifted;
};

Spread spread_of(const Eigen::Matrix3d& c) {
  Spread s;
  s.q = c.trace() / 3.0;
  s.shifted = c - s.q * Eigen::Matrix3d::Identity();
  s.p = std::sqrt(s.shifted.squaredNorm() / 6.0);
  return s;
}

// The eigenvalues s_k of C lie within 2p of q, the log's differences obey
// |log s_a - log s_b| <= |s_a - s_b| / min s, and sum_{a<b} (s_a - s_b)^2 = 18 p^2, so the
// deviator's norm sqrt(sum_{a<b} (l_a - l_b)^2 / 3) is at most sqrt(3/2) p / (q - 2p):
// tight for small strains, and free of transcendental functions.
double bound_of(const Spread& s) {
  if (!(s.q > 2.0 * s.p)) return std::numeric_limits<double>::infinity();  // also NaN
  return std::sqrt(1.5) * s.p / (s.q - 2.0 * s.p);
}

// Smith 1961: C = q I + p B with tr B = 0 and tr B^2 = 6 has the eigenvalues q + p beta,
// beta = 2 cos of a third of acos(det B / 2) and of its shifts by 2 pi / 3. The log strain
// relative to q comes from log1p, so a metric near the identity keeps its small deviator to
// full precision; where two eigenvalues nearly coincide the acos is flat and the norm is
// good to about 1e-8 relative.
double norm_of(const Spread& s) {
  if (!(s.q > 0.0) || !std::isfinite(s.p)) return -1.0;
  if (s.p == 0.0) return 0.0;
  const double half_det = 0.5 * (s.shifted / s.p).determinant();
  const double angle = std::acos(std::clamp(half_det, -1.0, 1.0)) / 3.0;
  constexpr double third_turn = 2.0943951023931954923;  // 2 pi / 3
  const double largest = 2.0 * std::cos(angle), smallest = 2.0 * std::cos(angle + third_turn);
  const double relative = s.p / s.q;
  if (!(1.0 + relative * smallest > 0.0)) return -1.0;
  const double l0 = 0.5 * std::log1p(relative * largest), l2 = 0.5 * std::log1p(relative * smallest);
  const double l1 = 0.5 * std::log1p(relative * (-largest - smallest));
  const double mean = (l0 + l1 + l2) / 3.0;
  return std::sqrt((l0 - mean) * (l0 - mean) + (l1 - mean) * (l1 - mean) + (l2 - mean) * (l2 - mean));
}

}  // namespace

double deviatoric_log_bound(const Eigen::Matrix3d& c) { return bound_of(spread_of(c)); }
double deviatoric_log_norm(const Eigen::Matrix3d& c) { return norm_of(spread_of(c)); }

bool plastic_flow(const Eigen::Matrix3d& deformation, double yield, double maximum, double creep,
                  Eigen::Matrix3d& plastic_strain, Eigen::Matrix3d& inverse_stretch) {
  const Eigen::Matrix3d metric = inverse_stretch * deformation.transpose() * deformation * inverse_stretch;
  // Most particles stay below the yield in most steps: a bound, then the closed-form
  // eigenvalues decide that without the iterative eigensolver (a fifth of a solid's step
  // before), which runs only where the strain may flow.
  const double below = yield * (1.0 - closed_form_margin);
  const Spread spread = spread_of(metric);
  if (bound_of(spread) < below) return true;
  const double estimate = norm_of(spread);
  if (estimate >= 0.0 && estimate < below) return true;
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
