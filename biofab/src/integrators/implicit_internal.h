// The linear system of the implicit (backward Euler) integrator of the solid: the stiffness
// K of the elastic, volume and hourglass energy, assembled over the fixed rest
// neighbourhoods, and M + dt r + dt^2 K factorised by CHOLMOD with one symbolic analysis
// for the whole run (Baraff & Witkin 1998; projected per-particle Hessians, Teran et al. 2005).
#pragma once

#include "forces/solid_internal.h"

#include "fabcore/sparse_cholesky.h"

#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace biofab::detail {

class ImplicitSystem {
public:
  // Fixes the block pattern (particles sharing a rest neighbourhood) and the constant
  // hourglass stiffness of `solid`.
  void build(const SolidElasticity& solid);
  bool built() const { return built_; }

  struct Assembly {
    std::size_t projected = 0;     // particles whose Hessian needed the eigenvalue clamp
    std::ptrdiff_t non_finite = -1;  // first particle with a non-finite Hessian, -1 if none
  };
  // K at `positions` with the current plastic strain. Per-particle Hessians in parallel,
  // summed in a fixed order, so the values do not depend on the thread count. On a
  // non-finite Hessian the stiffness is left unassembled.
  Assembly assemble(const SolidElasticity& solid, const Vectors& positions, int threads);
  // Factorises M + dt r I + dt^2 K (M the lumped masses, r the medium resistance), reusing
  // the symbolic analysis. Throws fabcore::NumericalError when it is not positive definite.
  void factorise(const std::vector<double>& masses, double dt, double resistance);
  Eigen::VectorXd solve(const Eigen::VectorXd& rhs) const;
  // K x for a stacked vector of 3n coordinates (particle-major).
  Eigen::VectorXd multiply_stiffness(const Eigen::VectorXd& x) const;

  int analyses() const { return cholesky_.analyses(); }
  std::size_t factorisations() const { return factorisations_; }
  int refactorisations() const { return cholesky_.refactorisations(); }
  std::ptrdiff_t failed_column() const { return static_cast<std::ptrdiff_t>(cholesky_.failed_column()); }
  // Particle whose coordinates hold column `column` of the system.
  static std::size_t particle_of_column(std::ptrdiff_t column) { return static_cast<std::size_t>(column / 3); }

private:
  bool built_ = false;
  std::size_t particles_ = 0;
  fabcore::SparseMatrix matrix_;        // full symmetric pattern; values of the last system
  Eigen::VectorXd stiffness_;           // K (elastic + volume) in the pattern's value order
  Eigen::VectorXd hourglass_;           // constant hourglass stiffness, same order
  std::vector<int> diagonal_;           // value index of entry (r, r)
  // Per particle i, its neighbourhood nodes [i, rest neighbours] and, for each ordered node
  // pair (a, b), the value index of entry (3 k, 3 l) and the column stride of block
  // (k, l): entry (3 k + r, 3 l + c) lives at base + c stride + r.
  std::vector<std::size_t> pair_offsets_;
  std::vector<int> pair_base_;
  std::vector<int> pair_stride_;
  std::vector<Matrix9d> hessians_;
  std::vector<char> projected_;
  fabcore::SparseCholesky cholesky_;
  std::size_t factorisations_ = 0;
};

}  // namespace biofab::detail
