// SparseCholesky over the CHOLMOD C interface (SuiteSparse). The caller's matrix is copied
// into a lower-triangular compressed-column array once per call (CHOLMOD reads only the
// lower triangle, stype = -1); that copy doubles as the check that the pattern is the
// analysed one. The factor is always LL' (final_ll), so an indefinite matrix is detected
// at the failing pivot instead of producing an LDL' factor with negative entries in D.
// Complex Hermitian matrices are passed as CHOLMOD_COMPLEX (interleaved real and
// imaginary parts, the layout of std::complex<double>).
#include "fabcore/sparse_cholesky.h"

#include <cholmod.h>
#include <omp.h>

#include <cmath>
#include <complex>
#include <cstring>
#include <limits>
#include <mutex>
#include <new>
#include <string>
#include <vector>

#include "fabcore/error.h"

namespace fabcore {

namespace {

// Debian's CHOLMOD runs the copy and zeroing loops of its supernodal factorisation with a
// fixed 4 threads (CHOLMOD_OMP_NUM_THREADS at its build), whatever the caller's thread count:
// on 2 cores, and beside the caller's own threads, the waking and waiting of those threads
// cost more than the loops (devfab's morph of a 20 000-face torus, one thread: 5.95 s to
// 4.20 s without them). Its arithmetic is in BLAS, so the factor is the same either way.
// No parallel region can be active on the calling thread while this is alive (the ICV
// is per thread: other threads keep theirs).
class SerialOpenMP {
public:
  SerialOpenMP() : previous_(omp_get_max_active_levels()) { omp_set_max_active_levels(0); }
  ~SerialOpenMP() { omp_set_max_active_levels(previous_); }
  SerialOpenMP(const SerialOpenMP&) = delete;
  SerialOpenMP& operator=(const SerialOpenMP&) = delete;

private:
  int previous_;
};

// The BLAS the supernodal factorisation and solves call need not be safe to call from two
// threads at once: Debian's single-threaded OpenBLAS (libopenblas0-serial, "SINGLE_THREADED"
// in its configuration) shares its work buffers without a lock. Two supernodal solvers of a
// 4 096-unknown grid Laplacian in two threads gave solutions off by up to 0.85 (five runs of
// five; test SupernodalSolversInTwoThreadsMatchOneAtATime), and two of devfab's morphs
// factorised side by side came out singular. Supernodal factorisations and solves therefore
// take turns; simplicial ones (no BLAS) do not wait.
std::mutex& blas_mutex() {
  static std::mutex mutex;
  return mutex;
}

// The exception for a failed CHOLMOD call at `stage`, from common.status.
[[noreturn]] void throw_cholmod_failure(const cholmod_common& common, const char* stage) {
  if (common.status == CHOLMOD_OUT_OF_MEMORY) throw std::bad_alloc();
  if (common.status == CHOLMOD_NOT_INSTALLED) {
    throw InputError(std::string("SparseCholesky: CHOLMOD ") + stage +
                     ": this CHOLMOD was built without the requested ordering (METIS); "
                     "choose CholeskyOrdering::amd");
  }
  throw NumericalError(std::string("SparseCholesky: CHOLMOD ") + stage + " failed with status " +
                       std::to_string(common.status));
}

}  // namespace

struct SparseCholesky::Impl {
  cholmod_common common{};
  cholmod_factor* factor = nullptr;
  int size = 0;
  // Lower triangle of the analysed matrix, compressed by columns; a complex matrix keeps
  // two doubles per entry.
  std::vector<int> column_starts;
  std::vector<int> row_indices;
  std::vector<double> values;
  bool is_complex = false;
  bool is_analysed = false;
  bool is_factorised = false;
  int factorisations_since_analysis = 0;
  int analysis_count = 0;
  Eigen::Index failed_column = -1;
  double factor_nonzeros = 0.0;

  explicit Impl(const CholeskyOptions& options) {
    cholmod_start(&common);
    // The library must never print or call back: failures are reported as exceptions.
    common.print = 0;
    common.error_handler = nullptr;
    common.final_ll = 1;
    if (options.ordering != CholeskyOrdering::automatic) {
      common.nmethods = 1;
      common.method[0].ordering = cholmod_ordering(options.ordering);
    }
    if (options.method == CholeskyMethod::simplicial) common.supernodal = CHOLMOD_SIMPLICIAL;
    if (options.method == CholeskyMethod::supernodal) common.supernodal = CHOLMOD_SUPERNODAL;
  }
  static int cholmod_ordering(CholeskyOrdering ordering) {
    switch (ordering) {
      case CholeskyOrdering::natural: return CHOLMOD_NATURAL;
      case CholeskyOrdering::amd: return CHOLMOD_AMD;
      case CholeskyOrdering::metis: return CHOLMOD_METIS;
      case CholeskyOrdering::nested_dissection: return CHOLMOD_NESDIS;
      case CholeskyOrdering::given: return CHOLMOD_GIVEN;
      case CholeskyOrdering::automatic: break;
    }
    return CHOLMOD_AMD;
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
    view.xtype = !with_values ? CHOLMOD_PATTERN : is_complex ? CHOLMOD_COMPLEX : CHOLMOD_REAL;
    view.dtype = CHOLMOD_DOUBLE;
    view.sorted = 1;
    view.packed = 1;
    return view;
  }

  void throw_library_failure(const char* stage) const { throw_cholmod_failure(common, stage); }
};

namespace {

template <typename Matrix>
void require_square(const Matrix& matrix, const char* caller) {
  if (matrix.rows() != matrix.cols()) {
    throw InputError(std::string("SparseCholesky::") + caller + ": the matrix is " +
                     std::to_string(matrix.rows()) + " x " + std::to_string(matrix.cols()) +
                     ", but a Cholesky factorisation needs a square (symmetric) matrix");
  }
}

std::string entry_name(Eigen::Index row, Eigen::Index column) {
  return "(" + std::to_string(row) + ", " + std::to_string(column) + ")";
}

template <typename Scalar>
constexpr bool is_complex_scalar = Eigen::NumTraits<Scalar>::IsComplex;

void append_value(std::vector<double>& values, double value) { values.push_back(value); }
void append_value(std::vector<double>& values, const std::complex<double>& value) {
  values.push_back(value.real());
  values.push_back(value.imag());
}
bool is_finite(double value) { return std::isfinite(value); }
bool is_finite(const std::complex<double>& value) {
  return std::isfinite(value.real()) && std::isfinite(value.imag());
}
std::string value_text(double value) { return std::to_string(value); }
std::string value_text(const std::complex<double>& value) {
  return std::to_string(value.real()) + (value.imag() < 0 ? " - " : " + ") +
         std::to_string(std::abs(value.imag())) + "i";
}

// Copies the lower triangle of `matrix` into a fresh pattern (and values).
template <typename Scalar>
void extract_lower(const Eigen::SparseMatrix<Scalar, Eigen::ColMajor, int>& matrix,
                   std::vector<int>& column_starts, std::vector<int>& row_indices,
                   std::vector<double>& values) {
  using Matrix = Eigen::SparseMatrix<Scalar, Eigen::ColMajor, int>;
  const Eigen::Index size = matrix.cols();
  column_starts.assign(static_cast<size_t>(size) + 1, 0);
  row_indices.clear();
  values.clear();
  row_indices.reserve(static_cast<size_t>(matrix.nonZeros() / 2 + size));
  values.reserve(row_indices.capacity() * (is_complex_scalar<Scalar> ? 2 : 1));
  for (Eigen::Index column = 0; column < size; ++column) {
    Eigen::Index previous_row = -1;
    for (typename Matrix::InnerIterator it(matrix, column); it; ++it) {
      if (it.row() <= previous_row) {
        throw InputError("SparseCholesky::analyse: the row indices of column " +
                         std::to_string(column) +
                         " are not strictly increasing; pass a matrix built by Eigen "
                         "(setFromTriplets or insert)");
      }
      previous_row = it.row();
      if (it.row() < column) continue;
      row_indices.push_back(static_cast<int>(it.row()));
      append_value(values, it.value());
    }
    column_starts[static_cast<size_t>(column) + 1] = static_cast<int>(row_indices.size());
  }
}

}  // namespace

SparseCholesky::SparseCholesky() : SparseCholesky(CholeskyOptions{}) {}
SparseCholesky::SparseCholesky(const CholeskyOptions& options)
    : options_(options), impl_(std::make_unique<Impl>(options)) {}
SparseCholesky::~SparseCholesky() = default;
SparseCholesky::SparseCholesky(SparseCholesky&&) noexcept = default;
SparseCholesky& SparseCholesky::operator=(SparseCholesky&&) noexcept = default;

void SparseCholesky::analyse(const SparseMatrix& matrix) { analyse_matrix(matrix, nullptr); }
void SparseCholesky::analyse(const ComplexSparseMatrix& matrix) { analyse_matrix(matrix, nullptr); }
void SparseCholesky::analyse(const SparseMatrix& matrix, const std::vector<int>& ordering) {
  analyse_matrix(matrix, &ordering);
}
void SparseCholesky::analyse(const ComplexSparseMatrix& matrix, const std::vector<int>& ordering) {
  analyse_matrix(matrix, &ordering);
}
void SparseCholesky::factorise(const SparseMatrix& matrix) { factorise_matrix(matrix); }
void SparseCholesky::factorise(const ComplexSparseMatrix& matrix) { factorise_matrix(matrix); }

template <typename Scalar>
void SparseCholesky::analyse_matrix(const Eigen::SparseMatrix<Scalar, Eigen::ColMajor, int>& matrix,
                                    const std::vector<int>* ordering) {
  require_square(matrix, "analyse");
  if (ordering != nullptr) {
    bool valid = ordering->size() == static_cast<size_t>(matrix.rows());
    std::vector<char> seen(valid ? ordering->size() : 0, 0);
    for (size_t k = 0; valid && k < ordering->size(); ++k) {
      const int column = (*ordering)[k];
      valid = column >= 0 && static_cast<size_t>(column) < ordering->size() && !seen[static_cast<size_t>(column)];
      if (valid) seen[static_cast<size_t>(column)] = 1;
    }
    if (!valid) {
      throw InputError("SparseCholesky::analyse: the ordering is not a permutation of the " +
                       std::to_string(matrix.rows()) + " columns");
    }
  } else if (options_.ordering == CholeskyOrdering::given) {
    throw InputError(
        "SparseCholesky::analyse: CholeskyOrdering::given needs the ordering passed to "
        "analyse(matrix, ordering)");
  }
  if (matrix.rows() > static_cast<Eigen::Index>(std::numeric_limits<int>::max() / 2)) {
    throw InputError("SparseCholesky::analyse: " + std::to_string(matrix.rows()) +
                     " rows is more than the 32-bit index interface takes");
  }
  if (!impl_) impl_ = std::make_unique<Impl>(options_);
  Impl& impl = *impl_;
  cholmod_free_factor(&impl.factor, &impl.common);
  impl.is_analysed = false;
  impl.is_factorised = false;
  impl.factorisations_since_analysis = 0;
  impl.failed_column = -1;
  impl.factor_nonzeros = 0.0;
  impl.size = static_cast<int>(matrix.rows());
  impl.is_complex = is_complex_scalar<Scalar>;
  extract_lower(matrix, impl.column_starts, impl.row_indices, impl.values);
  if (impl.size > 0) {
    cholmod_sparse view = impl.lower_view(false);
    impl.common.status = CHOLMOD_OK;
    if (ordering == nullptr) {
      impl.factor = cholmod_analyze(&view, &impl.common);
    } else {
      // CHOLMOD's default strategy tries a user ordering first; any chosen option means it alone.
      const int methods = impl.common.nmethods;
      const int method = impl.common.method[0].ordering;
      if (options_.ordering != CholeskyOrdering::automatic) {
        impl.common.nmethods = 1;
        impl.common.method[0].ordering = CHOLMOD_GIVEN;
      }
      impl.factor = cholmod_analyze_p(&view, const_cast<int*>(ordering->data()), nullptr, 0, &impl.common);
      impl.common.nmethods = methods;
      impl.common.method[0].ordering = method;
    }
    if (impl.factor == nullptr) impl.throw_library_failure("analysis");
    impl.factor_nonzeros = impl.common.lnz;
  }
  impl.is_analysed = true;
  ++impl.analysis_count;
}

template <typename Scalar>
void SparseCholesky::factorise_matrix(const Eigen::SparseMatrix<Scalar, Eigen::ColMajor, int>& matrix) {
  using Matrix = Eigen::SparseMatrix<Scalar, Eigen::ColMajor, int>;
  constexpr bool complex_values = is_complex_scalar<Scalar>;
  require_square(matrix, "factorise");
  if (!analysed()) analyse(matrix);
  Impl& impl = *impl_;
  if (impl.is_complex != complex_values) {
    throw InputError(std::string("SparseCholesky::factorise: the analysed matrix is ") +
                     (impl.is_complex ? "complex" : "real") + " but this one is " +
                     (complex_values ? "complex" : "real") + "; call analyse() for it");
  }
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
    for (typename Matrix::InnerIterator it(matrix, column); it; ++it) {
      if (it.row() < column) continue;
      if (position >= stored || impl.row_indices[position] != it.row()) {
        throw InputError("SparseCholesky::factorise: entry " + entry_name(it.row(), column) +
                         " is not where the analysed pattern has its entries; call "
                         "analyse() for a new pattern");
      }
      if (!is_finite(it.value())) {
        throw InputError("SparseCholesky::factorise: entry " + entry_name(it.row(), column) +
                         " is not finite (" + value_text(it.value()) + ")");
      }
      if constexpr (complex_values) {
        if (it.row() == column && it.value().imag() != 0.0) {
          throw InputError("SparseCholesky::factorise: diagonal entry " +
                           entry_name(it.row(), column) + " is " + value_text(it.value()) +
                           ", but a Hermitian matrix has a real diagonal");
        }
        impl.values[2 * position] = it.value().real();
        impl.values[2 * position + 1] = it.value().imag();
        ++position;
      } else {
        impl.values[position++] = it.value();
      }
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
    std::unique_lock<std::mutex> blas(blas_mutex(), std::defer_lock);
    if (impl.factor->is_super) blas.lock();
    const SerialOpenMP serial;
    const int ok = cholmod_factorize(&view, impl.factor, &impl.common);
    blas = {};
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

void SparseCholesky::compute(const ComplexSparseMatrix& matrix) {
  analyse(matrix);
  factorise(matrix);
}

namespace {

// Solves with the factor for a dense right-hand side of `columns` columns whose values
// (interleaved real and imaginary parts when `complex_values`) are at `rhs`, into `out`.
void cholmod_solve_into(cholmod_factor* factor, cholmod_common& common, const double* rhs,
                        Eigen::Index rows, Eigen::Index columns, bool complex_values,
                        double* out) {
  cholmod_dense view{};
  view.nrow = static_cast<size_t>(rows);
  view.ncol = static_cast<size_t>(columns);
  view.nzmax = static_cast<size_t>(rows * columns);
  view.d = static_cast<size_t>(rows);
  // cholmod_solve reads B only; the interface is not const-qualified.
  view.x = const_cast<double*>(rhs);
  view.z = nullptr;
  view.xtype = complex_values ? CHOLMOD_COMPLEX : CHOLMOD_REAL;
  view.dtype = CHOLMOD_DOUBLE;
  common.status = CHOLMOD_OK;
  std::unique_lock<std::mutex> blas(blas_mutex(), std::defer_lock);
  if (factor->is_super) blas.lock();
  cholmod_dense* result = cholmod_solve(CHOLMOD_A, factor, &view, &common);
  blas = {};
  if (result == nullptr) throw_cholmod_failure(common, "solve");
  std::memcpy(out, result->x,
              sizeof(double) * static_cast<size_t>(rows * columns) * (complex_values ? 2 : 1));
  cholmod_free_dense(&result, &common);
}

}  // namespace

void SparseCholesky::check_solvable(Eigen::Index rows, bool finite, bool complex_rhs) const {
  if (!factorised()) {
    throw InputError(
        "SparseCholesky::solve: no factorisation; call compute() or factorise() first");
  }
  if (rows != impl_->size) {
    throw InputError("SparseCholesky::solve: the right-hand side has " +
                     std::to_string(rows) + " rows but the matrix has " +
                     std::to_string(impl_->size));
  }
  if (!finite) {
    throw InputError("SparseCholesky::solve: the right-hand side has a non-finite entry");
  }
  if (impl_->is_complex && !complex_rhs) {
    throw InputError(
        "SparseCholesky::solve: the factorised matrix is complex; pass a complex "
        "right-hand side (Eigen::VectorXcd or Eigen::MatrixXcd)");
  }
}

Eigen::MatrixXd SparseCholesky::solve(const Eigen::MatrixXd& rhs) const {
  check_solvable(rhs.rows(), rhs.allFinite(), false);
  Eigen::MatrixXd solution(rhs.rows(), rhs.cols());
  if (rhs.size() == 0) return solution;
  cholmod_solve_into(impl_->factor, impl_->common, rhs.data(), rhs.rows(), rhs.cols(), false,
                     solution.data());
  return solution;
}

Eigen::VectorXd SparseCholesky::solve(const Eigen::VectorXd& rhs) const {
  const Eigen::MatrixXd solution = solve(Eigen::MatrixXd(rhs));
  return solution.col(0);
}

Eigen::MatrixXcd SparseCholesky::solve(const Eigen::MatrixXcd& rhs) const {
  check_solvable(rhs.rows(), rhs.allFinite(), true);
  Eigen::MatrixXcd solution(rhs.rows(), rhs.cols());
  if (rhs.size() == 0) return solution;
  if (impl_->is_complex) {
    cholmod_solve_into(impl_->factor, impl_->common, reinterpret_cast<const double*>(rhs.data()),
                       rhs.rows(), rhs.cols(), true, reinterpret_cast<double*>(solution.data()));
    return solution;
  }
  // A real matrix: the real and imaginary parts are independent right-hand sides.
  Eigen::MatrixXd parts(rhs.rows(), 2 * rhs.cols());
  parts << rhs.real(), rhs.imag();
  Eigen::MatrixXd solved(parts.rows(), parts.cols());
  cholmod_solve_into(impl_->factor, impl_->common, parts.data(), parts.rows(), parts.cols(), false,
                     solved.data());
  solution.real() = solved.leftCols(rhs.cols());
  solution.imag() = solved.rightCols(rhs.cols());
  return solution;
}

Eigen::VectorXcd SparseCholesky::solve(const Eigen::VectorXcd& rhs) const {
  const Eigen::MatrixXcd solution = solve(Eigen::MatrixXcd(rhs));
  return solution.col(0);
}

bool SparseCholesky::analysed() const { return impl_ && impl_->is_analysed; }
bool SparseCholesky::factorised() const { return impl_ && impl_->is_factorised; }
bool SparseCholesky::is_complex() const { return impl_ && impl_->is_analysed && impl_->is_complex; }
const CholeskyOptions& SparseCholesky::options() const { return options_; }

CholeskyOrdering SparseCholesky::ordering_used() const {
  if (!analysed() || impl_->factor == nullptr) return CholeskyOrdering::automatic;
  switch (impl_->factor->ordering) {
    case CHOLMOD_NATURAL:
    case CHOLMOD_POSTORDERED: return CholeskyOrdering::natural;
    case CHOLMOD_AMD: return CholeskyOrdering::amd;
    case CHOLMOD_METIS: return CholeskyOrdering::metis;
    case CHOLMOD_NESDIS: return CholeskyOrdering::nested_dissection;
    case CHOLMOD_GIVEN: return CholeskyOrdering::given;
    default: return CholeskyOrdering::automatic;
  }
}

bool SparseCholesky::supernodal() const {
  return factorised() && impl_->factor != nullptr && impl_->factor->is_super != 0;
}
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
