// SparseCholesky: a thin wrapper over CHOLMOD (Chen, Davis, Hager, Rajamanickam 2008) for
// symmetric positive definite systems that are solved many times. analyse() fixes the
// sparsity pattern and its fill-reducing ordering once; factorise() takes new values of
// the same pattern and reuses that symbolic analysis. A matrix that is not positive
// definite raises NumericalError, never a garbage solution. CHOLMOD stays out of this
// header, so consumers of fabcore need no SuiteSparse headers.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <cstdint>
#include <memory>

namespace fabcore {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

// One object holds one factorisation; it is movable, not copyable. solve() is const but
// uses CHOLMOD workspace inside the object, so one object must not be solved from several
// threads at once (use one object per thread).
class SparseCholesky {
public:
  SparseCholesky();
  ~SparseCholesky();
  SparseCholesky(SparseCholesky&&) noexcept;
  SparseCholesky& operator=(SparseCholesky&&) noexcept;
  SparseCholesky(const SparseCholesky&) = delete;
  SparseCholesky& operator=(const SparseCholesky&) = delete;

  // Symbolic analysis of the pattern of `matrix` (only its lower triangle is read).
  // Throws InputError for a non-square matrix.
  void analyse(const SparseMatrix& matrix);
  // Numeric factorisation; the pattern must be the analysed one (analyses first if none).
  // Throws NumericalError if the matrix is not positive definite, naming the column;
  // InputError for a non-finite entry or a lower-triangle pattern that is not the
  // analysed one.
  void factorise(const SparseMatrix& matrix);
  // analyse + factorise.
  void compute(const SparseMatrix& matrix);

  // Solves A x = b for one or several right-hand sides (columns of b). Throws InputError
  // if nothing is factorised, the row count differs from the matrix's, or b is not finite.
  Eigen::VectorXd solve(const Eigen::VectorXd& rhs) const;
  Eigen::MatrixXd solve(const Eigen::MatrixXd& rhs) const;
  // Any other dense expression: a vector result for a one-column type, else a matrix.
  template <typename Derived>
  auto solve(const Eigen::MatrixBase<Derived>& rhs) const {
    if constexpr (Derived::ColsAtCompileTime == 1) {
      return solve(Eigen::VectorXd(rhs));
    } else {
      return solve(Eigen::MatrixXd(rhs));
    }
  }

  bool analysed() const;
  bool factorised() const;
  Eigen::Index rows() const;
  // How many numeric factorisations reused the one symbolic analysis: successful
  // factorisations since the last analyse(), not counting the first one.
  int refactorisations() const;
  // How many symbolic analyses this object has done in its lifetime.
  int analyses() const;
  // Column (in the caller's numbering) at which the last factorisation found the matrix
  // not positive definite, or -1 if the last factorisation succeeded or none was tried.
  Eigen::Index failed_column() const;
  // CHOLMOD's cheap estimate of the reciprocal condition number, from the diagonal of
  // the factor: (min diag L / max diag L)^2. 0 if nothing is factorised.
  double reciprocal_condition_estimate() const;
  // Nonzeros of the factor L (fill-in included) predicted by the analysis; 0 if nothing
  // is analysed.
  std::int64_t factor_nonzeros() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fabcore
