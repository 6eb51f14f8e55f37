// LeastSquares: weighted linear least squares by the normal equations, hard constraints
// by elimination. With A_f, A_c the columns of the free and the fixed unknowns, the
// minimiser of sum_r w_r (a_r . x - b_r)^2 over the free unknowns solves
//   A_f^T W A_f x_f = A_f^T W (b - A_c x_c),
// a symmetric positive semidefinite system that is definite exactly when the rows
// determine every free unknown. Its pattern depends only on which unknowns each row
// touches and which are fixed, so it is analysed once and refactorised when weights change.
// The rows are kept in flat arrays (no allocation per row), and A^T W A is formed column
// by column through the rows that touch each unknown, into a dense scratch column.
#include "fabcore/least_squares.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "fabcore/error.h"

namespace fabcore {

namespace {

std::string scientific(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", value);
  return text;
}

std::string count_text(Eigen::Index count, const char* what) {
  return std::to_string(count) + " " + what;
}

}  // namespace

LeastSquares::LeastSquares(Eigen::Index unknowns, Eigen::Index columns, const CholeskyOptions& options)
    : unknowns_(unknowns), columns_(columns), solver_(options) {
  if (unknowns < 0) {
    throw InputError("LeastSquares: the number of unknowns is " + std::to_string(unknowns) +
                     "; it must be zero or more");
  }
  if (columns < 1) {
    throw InputError("LeastSquares: the number of right-hand columns is " +
                     std::to_string(columns) + "; it must be at least 1");
  }
  fixed_.assign(static_cast<size_t>(unknowns), false);
  fixed_values_ = Eigen::MatrixXd::Zero(unknowns, columns);
}

void LeastSquares::require_unknown(Eigen::Index index, const char* caller) const {
  if (index < 0 || index >= unknowns_) {
    throw InputError(std::string("LeastSquares::") + caller + ": unknown index " +
                     std::to_string(index) + " is out of range; there are " +
                     count_text(unknowns_, "unknowns") + " (indices 0 to " +
                     std::to_string(unknowns_ - 1) + ")");
  }
}

void LeastSquares::require_row(Eigen::Index row, const char* caller) const {
  if (row < 0 || row >= rows()) {
    throw InputError(std::string("LeastSquares::") + caller + ": row " + std::to_string(row) +
                     " does not exist; " + count_text(rows(), "rows") + " were added");
  }
}

void LeastSquares::require_rhs(const Eigen::RowVectorXd& rhs, const char* caller) const {
  if (rhs.size() != columns_) {
    throw InputError(std::string("LeastSquares::") + caller + ": the right-hand side has " +
                     count_text(rhs.size(), "entries") + " but the problem has " +
                     count_text(columns_, "columns"));
  }
  if (!rhs.allFinite()) {
    throw InputError(std::string("LeastSquares::") + caller +
                     ": the right-hand side has a non-finite entry");
  }
}

namespace {

void require_weight(double weight, const char* caller) {
  if (!std::isfinite(weight) || weight < 0.0) {
    throw InputError(std::string("LeastSquares::") + caller + ": weight " + std::to_string(weight) +
                     " must be finite and non-negative");
  }
}

}  // namespace

Eigen::Index LeastSquares::add_row(const std::vector<std::pair<Eigen::Index, double>>& coefficients,
                                   const Eigen::RowVectorXd& rhs, double weight) {
  for (const auto& [index, value] : coefficients) {
    require_unknown(index, "add_row");
    if (!std::isfinite(value)) {
      throw InputError("LeastSquares::add_row: the coefficient of unknown " +
                       std::to_string(index) + " is not finite");
    }
  }
  require_rhs(rhs, "add_row");
  require_weight(weight, "add_row");
  scratch_.assign(coefficients.begin(), coefficients.end());
  std::sort(scratch_.begin(), scratch_.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (size_t k = 0; k < scratch_.size(); ++k) {
    if (k > 0 && scratch_[k - 1].first == scratch_[k].first) {
      entries_.back().second += scratch_[k].second;
    } else {
      entries_.push_back(scratch_[k]);
    }
  }
  row_starts_.push_back(entries_.size());
  rhs_.insert(rhs_.end(), rhs.data(), rhs.data() + columns_);
  weights_.push_back(weight);
  structure_changed_ = true;
  return rows() - 1;
}

void LeastSquares::fix(Eigen::Index index, const Eigen::RowVectorXd& value) {
  require_unknown(index, "fix");
  require_rhs(value, "fix");
  fixed_values_.row(index) = value;
  if (!fixed_[static_cast<size_t>(index)]) {
    fixed_[static_cast<size_t>(index)] = true;
    structure_changed_ = true;
  }
}

void LeastSquares::set_weight(Eigen::Index row, double weight) {
  require_row(row, "set_weight");
  require_weight(weight, "set_weight");
  weights_[static_cast<size_t>(row)] = weight;
  weights_changed_ = true;
}

void LeastSquares::set_rhs(Eigen::Index row, const Eigen::RowVectorXd& rhs) {
  require_row(row, "set_rhs");
  require_rhs(rhs, "set_rhs");
  std::copy(rhs.data(), rhs.data() + columns_, rhs_.begin() + row * columns_);
}

bool LeastSquares::is_fixed(Eigen::Index index) const {
  require_unknown(index, "is_fixed");
  return fixed_[static_cast<size_t>(index)];
}

void LeastSquares::build_structure() {
  free_position_.assign(static_cast<size_t>(unknowns_), -1);
  free_unknowns_.clear();
  for (Eigen::Index index = 0; index < unknowns_; ++index) {
    if (fixed_[static_cast<size_t>(index)]) continue;
    free_position_[static_cast<size_t>(index)] = static_cast<Eigen::Index>(free_unknowns_.size());
    free_unknowns_.push_back(index);
  }
  const size_t free_count = free_unknowns_.size();

  // The entries of each free unknown's column of A, by row.
  incidence_starts_.assign(free_count + 1, 0);
  for (const auto& [index, value] : entries_) {
    const Eigen::Index p = free_position_[static_cast<size_t>(index)];
    if (p >= 0) ++incidence_starts_[static_cast<size_t>(p) + 1];
  }
  for (size_t q = 0; q < free_count; ++q) incidence_starts_[q + 1] += incidence_starts_[q];
  incidence_.resize(incidence_starts_.back());
  {
    std::vector<size_t> fill(incidence_starts_.begin(), incidence_starts_.end() - 1);
    for (size_t r = 0; r + 1 < row_starts_.size(); ++r)
      for (size_t k = row_starts_[r]; k < row_starts_[r + 1]; ++k) {
        const Eigen::Index p = free_position_[static_cast<size_t>(entries_[k].first)];
        if (p >= 0) incidence_[fill[static_cast<size_t>(p)]++] = {r, k};
      }
  }

  // Column q of the lower triangle: q itself (always, so an unknown no row touches shows
  // up as a zero pivot that assemble_matrix() can name) and every free p > q that shares
  // a row with it, in increasing order.
  std::vector<int> column_starts(free_count + 1, 0);
  std::vector<int> row_indices;
  std::vector<size_t> mark(free_count, std::numeric_limits<size_t>::max());
  std::vector<int> column;
  for (size_t q = 0; q < free_count; ++q) {
    column.assign(1, static_cast<int>(q));
    mark[q] = q;
    for (size_t i = incidence_starts_[q]; i < incidence_starts_[q + 1]; ++i) {
      const size_t r = incidence_[i].first;
      for (size_t k = row_starts_[r]; k < row_starts_[r + 1]; ++k) {
        const Eigen::Index p = free_position_[static_cast<size_t>(entries_[k].first)];
        if (p <= static_cast<Eigen::Index>(q) || mark[static_cast<size_t>(p)] == q) continue;
        mark[static_cast<size_t>(p)] = q;
        column.push_back(static_cast<int>(p));
      }
    }
    std::sort(column.begin() + 1, column.end());
    row_indices.insert(row_indices.end(), column.begin(), column.end());
    column_starts[q + 1] = static_cast<int>(row_indices.size());
  }
  const Eigen::Index size = static_cast<Eigen::Index>(free_count);
  normal_matrix_ = SparseMatrix(size, size);
  normal_matrix_.resizeNonZeros(static_cast<Eigen::Index>(row_indices.size()));
  std::copy(column_starts.begin(), column_starts.end(), normal_matrix_.outerIndexPtr());
  std::copy(row_indices.begin(), row_indices.end(), normal_matrix_.innerIndexPtr());
  std::fill(normal_matrix_.valuePtr(), normal_matrix_.valuePtr() + row_indices.size(), 0.0);
  if (free_count > 0) solver_.analyse(normal_matrix_);
  structure_changed_ = false;
  weights_changed_ = true;
}

void LeastSquares::assemble_matrix() {
  const size_t free_count = free_unknowns_.size();
  double* values = normal_matrix_.valuePtr();
  const int* starts = normal_matrix_.outerIndexPtr();
  const int* inner = normal_matrix_.innerIndexPtr();
  std::vector<double> column(free_count, 0.0);
  for (size_t q = 0; q < free_count; ++q) {
    for (size_t i = incidence_starts_[q]; i < incidence_starts_[q + 1]; ++i) {
      const auto [r, own] = incidence_[i];
      const double scale = weights_[r] * entries_[own].second;
      if (scale == 0.0) continue;
      for (size_t k = row_starts_[r]; k < row_starts_[r + 1]; ++k) {
        const Eigen::Index p = free_position_[static_cast<size_t>(entries_[k].first)];
        if (p >= static_cast<Eigen::Index>(q)) column[static_cast<size_t>(p)] += scale * entries_[k].second;
      }
    }
    // In the lower triangle the diagonal is the first entry of each column.
    for (int slot = starts[q]; slot < starts[q + 1]; ++slot) {
      values[slot] = column[static_cast<size_t>(inner[slot])];
      column[static_cast<size_t>(inner[slot])] = 0.0;
    }
    if (values[starts[q]] <= 0.0) {
      throw NumericalError(
          "LeastSquares::solve: unknown " + std::to_string(free_unknowns_[q]) +
          " is not determined: no row with a nonzero weight and coefficient involves it; "
          "add a row for it or fix it");
    }
  }
}

Eigen::MatrixXd LeastSquares::assemble_rhs() const {
  Eigen::MatrixXd rhs =
      Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(free_unknowns_.size()), columns_);
  Eigen::RowVectorXd target(columns_);
  for (size_t r = 0; r + 1 < row_starts_.size(); ++r) {
    target = Eigen::Map<const Eigen::RowVectorXd>(rhs_.data() + r * static_cast<size_t>(columns_), columns_);
    for (size_t k = row_starts_[r]; k < row_starts_[r + 1]; ++k) {
      const auto& [index, value] = entries_[k];
      if (fixed_[static_cast<size_t>(index)]) target -= value * fixed_values_.row(index);
    }
    const double weight = weights_[r];
    for (size_t k = row_starts_[r]; k < row_starts_[r + 1]; ++k) {
      const auto& [index, value] = entries_[k];
      const Eigen::Index p = free_position_[static_cast<size_t>(index)];
      if (p >= 0) rhs.row(p) += (weight * value) * target;
    }
  }
  return rhs;
}

Eigen::MatrixXd LeastSquares::solve() {
  if (structure_changed_) build_structure();
  Eigen::MatrixXd solution = fixed_values_;
  if (free_unknowns_.empty()) return solution;
  if (weights_changed_) {
    assemble_matrix();
    try {
      solver_.factorise(normal_matrix_);
    } catch (const NumericalError&) {
      const Eigen::Index column = solver_.failed_column();
      const std::string which =
          column >= 0 ? "unknown " + std::to_string(free_unknowns_[static_cast<size_t>(column)])
                      : "some unknown";
      throw NumericalError("LeastSquares::solve: the normal equations are singular: " + which +
                           " is not determined by the rows (they are rank deficient, e.g. "
                           "they constrain only differences); add rows or fix an unknown");
    }
    const double reciprocal_condition = solver_.reciprocal_condition_estimate();
    if (reciprocal_condition < std::numeric_limits<double>::epsilon()) {
      throw NumericalError(
          "LeastSquares::solve: the normal equations are numerically singular (reciprocal "
          "condition estimate " +
          scientific(reciprocal_condition) +
          "): some free unknowns are not determined by the rows; add rows or fix unknowns");
    }
    weights_changed_ = false;
  }
  const Eigen::MatrixXd free_solution = solver_.solve(assemble_rhs());
  for (size_t position = 0; position < free_unknowns_.size(); ++position) {
    solution.row(free_unknowns_[position]) = free_solution.row(static_cast<Eigen::Index>(position));
  }
  return solution;
}

double LeastSquares::energy(const Eigen::MatrixXd& x) const {
  if (x.rows() != unknowns_ || x.cols() != columns_) {
    throw InputError("LeastSquares::energy: x is " + std::to_string(x.rows()) + " x " +
                     std::to_string(x.cols()) + " but the problem has " +
                     count_text(unknowns_, "unknowns") + " and " + count_text(columns_, "columns"));
  }
  double total = 0.0;
  Eigen::RowVectorXd residual(columns_);
  for (size_t r = 0; r + 1 < row_starts_.size(); ++r) {
    residual = -Eigen::Map<const Eigen::RowVectorXd>(rhs_.data() + r * static_cast<size_t>(columns_), columns_);
    for (size_t k = row_starts_[r]; k < row_starts_[r + 1]; ++k)
      residual += entries_[k].second * x.row(entries_[k].first);
    total += weights_[r] * residual.squaredNorm();
  }
  return total;
}

}  // namespace fabcore
