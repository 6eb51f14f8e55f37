// LeastSquares: minimise sum_r w_r (a_r . x - b_r)^2 over x in R^(n x d) (d right-hand
// columns, e.g. d = 3 for positions), subject to hard constraints x_i = value that are
// eliminated from the system. Terms are added as sparse rows; the normal equations
// A^T W A are factorised with SparseCholesky and the symbolic analysis is kept, so
// changing weights or right-hand sides and solving again is cheap (both biofab's implicit
// integrator and devfab's morph refactorise the same pattern many times).
#pragma once

#include "fabcore/sparse_cholesky.h"

#include <Eigen/Core>
#include <utility>
#include <vector>

namespace fabcore {

class LeastSquares {
public:
  // n unknowns, each with `columns` components (solved independently, same matrix).
  LeastSquares(Eigen::Index unknowns, Eigen::Index columns);

  // Adds the residual sqrt(weight) * (sum_j coeff_j x_{index_j} - rhs). rhs has `columns`
  // entries. Returns the row index.
  Eigen::Index add_row(const std::vector<std::pair<Eigen::Index, double>>& coefficients,
                       const Eigen::RowVectorXd& rhs, double weight = 1.0);
  // Fixes x_index = value (hard constraint, eliminated, not penalised).
  void fix(Eigen::Index index, const Eigen::RowVectorXd& value);

  // Changes the weight or right-hand side of an existing row; the pattern is unchanged,
  // so the next solve() refactorises without a new analysis.
  void set_weight(Eigen::Index row, double weight);
  void set_rhs(Eigen::Index row, const Eigen::RowVectorXd& rhs);

  // Minimiser (unknowns x columns), including fixed rows at their values. Throws
  // NumericalError if the free unknowns are not determined (singular normal equations),
  // InputError if a row names an unknown out of range.
  Eigen::MatrixXd solve();

  // Sum of weighted squared residuals at x.
  double energy(const Eigen::MatrixXd& x) const;

  Eigen::Index unknowns() const { return unknowns_; }
  Eigen::Index columns() const { return columns_; }
  Eigen::Index rows() const { return static_cast<Eigen::Index>(weights_.size()); }
  const SparseCholesky& solver() const { return solver_; }

private:
  Eigen::Index unknowns_;
  Eigen::Index columns_;
  std::vector<std::vector<std::pair<Eigen::Index, double>>> row_coefficients_;
  std::vector<Eigen::RowVectorXd> rhs_;
  std::vector<double> weights_;
  std::vector<bool> fixed_;
  Eigen::MatrixXd fixed_values_;
  bool structure_changed_ = true;
  SparseCholesky solver_;
};

}  // namespace fabcore
