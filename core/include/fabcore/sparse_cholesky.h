// SparseCholesky: a thin wrapper over CHOLMOD (through Eigen's CholmodSupport) for
// symmetric positive definite systems that are solved many times. analyse() fixes the
// sparsity pattern and its fill-reducing ordering once; factorise() takes new values of
// the same pattern and reuses that symbolic analysis. A matrix that is not positive
// definite raises NumericalError, never a garbage solution. CHOLMOD stays out of this
// header, so consumers of fabcore need no SuiteSparse headers.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>

namespace fabcore {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

class SparseCholesky {
public:
  SparseCholesky();
  ~SparseCholesky();
  SparseCholesky(SparseCholesky&&) noexcept;
  SparseCholesky& operator=(SparseCholesky&&) noexcept;
  SparseCholesky(const SparseCholesky&) = delete;
  SparseCholesky& operator=(const SparseCholesky&) = delete;

  // Symbolic analysis of the pattern of `matrix` (only its lower triangle is read).
  void analyse(const SparseMatrix& matrix);
  // Numeric factorisation; the pattern must be the analysed one (analyses first if none).
  // Throws NumericalError if the matrix is not positive definite, naming the column.
  void factorise(const SparseMatrix& matrix);
  // analyse + factorise.
  void compute(const SparseMatrix& matrix);

  // Solves A x = b for one or several right-hand sides (columns of b).
  Eigen::VectorXd solve(const Eigen::VectorXd& rhs) const;
  Eigen::MatrixXd solve(const Eigen::MatrixXd& rhs) const;

  bool analysed() const;
  bool factorised() const;
  Eigen::Index rows() const;
  // How many numeric factorisations reused the one symbolic analysis.
  int refactorisations() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fabcore
