// LeastSquares: weighted linear least squares by the normal equations, hard constraints
// by elimination. With A_f, A_c the columns of the free and the fixed unknowns, the
// minimiser of sum_r w_r (a_r . x - b_r)^2 over the free unknowns solves
//   A_f^T W A_f x_f = A_f^T W (b - A_c x_c),
// a symmetric positive semidefinite system that is definite exactly when the rows
// determine every free unknown. Its pattern depends only on which unknowns each row
// touches and which are fixed, so it is analysed once and refactorised when weights change.
#include "fabcore/least_squares.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "fabcore/error.h"

namespace fabcore {

namespace {

// Calls visit(p, q, a_i, a_j) for every pair of free unknowns (i, j) of one row with free
// positions q <= p: the lower-triangle products the row adds to A^T W A. The pattern, the
// slot table and the assembly all walk the pairs in this one order.
template <typename Row, typename Visit>
void for_each_lower_product(const Row& row, const std::vector<Eigen::Index>& free_position, Visit&& visit) {
  for (const auto& [first, first_value] : row) {
    const Eigen::Index p = free_position[static_cast<size_t>(first)];
    if (p < 0) continue;
    for (const auto& [second, second_value] : row) {
      const Eigen::Index q = free_position[static_cast<size_t>(second)];
      if (q < 0 || q > p) continue;
      visit(p, q, first_value, second_value);
    }
  }
}

std::string scientific(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", value);
  return text;
}

std::string count_text(Eigen::Index count, const char* what) {
  return std::to_string(count) + " " + what;
}

}  // namespace

LeastSquares::LeastSquares(Eigen::Index unknowns, Eigen::Index columns)
    : unknowns_(unknowns), columns_(columns) {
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
  std::vector<std::pair<Eigen::Index, double>> merged = coefficients;
  std::sort(merged.begin(), merged.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  size_t kept = 0;
  for (size_t k = 0; k < merged.size(); ++k) {
    if (kept > 0 && merged[kept - 1].first == merged[k].first) {
      merged[kept - 1].second += merged[k].second;
    } else {
      merged[kept++] = merged[k];
    }
  }
  merged.resize(kept);
  row_coefficients_.push_back(std::move(merged));
  rhs_.push_back(rhs);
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
  rhs_[static_cast<size_t>(row)] = rhs;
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
  const Eigen::Index free_count = static_cast<Eigen::Index>(free_unknowns_.size());

  // The diagonal is always in the pattern, so an unknown no row touches shows up as a
  // zero pivot that assemble_matrix() can name.
  std::vector<Eigen::Triplet<double, int>> entries;
  for (Eigen::Index position = 0; position < free_count; ++position) {
    entries.emplace_back(static_cast<int>(position), static_cast<int>(position), 0.0);
  }
  for (const auto& row : row_coefficients_) {
    for_each_lower_product(row, free_position_, [&](Eigen::Index p, Eigen::Index q, double, double) {
      entries.emplace_back(static_cast<int>(p), static_cast<int>(q), 0.0);
    });
  }
  normal_matrix_.resize(free_count, free_count);
  normal_matrix_.setFromTriplets(entries.begin(), entries.end());
  normal_matrix_.makeCompressed();

  // Slot of each product in valuePtr(), in the order assemble_matrix() visits them.
  const int* starts = normal_matrix_.outerIndexPtr();
  const int* inner = normal_matrix_.innerIndexPtr();
  row_slots_.assign(row_coefficients_.size(), {});
  for (size_t r = 0; r < row_coefficients_.size(); ++r) {
    const auto& row = row_coefficients_[r];
    auto& slots = row_slots_[r];
    for_each_lower_product(row, free_position_, [&](Eigen::Index p, Eigen::Index q, double, double) {
      const int* begin = inner + starts[q];
      const int* end = inner + starts[q + 1];
      const int* found = std::lower_bound(begin, end, static_cast<int>(p));
      slots.push_back(static_cast<int>(found - inner));
    });
  }
  if (free_count > 0) solver_.analyse(normal_matrix_);
  structure_changed_ = false;
  weights_changed_ = true;
}

void LeastSquares::assemble_matrix() {
  double* values = normal_matrix_.valuePtr();
  std::fill(values, values + normal_matrix_.nonZeros(), 0.0);
  for (size_t r = 0; r < row_coefficients_.size(); ++r) {
    const auto& row = row_coefficients_[r];
    const double weight = weights_[r];
    const int* slot = row_slots_[r].data();
    for_each_lower_product(row, free_position_,
                           [&](Eigen::Index, Eigen::Index, double first_value, double second_value) {
                             values[*slot++] += weight * first_value * second_value;
                           });
  }
  // In the lower triangle the diagonal is the first entry of each column.
  const int* starts = normal_matrix_.outerIndexPtr();
  for (size_t position = 0; position < free_unknowns_.size(); ++position) {
    if (values[starts[position]] <= 0.0) {
      throw NumericalError(
          "LeastSquares::solve: unknown " + std::to_string(free_unknowns_[position]) +
          " is not determined: no row with a nonzero weight and coefficient involves it; "
          "add a row for it or fix it");
    }
  }
}

Eigen::MatrixXd LeastSquares::assemble_rhs() const {
  Eigen::MatrixXd rhs =
      Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(free_unknowns_.size()), columns_);
  Eigen::RowVectorXd target(columns_);
  for (size_t r = 0; r < row_coefficients_.size(); ++r) {
    const auto& row = row_coefficients_[r];
    target = rhs_[r];
    for (const auto& [index, value] : row) {
      if (fixed_[static_cast<size_t>(index)]) target -= value * fixed_values_.row(index);
    }
    const double weight = weights_[r];
    for (const auto& [index, value] : row) {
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
  for (size_t r = 0; r < row_coefficients_.size(); ++r) {
    residual = -rhs_[r];
    for (const auto& [index, value] : row_coefficients_[r]) residual += value * x.row(index);
    total += weights_[r] * residual.squaredNorm();
  }
  return total;
}

}  // namespace fabcore
