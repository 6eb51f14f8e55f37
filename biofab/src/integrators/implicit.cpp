// Assembly and factorisation of the implicit integrator's system M + dt r I + dt^2 K over
// the fixed rest neighbourhoods of the MLS solid (Baraff & Witkin 1998), with one CHOLMOD
// symbolic analysis per run and a fixed summation order.
#include "integrators/implicit_internal.h"

#include "fabcore/error.h"

#include <algorithm>
#include <climits>
#include <cstdint>
#include <string>

namespace biofab::detail {

namespace {

// Node a of particle i's neighbourhood: i itself for a = 0, else its rest neighbour a - 1.
Index node_of(const NeighbourTable& table, std::size_t i, std::size_t a) {
  return a == 0 ? static_cast<Index>(i) : table.indices[table.offsets[i] + a - 1];
}

}  // namespace

void ImplicitSystem::build(const SolidElasticity& solid) {
  const NeighbourTable& table = solid.rest_neighbours();
  const std::size_t n = solid.size();
  particles_ = n;
  // Block rows of each block column: every pair of nodes of a shared neighbourhood.
  std::vector<std::vector<Index>> columns(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t nodes = table.count(i) + 1;
    for (std::size_t b = 0; b < nodes; ++b) {
      std::vector<Index>& column = columns[node_of(table, i, b)];
      for (std::size_t a = 0; a < nodes; ++a) column.push_back(node_of(table, i, a));
    }
  }
  std::vector<std::int64_t> start(n + 1, 0);
  for (std::size_t l = 0; l < n; ++l) {
    std::sort(columns[l].begin(), columns[l].end());
    columns[l].erase(std::unique(columns[l].begin(), columns[l].end()), columns[l].end());
    start[l + 1] = start[l] + 9 * static_cast<std::int64_t>(columns[l].size());
  }
  if (start[n] > INT_MAX || 3 * static_cast<std::int64_t>(n) > INT_MAX) {
    throw fabcore::InputError("engine.integrator: the implicit system of " + std::to_string(n) +
                              " particles has " + std::to_string(start[n]) +
                              " entries, more than the sparse solver's 32-bit indices allow; use the explicit "
                              "integrator or fewer particles or neighbours");
  }
  const auto size = static_cast<int>(3 * n);
  matrix_ = fabcore::SparseMatrix(size, size);
  matrix_.resizeNonZeros(static_cast<Eigen::Index>(start[n]));
  int* outer = matrix_.outerIndexPtr();
  int* inner = matrix_.innerIndexPtr();
  for (std::size_t l = 0; l < n; ++l) {
    const auto blocks = static_cast<int>(columns[l].size());
    for (int c = 0; c < 3; ++c) {
      const int first = static_cast<int>(start[l]) + c * 3 * blocks;
      outer[3 * l + static_cast<std::size_t>(c)] = first;
      for (int p = 0; p < blocks; ++p) {
        for (int r = 0; r < 3; ++r) inner[first + 3 * p + r] = 3 * static_cast<int>(columns[l][static_cast<std::size_t>(p)]) + r;
      }
    }
  }
  outer[3 * n] = static_cast<int>(start[n]);
  auto base_of = [&](Index k, Index l) {
    const std::vector<Index>& column = columns[l];
    const auto position = std::lower_bound(column.begin(), column.end(), k) - column.begin();
    return static_cast<int>(start[l]) + 3 * static_cast<int>(position);
  };
  diagonal_.resize(3 * n);
  for (std::size_t k = 0; k < n; ++k) {
    const int base = base_of(static_cast<Index>(k), static_cast<Index>(k));
    const int stride = 3 * static_cast<int>(columns[k].size());
    for (int r = 0; r < 3; ++r) diagonal_[3 * k + static_cast<std::size_t>(r)] = base + r * stride + r;
  }
  pair_offsets_.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t nodes = table.count(i) + 1;
    pair_offsets_[i + 1] = pair_offsets_[i] + nodes * nodes;
  }
  pair_base_.resize(pair_offsets_[n]);
  pair_stride_.resize(pair_offsets_[n]);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t nodes = table.count(i) + 1;
    for (std::size_t b = 0; b < nodes; ++b) {
      const Index l = node_of(table, i, b);
      for (std::size_t a = 0; a < nodes; ++a) {
        const std::size_t pair = pair_offsets_[i] + b * nodes + a;
        pair_base_[pair] = base_of(node_of(table, i, a), l);
        pair_stride_[pair] = 3 * static_cast<int>(columns[l].size());
      }
    }
  }
  // The hourglass penalty is quadratic: its stiffness is assembled once.
  hourglass_ = Eigen::VectorXd::Zero(matrix_.nonZeros());
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::MatrixXd coefficients = solid.hourglass_hessian(i);
    if (coefficients.size() == 0) continue;
    const std::size_t nodes = table.count(i) + 1;
    for (std::size_t b = 0; b < nodes; ++b) {
      for (std::size_t a = 0; a < nodes; ++a) {
        const std::size_t pair = pair_offsets_[i] + b * nodes + a;
        const double value = coefficients(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b));
        for (int r = 0; r < 3; ++r) hourglass_[pair_base_[pair] + r * pair_stride_[pair] + r] += value;
      }
    }
  }
  stiffness_ = Eigen::VectorXd::Zero(matrix_.nonZeros());
  hessians_.assign(n, Matrix9d::Zero());
  projected_.assign(n, 0);
  built_ = true;
}

ImplicitSystem::Assembly ImplicitSystem::assemble(const SolidElasticity& solid, const Vectors& positions,
                                                  int threads) {
  const auto count = static_cast<std::int64_t>(particles_);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::int64_t q = 0; q < count; ++q) {
    const auto i = static_cast<std::size_t>(q);
    projected_[i] = solid.energy_hessian(i, positions, hessians_[i]) ? 1 : 0;
  }
  Assembly result;
  for (std::size_t i = 0; i < particles_; ++i) {
    if (!hessians_[i].allFinite()) {
      result.non_finite = static_cast<std::ptrdiff_t>(i);
      return result;
    }
    result.projected += projected_[i];
  }
  // K = sum_i B_i^T H_i B_i with dF_i/dx_a = e (x) g_a (g_0 = -d_i, g_a = c_ia): the block
  // of nodes a, b is (sum_pq g_a[p] g_b[q] H_i(r + 3p, c + 3q))_rc.
  const NeighbourTable& table = solid.rest_neighbours();
  const Vectors& weights = solid.mls_weights();
  stiffness_.setZero();
  double* values = stiffness_.data();
  std::vector<Eigen::Vector3d> gradients;
  for (std::size_t i = 0; i < particles_; ++i) {
    const std::size_t nodes = table.count(i) + 1;
    gradients.resize(nodes);
    gradients[0] = -solid.weight_sums()[i];
    for (std::size_t a = 1; a < nodes; ++a) gradients[a] = weights[table.offsets[i] + a - 1];
    const Matrix9d& hessian = hessians_[i];
    for (std::size_t b = 0; b < nodes; ++b) {
      Eigen::Matrix<double, 9, 3> contracted;
      for (int c = 0; c < 3; ++c) {
        contracted.col(c) = hessian.col(c) * gradients[b](0) + hessian.col(c + 3) * gradients[b](1) +
                            hessian.col(c + 6) * gradients[b](2);
      }
      for (std::size_t a = 0; a < nodes; ++a) {
        const Eigen::Matrix3d block = gradients[a](0) * contracted.topRows<3>() +
                                      gradients[a](1) * contracted.middleRows<3>(3) +
                                      gradients[a](2) * contracted.bottomRows<3>();
        const std::size_t pair = pair_offsets_[i] + b * nodes + a;
        const int base = pair_base_[pair];
        const int stride = pair_stride_[pair];
        for (int c = 0; c < 3; ++c) {
          for (int r = 0; r < 3; ++r) values[base + c * stride + r] += block(r, c);
        }
      }
    }
  }
  return result;
}

void ImplicitSystem::factorise(const std::vector<double>& masses, double dt, double resistance) {
  const double dt2 = dt * dt;
  double* values = matrix_.valuePtr();
  for (Eigen::Index e = 0; e < matrix_.nonZeros(); ++e) values[e] = dt2 * (stiffness_(e) + hourglass_(e));
  for (std::size_t row = 0; row < diagonal_.size(); ++row) values[diagonal_[row]] += masses[row / 3] + dt * resistance;
  if (!cholesky_.analysed()) cholesky_.analyse(matrix_);
  cholesky_.factorise(matrix_);
  ++factorisations_;
}

Eigen::VectorXd ImplicitSystem::solve(const Eigen::VectorXd& rhs) const { return cholesky_.solve(rhs); }

Eigen::VectorXd ImplicitSystem::multiply_stiffness(const Eigen::VectorXd& x) const {
  fabcore::SparseMatrix stiffness = matrix_;
  Eigen::Map<Eigen::VectorXd>(stiffness.valuePtr(), stiffness.nonZeros()) = stiffness_ + hourglass_;
  return stiffness * x;
}

}  // namespace biofab::detail
