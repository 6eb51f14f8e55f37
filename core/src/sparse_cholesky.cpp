// SparseCholesky over the CHOLMOD C interface (SuiteSparse). The caller's matrix is copied
// into a lower-triangular compressed-column array once per call (CHOLMOD reads only the
// lower triangle, stype = -1); that copy doubles as the check that the pattern is the
// analysed one. The factor is always LL' (final_ll), so an indefinite matrix is detected
// at the failing pivot instead of producing an LDL' factor with negative entries in D.
#include "fabcore/sparse_cholesky.h"

#include <cholmod.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <new>
#include <string>
#include <vector>

#include "fabcore/error.h"

namespace fabcore {

struct SparseCholesky::Impl {
  cholmod_common common{};
  cholmod_factor* factor = nullptr;
  int size = 0;
  // Lower triangle of the analysed matrix, compressed by columns.
  std::vector<int> column_starts;
  std::vector<int> row_indices;
  std::vector<double> values;
  bool is_analysed = false;
  bool is_factorised = false;
  int factorisations_since_analysis = 0;
  int analysis_count = 0;
  Eigen::Index failed_column = -1;
  double factor_nonzeros = 0.0;

  Impl() {
    cholmod_start(&common);
    // The library must never print or call back: failures are reported as exceptions.
    common.print = 0;
    common.error_handler = nullptr;
    common.final_ll = 1;
  }
  ~Impl() {
    cholmod_free_factor(&factor, &common);
    cholmod_finish(&common);
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  cholmod_sparse lower_view(bool with_values) {
    cholmod_sparse view{};
    view.nrow = static_cast<size_t>(size);
    view.ncol = static_cast<size_t>(size);
    view.nzmax = row_indices.size();
    view.p = column_starts.data();
    view.i = row_indices.data();
    view.nz = nullptr;
    view.x = with_values ? values.data() : nullptr;
    view.z = nullptr;
    view.stype = -1;
    view.itype = CHOLMOD_INT;
    view.xtype = with_values ? CHOLMOD_REAL : CHOLMOD_PATTERN;
    view.dtype = CHOLMOD_DOUBLE;
    view.sorted = 1;
    view.packed = 1;
    return view;
  }

  void throw_library_failure(const char* stage) const {
    if (common.status == CHOLMOD_OUT_OF_MEMORY) throw std::bad_alloc();
    throw NumericalError(std::string("SparseCholesky: CHOLMOD ") + stage + " failed with status " +
                         std::to_string(common.status));
  }
};

namespace {

void require_square(const SparseMatrix& matrix, const char* caller) {
  if (matrix.rows() != matrix.cols()) {
    throw InputError(std::string("SparseCholesky::") + caller + ": the matrix is " +
                     std::to_string(matrix.rows()) + " x " + std::to_string(matrix.cols()) +
                     ", but a Cholesky factorisation needs a square (symmetric) matrix");
  }
}

std::string entry_name(Eigen::Index row, Eigen::Index column) {
  return "(" + std::to_string(row) + ", " + std::to_string(column) + ")";
}

// Copies the lower triangle of `matrix` into a fresh pattern (and values).
void extract_lower(const SparseMatrix& matrix, std::vector<int>& column_starts,
                   std::vector<int>& row_indices, std::vector<double>& values) {
  const Eigen::Index size = matrix.cols();
  column_starts.assign(static_cast<size_t>(size) + 1, 0);
  row_indices.clear();
  values.clear();
  row_indices.reserve(static_cast<size_t>(matrix.nonZeros() / 2 + size));
  values.reserve(row_indices.capacity());
  for (Eigen::Index column = 0; column < size; ++column) {
    Eigen::Index previous_row = -1;
    for (SparseMatrix::InnerIterator it(matrix, column); it; ++it) {
      if (it.row() <= previous_row) {
        throw InputError("SparseCholesky::analyse: the row indices of column " +
                         std::to_string(column) +
                         " are not strictly increasing; pass a matrix built by Eigen "
                         "(setFromTriplets or insert)");
      }
      previous_row = it.row();
      if (it.row() < column) continue;
      row_indices.push_back(static_cast<int>(it.row()));
      values.push_back(it.value());
    }
    column_starts[static_cast<size_t>(column) + 1] = static_cast<int>(row_indices.size());
  }
}

}  // namespace

SparseCholesky::SparseCholesky() : impl_(std::make_unique<Impl>()) {}
SparseCholesky::~SparseCholesky() = default;
SparseCholesky::SparseCholesky(SparseCholesky&&) noexcept = default;
SparseCholesky& SparseCholesky::operator=(SparseCholesky&&) noexcept = default;

void SparseCholesky::analyse(const SparseMatrix& matrix) {
  require_square(matrix, "analyse");
  if (matrix.rows() > static_cast<Eigen::Index>(std::numeric_limits<int>::max() / 2)) {
    throw InputError("SparseCholesky::analyse: " + std::to_string(matrix.rows()) +
                     " rows is more than the 32-bit index interface takes");
  }
  if (!impl_) impl_ = std::make_unique<Impl>();
  Impl& impl = *impl_;
  cholmod_free_factor(&impl.factor, &impl.common);
  impl.is_analysed = false;
  impl.is_factorised = false;
  impl.factorisations_since_analysis = 0;
  impl.failed_column = -1;
  impl.factor_nonzeros = 0.0;
  impl.size = static_cast<int>(matrix.rows());
  extract_lower(matrix, impl.column_starts, impl.row_indices, impl.values);
  if (impl.size > 0) {
    cholmod_sparse view = impl.lower_view(false);
    impl.common.status = CHOLMOD_OK;
    impl.factor = cholmod_analyze(&view, &impl.common);
    if (impl.factor == nullptr) impl.throw_library_failure("analysis");
    impl.factor_nonzeros = impl.common.lnz;
  }
  impl.is_analysed = true;
  ++impl.analysis_count;
}

void SparseCholesky::factorise(const SparseMatrix& matrix) {
  require_square(matrix, "factorise");
  if (!analysed()) analyse(matrix);
  Impl& impl = *impl_;
  if (matrix.rows() != impl.size) {
    throw InputError("SparseCholesky::factorise: the matrix has " + std::to_string(matrix.rows()) +
                     " rows but the analysed one had " + std::to_string(impl.size) +
                     "; call analyse() for a new pattern");
  }
  impl.is_factorised = false;
  impl.failed_column = -1;
  // Copy the values into the analysed pattern, checking the pattern on the way.
  const size_t stored = impl.row_indices.size();
  size_t position = 0;
  for (Eigen::Index column = 0; column < impl.size; ++column) {
    if (static_cast<size_t>(impl.column_starts[static_cast<size_t>(column)]) != position) {
      throw InputError("SparseCholesky::factorise: the lower triangle of column " +
                       std::to_string(column - 1) +
                       " has a different pattern from the analysed matrix; call analyse() "
                       "for a new pattern");
    }
    for (SparseMatrix::InnerIterator it(matrix, column); it; ++it) {
      if (it.row() < column) continue;
      if (position >= stored || impl.row_indices[position] != it.row()) {
        throw InputError("SparseCholesky::factorise: entry " + entry_name(it.row(), column) +
                         " is not where the analysed pattern has its entries; call "
                         "analyse() for a new pattern");
      }
      if (!std::isfinite(it.value())) {
        throw InputError("SparseCholesky::factorise: entry " + entry_name(it.row(), column) +
                         " is not finite (" + std::to_string(it.value()) + ")");
      }
      impl.values[position++] = it.value();
    }
  }
  if (position != stored) {
    throw InputError("SparseCholesky::factorise: the matrix has " + std::to_string(position) +
                     " entries in its lower triangle but the analysed one had " +
                     std::to_string(stored) + "; call analyse() for a new pattern");
  }
  if (impl.size > 0) {
    cholmod_sparse view = impl.lower_view(true);
    impl.common.status = CHOLMOD_OK;
    const int ok = cholmod_factorize(&view, impl.factor, &impl.common);
    if (!ok || impl.common.status < CHOLMOD_OK) impl.throw_library_failure("factorisation");
    const size_t minor = impl.factor->minor;
    if (impl.common.status == CHOLMOD_NOT_POSDEF || minor < static_cast<size_t>(impl.size)) {
      const int* permutation = static_cast<const int*>(impl.factor->Perm);
      const Eigen::Index column =
          permutation != nullptr ? permutation[minor] : static_cast<Eigen::Index>(minor);
      impl.failed_column = column;
      throw NumericalError(
          "SparseCholesky::factorise: the matrix is not positive definite: the Cholesky "
          "factorisation broke down at column " +
          std::to_string(column) + " (pivot " + std::to_string(minor + 1) + " of " +
          std::to_string(impl.size) +
          " in the fill-reducing order); check the signs, boundary conditions and shift "
          "that should make the matrix symmetric positive definite");
    }
  }
  impl.is_factorised = true;
  ++impl.factorisations_since_analysis;
}

void SparseCholesky::compute(const SparseMatrix& matrix) {
  analyse(matrix);
  factorise(matrix);
}

Eigen::MatrixXd SparseCholesky::solve(const Eigen::MatrixXd& rhs) const {
  if (!factorised()) {
    throw InputError(
        "SparseCholesky::solve: no factorisation; call compute() or factorise() first");
  }
  Impl& impl = *impl_;
  if (rhs.rows() != impl.size) {
    throw InputError("SparseCholesky::solve: the right-hand side has " +
                     std::to_string(rhs.rows()) + " rows but the matrix has " +
                     std::to_string(impl.size));
  }
  if (!rhs.allFinite()) {
    throw InputError("SparseCholesky::solve: the right-hand side has a non-finite entry");
  }
  Eigen::MatrixXd solution(rhs.rows(), rhs.cols());
  if (rhs.size() == 0) return solution;
  cholmod_dense view{};
  view.nrow = static_cast<size_t>(rhs.rows());
  view.ncol = static_cast<size_t>(rhs.cols());
  view.nzmax = static_cast<size_t>(rhs.size());
  view.d = static_cast<size_t>(rhs.rows());
  // cholmod_solve reads B only; the interface is not const-qualified.
  view.x = const_cast<double*>(rhs.data());
  view.z = nullptr;
  view.xtype = CHOLMOD_REAL;
  view.dtype = CHOLMOD_DOUBLE;
  impl.common.status = CHOLMOD_OK;
  cholmod_dense* result = cholmod_solve(CHOLMOD_A, impl.factor, &view, &impl.common);
  if (result == nullptr) impl.throw_library_failure("solve");
  std::memcpy(solution.data(), result->x, sizeof(double) * static_cast<size_t>(rhs.size()));
  cholmod_free_dense(&result, &impl.common);
  return solution;
}

Eigen::VectorXd SparseCholesky::solve(const Eigen::VectorXd& rhs) const {
  const Eigen::MatrixXd solution = solve(Eigen::MatrixXd(rhs));
  return solution.col(0);
}

bool SparseCholesky::analysed() const { return impl_ && impl_->is_analysed; }
bool SparseCholesky::factorised() const { return impl_ && impl_->is_factorised; }
Eigen::Index SparseCholesky::rows() const { return impl_ ? impl_->size : 0; }

int SparseCholesky::refactorisations() const {
  if (!impl_ || impl_->factorisations_since_analysis == 0) return 0;
  return impl_->factorisations_since_analysis - 1;
}

int SparseCholesky::analyses() const { return impl_ ? impl_->analysis_count : 0; }

Eigen::Index SparseCholesky::failed_column() const { return impl_ ? impl_->failed_column : -1; }

double SparseCholesky::reciprocal_condition_estimate() const {
  if (!factorised()) return 0.0;
  if (impl_->size == 0) return 1.0;
  // For an LL' factor cholmod_rcond already squares the ratio of the diagonal of L.
  return cholmod_rcond(impl_->factor, &impl_->common);
}

std::int64_t SparseCholesky::factor_nonzeros() const {
  return impl_ ? static_cast<std::int64_t>(impl_->factor_nonzeros) : 0;
}

}  // namespace fabcore
