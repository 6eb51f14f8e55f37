// LeastSquares: minimise sum_r w_r (a_r . x - b_r)^2 over x in R^(n x d) (d right-hand
// columns, e.g. d = 3 for positions), subject to hard constraints x_i = value that are
// eliminated from the system. Terms are added as sparse rows; the normal equations
// A^T W A are factorised with SparseCholesky and the symbolic analysis is kept, so
// changing weights or right-hand sides and solving again is cheap (both biofab's implicit
// integrator and devfab's morph refactorise the same pattern many times).
#pragma once

#include "fabcore/sparse_cholesky.h"

#include <Eigen/Core>
#include <cstddef>
#include <utility>
#include <vector>

namespace fabcore {

class LeastSquares {
public:
  // n unknowns, each with `columns` components (solved independently, same matrix),
  // factorised with `options` (CHOLMOD's choice of ordering by default).
  // Throws InputError for a negative count or zero columns.
  LeastSquares(Eigen::Index unknowns, Eigen::Index columns, const CholeskyOptions& options = {});

  // Adds the residual sqrt(weight) * (sum_j coeff_j x_{index_j} - rhs). rhs has `columns`
  // entries; repeated indices in one row are summed; weight >= 0. Returns the row index.
  // Throws InputError for an index out of range, a wrong rhs size, a negative or
  // non-finite weight or a non-finite coefficient.
  Eigen::Index add_row(const std::vector<std::pair<Eigen::Index, double>>& coefficients,
                       const Eigen::RowVectorXd& rhs, double weight = 1.0);
  // Fixes x_index = value (hard constraint, eliminated, not penalised). Fixing a free
  // unknown changes the structure (a new analysis at the next solve); changing the value
  // of an unknown that is already fixed changes only the right-hand side.
  void fix(Eigen::Index index, const Eigen::RowVectorXd& value);

  // Changes the weight or right-hand side of an existing row; the pattern is unchanged,
  // so the next solve() refactorises without a new analysis (set_rhs alone needs no
  // refactorisation at all).
  void set_weight(Eigen::Index row, double weight);
  void set_rhs(Eigen::Index row, const Eigen::RowVectorXd& rhs);

  // Minimiser (unknowns x columns), including fixed rows at their values. Throws
  // NumericalError if the free unknowns are not determined (singular normal equations),
  // naming the unknown when it can tell.
  Eigen::MatrixXd solve();

  // Sum of weighted squared residuals at x (unknowns x columns, all columns summed).
  double energy(const Eigen::MatrixXd& x) const;

  Eigen::Index unknowns() const { return unknowns_; }
  Eigen::Index columns() const { return columns_; }
  Eigen::Index rows() const { return static_cast<Eigen::Index>(weights_.size()); }
  bool is_fixed(Eigen::Index index) const;
  const SparseCholesky& solver() const { return solver_; }

private:
  void require_unknown(Eigen::Index index, const char* caller) const;
  void require_row(Eigen::Index row, const char* caller) const;
  void require_rhs(const Eigen::RowVectorXd& rhs, const char* caller) const;
  void build_structure();
  void assemble_matrix();
  Eigen::MatrixXd assemble_rhs() const;

  Eigen::Index unknowns_;
  Eigen::Index columns_;
  // The rows, compressed: row r's (unknown, coefficient) pairs, sorted by unknown and
  // merged, are entries_[row_starts_[r] .. row_starts_[r + 1]); its right-hand side is
  // rhs_[r * columns_ .. (r + 1) * columns_).
  std::vector<std::size_t> row_starts_{0};
  std::vector<std::pair<Eigen::Index, double>> entries_;
  std::vector<double> rhs_;
  std::vector<double> weights_;
  std::vector<std::pair<Eigen::Index, double>> scratch_;
  std::vector<bool> fixed_;
  Eigen::MatrixXd fixed_values_;
  bool structure_changed_ = true;
  bool weights_changed_ = true;
  // Position of each unknown among the free ones, -1 for a fixed unknown.
  std::vector<Eigen::Index> free_position_;
  std::vector<Eigen::Index> free_unknowns_;
  // For each free unknown q, the entries of the rows that touch it:
  // incidence_[incidence_starts_[q] .. incidence_starts_[q + 1]) as (row, entry index).
  std::vector<std::size_t> incidence_starts_;
  std::vector<std::pair<std::size_t, std::size_t>> incidence_;
  // Lower triangle of A^T W A over the free unknowns.
  SparseMatrix normal_matrix_;
  SparseCholesky solver_;
};

}  // namespace fabcore
