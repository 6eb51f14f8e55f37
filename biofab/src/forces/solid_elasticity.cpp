// MLS elastic-plastic solid of Müller et al. 2004: support radii, rest neighbours, rest
// volumes, MLS weights, and stresses and forces as the exact gradient of the strain and
// volume energy (DESIGN.md section 7: eq. 3.3 of the thesis is replaced by the derivation).
#include "forces/solid_internal.h"
#include "particles/rest_volumes_internal.h"

#include "biofab/forces.h"
#include "fabcore/error.h"
#include "fabcore/kd_tree.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

namespace biofab::detail {

namespace {

// Eigenvalue ratio below which the moment matrix counts as singular: the neighbours are
// (nearly) coplanar or collinear and the MLS gradient is undetermined in some direction.
constexpr double ill_conditioned_ratio = 1e-6;

// The largest gain of the quadratic MLS gradient over the linear one (see build): a
// particle's elastic frequency grows with the square root of its gradient's gain, so this
// keeps the stiffest particle-scale mode within twice the linear fit's, inside the acoustic
// time step limit.
constexpr double largest_gradient_gain = 4.0;

struct MomentInverse {
  Eigen::Matrix3d inverse;
  bool well_conditioned;
};

MomentInverse invert_moment(const Eigen::Matrix3d& moment) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(moment);
  const Eigen::Vector3d values = solver.eigenvalues();  // ascending
  const double largest = values(2);
  MomentInverse result{Eigen::Matrix3d::Zero(), largest > 0.0 && values(0) > ill_conditioned_ratio * largest};
  if (largest <= 0.0) return result;
  // Pseudo-inverse: directions without support get no gradient (and no stiffness).
  Eigen::Vector3d inverse_values = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) {
    if (values(k) > ill_conditioned_ratio * largest) inverse_values(k) = 1.0 / values(k);
  }
  result.inverse = solver.eigenvectors() * inverse_values.asDiagonal() * solver.eigenvectors().transpose();
  return result;
}

// Pseudo-inverse of the quadratic fit's moment matrix: basis directions that the rest
// offsets do not span (neighbours on a plane or on a sphere, where a quadratic and a linear
// function agree) are left out of the fit. `full_rank` tells whether none was.
Matrix9d pseudo_inverse(const Matrix9d& moment, bool& full_rank) {
  const Eigen::SelfAdjointEigenSolver<Matrix9d> solver(moment);
  const Vector9d values = solver.eigenvalues();  // ascending
  const double largest = values(8);
  Vector9d inverse_values = Vector9d::Zero();
  full_rank = largest > 0.0;
  if (largest > 0.0) {
    for (int k = 0; k < 9; ++k) {
      if (values(k) > 1e-9 * largest) inverse_values(k) = 1.0 / values(k);
      else full_rank = false;
    }
  }
  return solver.eigenvectors() * inverse_values.asDiagonal() * solver.eigenvectors().transpose();
}

}  // namespace

Eigen::Matrix3d cofactor(const Eigen::Matrix3d& f) {
  Eigen::Matrix3d result;
  result.col(0) = f.col(1).cross(f.col(2));
  result.col(1) = f.col(2).cross(f.col(0));
  result.col(2) = f.col(0).cross(f.col(1));
  return result;
}

void SolidElasticity::build(const ParticleSystem& particles, int neighbours, RestVolumes rest_volumes,
                            double hourglass, int order) {
  const std::size_t n = particles.size();
  const std::size_t spheroids = particles.num_spheroids();
  std::vector<std::vector<Index>> members(spheroids);
  for (std::size_t i = 0; i < n; ++i) members[particles.spheroid[i]].push_back(static_cast<Index>(i));

  support_radii_.assign(n, 0.0);
  std::vector<std::vector<Index>> lists(n);
  std::vector<Vectors> list_weights(n);
  ill_conditioned_ = 0;
  const auto k = static_cast<std::size_t>(neighbours);

  for (std::size_t s = 0; s < spheroids; ++s) {
    const std::vector<Index>& member = members[s];
    if (member.empty()) continue;
    if (member.size() < k) {
      // A lone particle (or a handful) has no neighbourhood to fit a deformation gradient to,
      // so it is refused rather than moved rigidly.
      throw fabcore::InputError("spheroid " + std::to_string(s) + ": has " + std::to_string(member.size()) +
                                (member.size() == 1 ? " particle" : " particles") + ", fewer than the " +
                                std::to_string(k) + " that each support radius needs (its " + std::to_string(k) +
                                " nearest, itself included); sample it more finely or lower `neighbours` (at least 4)");
    }
    Vectors points(member.size());
    for (std::size_t a = 0; a < member.size(); ++a) points[a] = particles.rest_positions[member[a]];
    const fabcore::KdTree tree(points);
    std::vector<fabcore::Neighbour> found;
    for (std::size_t a = 0; a < member.size(); ++a) {
      const Index i = member[a];
      const Eigen::Vector3d& centre = points[a];
      bool well_conditioned = false;
      Eigen::Matrix3d inverse = Eigen::Matrix3d::Zero();
      // First the thesis' k nearest; if they are (nearly) coplanar, twice as many.
      for (std::size_t attempt = 0; attempt < 2 && !well_conditioned; ++attempt) {
        const std::size_t count = std::min(member.size(), attempt == 0 ? k : 2 * k);
        tree.knn(centre, count, found);
        const double radius = std::sqrt(found.back().squared_distance);
        if (!(radius > 0.0)) {
          throw fabcore::InputError("spheroid " + std::to_string(s) + ": particle " + std::to_string(i) +
                                    " coincides with its " + std::to_string(count - 1) +
                                    " nearest neighbours; remove duplicate points");
        }
        support_radii_[i] = radius;
        tree.radius_search(centre, radius, found);
        lists[i].clear();
        Eigen::Matrix3d moment = Eigen::Matrix3d::Zero();
        for (const fabcore::Neighbour& neighbour : found) {
          const Index j = member[neighbour.index];
          if (j == i || neighbour.squared_distance >= radius * radius) continue;
          const Eigen::Vector3d offset = particles.rest_positions[j] - particles.rest_positions[i];
          moment += poly6(neighbour.squared_distance, radius) * offset * offset.transpose();
          lists[i].push_back(j);
        }
        const MomentInverse result = invert_moment(moment);
        inverse = result.inverse;
        well_conditioned = result.well_conditioned;
      }
      if (!well_conditioned) ++ill_conditioned_;
      list_weights[i].clear();
      for (Index j : lists[i]) {
        const Eigen::Vector3d offset = particles.rest_positions[j] - particles.rest_positions[i];
        const double w = poly6(offset.squaredNorm(), support_radii_[i]);
        list_weights[i].push_back(w * (inverse * offset));
      }
    }
  }

  // Neighbour table, MLS weight vectors and their sums.
  neighbours_.offsets.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) neighbours_.offsets[i + 1] = neighbours_.offsets[i] + static_cast<Index>(lists[i].size());
  neighbours_.indices.resize(neighbours_.offsets[n]);
  weights_.resize(neighbours_.offsets[n]);
  kernel_weights_.resize(neighbours_.offsets[n]);
  weight_sums_.assign(n, Eigen::Vector3d::Zero());
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t a = 0; a < lists[i].size(); ++a) {
      const Index slot = neighbours_.offsets[i] + static_cast<Index>(a);
      neighbours_.indices[slot] = lists[i][a];
      weights_[slot] = list_weights[i][a];
      kernel_weights_[slot] = poly6((particles.rest_positions[lists[i][a]] - particles.rest_positions[i]).squaredNorm(),
                                    support_radii_[i]);
      weight_sums_[i] += list_weights[i][a];
    }
  }
  // The quadratic fit of each neighbourhood's offsets: the misfit the hourglass penalty
  // measures and, with order 2, the gradient. Its linear part is the gradient at x_i exact to
  // second order: the linear fit anchored at x_i sees a quadratic field's gradient at the
  // centroid of the neighbourhood, which on a one-sided surface neighbourhood lies inside the
  // body (a bent beam 4 particles thick came out 46 % soft with 30 neighbours).
  quadratic_inverse_.clear();
  std::vector<char> full_rank(n, 0);
  if (hourglass > 0.0 || order == 2) {
    quadratic_inverse_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      Matrix9d moment = Matrix9d::Zero();
      for (Index slot = neighbours_.offsets[i]; slot < neighbours_.offsets[i + 1]; ++slot) {
        const Vector9d basis =
            quadratic_basis(i, particles.rest_positions[neighbours_.indices[slot]] - particles.rest_positions[i]);
        moment.noalias() += kernel_weights_[slot] * basis * basis.transpose();
      }
      bool rank = false;
      quadratic_inverse_[i] = pseudo_inverse(moment, rank);
      full_rank[i] = rank ? 1 : 0;
    }
  }
  if (order == 2) {
    Vectors quadratic;
    for (std::size_t i = 0; i < n; ++i) {
      // Where the quadratic basis is degenerate on the neighbourhood its linear part is not
      // determined by the offsets, and the linear fit (exact for linear fields) stays.
      if (!full_rank[i]) continue;
      const Index first = neighbours_.offsets[i], end = neighbours_.offsets[i + 1];
      quadratic.assign(end - first, Eigen::Vector3d::Zero());
      Eigen::Vector3d quadratic_sum = Eigen::Vector3d::Zero();
      for (Index slot = first; slot < end; ++slot) {
        const Vector9d basis =
            quadratic_basis(i, particles.rest_positions[neighbours_.indices[slot]] - particles.rest_positions[i]);
        quadratic[slot - first] = (kernel_weights_[slot] / support_radii_[i]) * (quadratic_inverse_[i] * basis).head<3>();
        quadratic_sum += quadratic[slot - first];
      }
      // The gain |G|^2 of the gradient operator G (the weights of the neighbours and, with
      // the minus sign of their sum, of the particle itself) sets the particle's elastic
      // frequency. Where the quadratic fit's gain exceeds the linear fit's by more than
      // largest_gradient_gain (a one-sided surface neighbourhood extrapolates), the weights
      // are the blend w = w_lin + a (w_quad - w_lin) with the largest a in [0, 1] that keeps
      // the gain within it. Every blend is exact for linear fields.
      double linear_gain = weight_sums_[i].squaredNorm();
      double cross = weight_sums_[i].dot(quadratic_sum - weight_sums_[i]);
      double difference_gain = (quadratic_sum - weight_sums_[i]).squaredNorm();
      for (Index slot = first; slot < end; ++slot) {
        const Eigen::Vector3d d = quadratic[slot - first] - weights_[slot];
        linear_gain += weights_[slot].squaredNorm();
        cross += weights_[slot].dot(d);
        difference_gain += d.squaredNorm();
      }
      const double limit = largest_gradient_gain * linear_gain;
      double share = 1.0;
      if (linear_gain + 2.0 * cross + difference_gain > limit && difference_gain > 0.0) {
        share = (-cross + std::sqrt(cross * cross + difference_gain * (limit - linear_gain))) / difference_gain;
        share = std::clamp(share, 0.0, 1.0);
      }
      weight_sums_[i].setZero();
      for (Index slot = first; slot < end; ++slot) {
        weights_[slot] += share * (quadratic[slot - first] - weights_[slot]);
        weight_sums_[i] += weights_[slot];
      }
    }
  }
  // Reverse table by counting sort, slots in increasing owner order.
  reverse_offsets_.assign(n + 1, 0);
  for (Index j : neighbours_.indices) ++reverse_offsets_[j + 1];
  for (std::size_t k2 = 0; k2 < n; ++k2) reverse_offsets_[k2 + 1] += reverse_offsets_[k2];
  reverse_slots_.resize(neighbours_.indices.size());
  std::vector<Index> fill(reverse_offsets_.begin(), reverse_offsets_.end() - 1);
  for (Index slot = 0; slot < neighbours_.indices.size(); ++slot) {
    reverse_slots_[fill[neighbours_.indices[slot]]++] = slot;
  }

  rest_volumes_ = compute_rest_volumes(particles, support_radii_, neighbours_, rest_volumes);

  lambda_.resize(n);
  mu_.resize(n);
  volume_constant_.resize(n);
  yield_.resize(n);
  plastic_max_.resize(n);
  creep_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Material& material = particles.materials[particles.spheroid[i]];
    lambda_[i] = lame_lambda(material);
    mu_[i] = lame_mu(material);
    volume_constant_[i] = material.volume_constant;
    yield_[i] = material.elastic_limit;
    plastic_max_[i] = material.plastic_limit;
    creep_[i] = material.plastic_creep;
  }
  // Hourglass stiffness k_i = c E_i v_i / sum_j w_ij |x0_ij|^2, so that the penalty
  // energy 1/2 k_i sum_j w_ij |residual_ij|^2 is c times E v (residual / length)^2.
  hourglass_stiffness_.assign(n, 0.0);
  if (hourglass > 0.0) {
    for (std::size_t i = 0; i < n; ++i) {
      double moment_trace = 0.0;
      for (Index slot = neighbours_.offsets[i]; slot < neighbours_.offsets[i + 1]; ++slot) {
        const Index j = neighbours_.indices[slot];
        moment_trace += kernel_weights_[slot] * (particles.rest_positions[j] - particles.rest_positions[i]).squaredNorm();
      }
      const double modulus = particles.materials[particles.spheroid[i]].young_modulus;
      if (moment_trace > 0.0) hourglass_stiffness_[i] = hourglass * modulus * rest_volumes_[i] / moment_trace;
    }
  }
  slot_forces_.assign(neighbours_.indices.size(), Eigen::Vector3d::Zero());
  hourglass_frequency_ = 0.0;
  if (hourglass > 0.0) {
    std::vector<double> bound(n, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      for (Index slot = neighbours_.offsets[i]; slot < neighbours_.offsets[i + 1]; ++slot) {
        const double share = 2.0 * hourglass_stiffness_[i] * kernel_weights_[slot];
        bound[i] += share;
        bound[neighbours_.indices[slot]] += share;
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      hourglass_frequency_ = std::max(hourglass_frequency_, std::sqrt(bound[i] / particles.masses[i]));
    }
  }
  rest_positions_ = particles.rest_positions;
  plastic_strains_.assign(n, Eigen::Matrix3d::Zero());
  inverse_stretches_.assign(n, Eigen::Matrix3d::Identity());
  own_forces_.assign(n, Eigen::Vector3d::Zero());
}

Eigen::Matrix3d SolidElasticity::deformation_gradient(std::size_t i, const Vectors& positions) const {
  // F = I + grad u from displacements rather than sum (x_j - x_i) c_ij^T: the two agree
  // when A_i is invertible, and with a pseudo-inverse the rest shape still has F = I.
  Eigen::Matrix3d f = Eigen::Matrix3d::Identity();
  const Eigen::Vector3d ui = positions[i] - rest_positions_[i];
  for (Index slot = neighbours_.offsets[i]; slot < neighbours_.offsets[i + 1]; ++slot) {
    const Index j = neighbours_.indices[slot];
    f.noalias() += (positions[j] - rest_positions_[j] - ui) * weights_[slot].transpose();
  }
  return f;
}

Eigen::Matrix3d SolidElasticity::elastic_strain(std::size_t i, const Eigen::Matrix3d& f) const {
  const Eigen::Matrix3d& a = inverse_stretches_[i];
  return 0.5 * (a * f.transpose() * f * a - Eigen::Matrix3d::Identity());
}

Eigen::Matrix3d SolidElasticity::kirchhoff_stress(std::size_t i, const Eigen::Matrix3d& strain) const {
  return lambda_[i] * strain.trace() * Eigen::Matrix3d::Identity() + 2.0 * mu_[i] * strain;
}

void SolidElasticity::compute_stresses(const Vectors& positions, Plasticity plasticity, int threads,
                                       std::vector<double>* energies) {
  const bool flow = plasticity == Plasticity::Flow;
  const auto n = static_cast<std::int64_t>(size());
  if (energies != nullptr) energies->assign(size(), 0.0);
#pragma omp parallel num_threads(threads)
  {
    // Per neighbourhood, gathered once: the relative displacements u_j - u_i and, with the
    // hourglass penalty, the quadratic basis of the rest offsets.
    std::vector<Eigen::Vector3d> relative;
    std::vector<Vector9d> basis;
#pragma omp for schedule(static)
    for (std::int64_t p = 0; p < n; ++p) {
      const auto i = static_cast<std::size_t>(p);
      const Index first = neighbours_.offsets[i], end = neighbours_.offsets[i + 1];
      const bool penalised = hourglass_stiffness_[i] > 0.0;
      relative.resize(end - first);
      if (penalised) basis.resize(end - first);
      // F = I + grad u as deformation_gradient() sums it, in the same order.
      const Eigen::Vector3d ui = positions[i] - rest_positions_[i];
      Eigen::Matrix3d f = Eigen::Matrix3d::Identity();
      Eigen::Matrix<double, 9, 3> moments = Eigen::Matrix<double, 9, 3>::Zero();
      for (Index slot = first; slot < end; ++slot) {
        const Index j = neighbours_.indices[slot];
        const Eigen::Vector3d y = positions[j] - rest_positions_[j] - ui;
        f.noalias() += y * weights_[slot].transpose();
        relative[slot - first] = y;
        if (penalised) {
          const Vector9d b = quadratic_basis(i, rest_positions_[j] - rest_positions_[i]);
          basis[slot - first] = b;
          moments.noalias() += (kernel_weights_[slot] * b) * y.transpose();
        }
      }
      const Eigen::Matrix3d elastic = elastic_strain(i, f);
      const Eigen::Matrix3d sigma = kirchhoff_stress(i, elastic);
      // P = dpsi/dF of psi(E_e) with E_e = 1/2 (A F^T F A - I): F A S A.
      const Eigen::Matrix3d& a = inverse_stretches_[i];
      Eigen::Matrix3d piola = f * (a * sigma * a);
      double energy = 0.5 * (elastic.cwiseProduct(sigma)).sum();
      if (volume_constant_[i] > 0.0) {
        const double excess = f.determinant() - 1.0;
        piola += volume_constant_[i] * excess * cofactor(f);
        energy += 0.5 * volume_constant_[i] * excess * excess;
      }
      // The forces of this particle's energy, v_i P_i c_ij on each neighbour j (its slot) and
      // -v_i P_i d_i on itself, with the hourglass misfits' k_i w_ij r_ij; add_forces gathers
      // them per particle.
      const Eigen::Matrix3d stress = rest_volumes_[i] * piola;
      Eigen::Vector3d own = stress * weight_sums_[i];
      // Zero-energy (hourglass) modes of nodal integration: penalise the part of each
      // neighbour offset that no smooth field explains (after Ganzenmüller 2015, who fits a
      // linear field; fitting a quadratic one leaves bending, whose offsets a linear fit
      // misses at the scale of the support, without a spurious stiffness). The fit is the
      // weighted least squares of the offsets, so the derivative through it vanishes and the
      // exact gradient needs only the misfits. The fit of the relative displacements
      // u_j - u_i has the same misfit as the offsets' (the fit reproduces the rest offsets, a
      // linear field), exactly zero at rest.
      if (penalised) {
        const double stiffness = hourglass_stiffness_[i];
        const Eigen::Matrix<double, 9, 3> fit = quadratic_inverse_[i] * moments;
        double penalty = 0.0;
        for (Index slot = first; slot < end; ++slot) {
          const Eigen::Vector3d residual = relative[slot - first] - fit.transpose() * basis[slot - first];
          penalty += kernel_weights_[slot] * residual.squaredNorm();
          const Eigen::Vector3d misfit_force = (stiffness * kernel_weights_[slot]) * residual;
          own += misfit_force;
          slot_forces_[slot] = stress * weights_[slot] + misfit_force;
        }
        energy += 0.5 * stiffness * penalty / rest_volumes_[i];
      } else {
        for (Index slot = first; slot < end; ++slot) slot_forces_[slot] = stress * weights_[slot];
      }
      own_forces_[i] = own;
      if (energies != nullptr) (*energies)[i] = rest_volumes_[i] * energy;
      // A non-finite strain fails the step (at its force); it must not poison the plastic strain.
      if (flow && creep_[i] > 0.0 && plastic_max_[i] > 0.0 && elastic.allFinite()) {
        plastic_flow(f, yield_[i], plastic_max_[i], creep_[i], plastic_strains_[i], inverse_stretches_[i]);
      }
    }
  }
}

bool SolidElasticity::energy_hessian(std::size_t i, const Vectors& positions, Matrix9d& hessian) const {
  // Differentiates P(F) = F A S A + k_v (det F - 1) cof F along each unit direction of F
  // (A the inverse plastic stretch, held): dP = dF A S A + F A dS A + k_v ((cof F : dF) cof F
  // + (det F - 1) d cof F), with dS = lambda tr(dE) I + 2 mu dE and dE = A sym(F^T dF) A.
  const Eigen::Matrix3d f = deformation_gradient(i, positions);
  const Eigen::Matrix3d& a = inverse_stretches_[i];
  const Eigen::Matrix3d sigma = a * kirchhoff_stress(i, elastic_strain(i, f)) * a;
  const bool volume = volume_constant_[i] > 0.0;
  const Eigen::Matrix3d cof = cofactor(f);
  const double excess = f.determinant() - 1.0;
  for (int column = 0; column < 9; ++column) {
    Eigen::Matrix3d df = Eigen::Matrix3d::Zero();
    df(column % 3, column / 3) = 1.0;
    const Eigen::Matrix3d dstrain = 0.5 * a * (df.transpose() * f + f.transpose() * df) * a;
    const Eigen::Matrix3d dsigma = a * kirchhoff_stress(i, dstrain) * a;  // linear in the strain
    Eigen::Matrix3d dp = df * sigma + f * dsigma;
    if (volume) {
      Eigen::Matrix3d dcof;
      dcof.col(0) = df.col(1).cross(f.col(2)) + f.col(1).cross(df.col(2));
      dcof.col(1) = df.col(2).cross(f.col(0)) + f.col(2).cross(df.col(0));
      dcof.col(2) = df.col(0).cross(f.col(1)) + f.col(0).cross(df.col(1));
      dp += volume_constant_[i] * (cof.cwiseProduct(df).sum() * cof + excess * dcof);
    }
    hessian.col(column) = rest_volumes_[i] * Eigen::Map<const Eigen::Matrix<double, 9, 1>>(dp.data());
  }
  hessian = 0.5 * (hessian + hessian.transpose()).eval();
  if (!hessian.allFinite()) return false;
  // Indefinite under compression and large rotation: clamping the negative eigenvalues
  // keeps M + dt^2 K positive definite for the Cholesky factorisation.
  const Eigen::SelfAdjointEigenSolver<Matrix9d> solver(hessian);
  Eigen::Matrix<double, 9, 1> values = solver.eigenvalues();  // ascending
  if (values(0) >= 0.0) return false;
  const double scale = std::max(values.cwiseAbs().maxCoeff(), std::numeric_limits<double>::min());
  const bool significant = values(0) < -1e-12 * scale;
  values = values.cwiseMax(0.0);
  hessian = solver.eigenvectors() * values.asDiagonal() * solver.eigenvectors().transpose();
  return significant;
}

Eigen::MatrixXd SolidElasticity::hourglass_hessian(std::size_t i) const {
  if (!(hourglass_stiffness_[i] > 0.0)) return Eigen::MatrixXd();
  // residual_ij = y_j - sum_l P_jl y_l with y_l = x_l - x_i and the fit's hat matrix
  // P_jl = b_j^T M^-1 b_l w_l: alpha_ij^T x over the neighbourhood (per coordinate), with
  // alpha_ij(l) = [l = j] - P_jl and alpha_ij(i) = -1 + sum_l P_jl.
  const Index begin = neighbours_.offsets[i];
  const auto count = static_cast<Eigen::Index>(neighbours_.count(i));
  const Eigen::Index nodes = count + 1;
  Eigen::Matrix<double, 9, Eigen::Dynamic> basis(9, count);
  for (Eigen::Index a = 0; a < count; ++a) {
    const Index j = neighbours_.indices[begin + static_cast<Index>(a)];
    basis.col(a) = quadratic_basis(i, rest_positions_[j] - rest_positions_[i]);
  }
  Eigen::MatrixXd hat = basis.transpose() * quadratic_inverse_[i] * basis;  // b_j^T M^-1 b_l
  for (Eigen::Index l = 0; l < count; ++l) hat.col(l) *= kernel_weights_[begin + static_cast<Index>(l)];
  Eigen::MatrixXd coefficients = Eigen::MatrixXd::Zero(nodes, nodes);
  Eigen::VectorXd alpha(nodes);
  for (Eigen::Index a = 0; a < count; ++a) {
    const Index slot = begin + static_cast<Index>(a);
    alpha(0) = -1.0 + hat.row(a).sum();
    for (Eigen::Index b = 1; b < nodes; ++b) alpha(b) = (a + 1 == b ? 1.0 : 0.0) - hat(a, b - 1);
    coefficients.noalias() += (hourglass_stiffness_[i] * kernel_weights_[slot]) * alpha * alpha.transpose();
  }
  return coefficients;
}

void SolidElasticity::flow_plasticity(const Vectors& positions, int threads) {
  const auto n = static_cast<std::int64_t>(size());
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::int64_t p = 0; p < n; ++p) {
    const auto i = static_cast<std::size_t>(p);
    if (!(creep_[i] > 0.0 && plastic_max_[i] > 0.0)) continue;
    const Eigen::Matrix3d f = deformation_gradient(i, positions);
    if (f.allFinite()) plastic_flow(f, yield_[i], plastic_max_[i], creep_[i], plastic_strains_[i], inverse_stretches_[i]);
  }
}

void SolidElasticity::add_forces(Vectors& forces, int threads) const {
  const auto n = static_cast<std::int64_t>(size());
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::int64_t p = 0; p < n; ++p) {
    const auto k = static_cast<std::size_t>(p);
    Eigen::Vector3d force = own_forces_[k];
    for (Index r = reverse_offsets_[k]; r < reverse_offsets_[k + 1]; ++r) force -= slot_forces_[reverse_slots_[r]];
    forces[k] += force;
  }
}

}  // namespace biofab::detail
