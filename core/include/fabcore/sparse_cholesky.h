// SparseCholesky: a thin wrapper over CHOLMOD (Chen, Davis, Hager, Rajamanickam 2008) for
// symmetric positive definite systems that are solved many times. analyse() fixes the
// sparsity pattern and its fill-reducing ordering once; factorise() takes new values of
// the same pattern and reuses that symbolic analysis. A matrix that is not positive
// definite raises NumericalError, never a garbage solution. Complex Hermitian positive
// definite matrices are factorised as such (half the unknowns and a quarter of the entries
// of their real symmetric form). CHOLMOD stays out of this header, so consumers of fabcore
// need no SuiteSparse headers.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <complex>
#include <cstdint>
#include <memory>
#include <vector>

namespace fabcore {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
using ComplexSparseMatrix = Eigen::SparseMatrix<std::complex<double>, Eigen::ColMajor, int>;

// Fill-reducing ordering of the analysis. automatic is CHOLMOD's default: AMD, and METIS
// as well (keeping the sparser factor) when AMD's factor is very dense. METIS (nested
// dissection by graph partitioning) gives less fill on large 2D and 3D meshes but costs
// more to compute; nested_dissection is CHOLMOD's own, METIS-based and constrained by CAMD.
// natural keeps the columns' order (up to CHOLMOD's postordering of the elimination tree);
// given is an ordering the caller passes to analyse().
enum class CholeskyOrdering { automatic, natural, amd, metis, nested_dissection, given };
// Numeric method: automatic lets CHOLMOD choose (supernodal when the factor is dense
// enough for dense-matrix kernels to pay).
enum class CholeskyMethod { automatic, simplicial, supernodal };

struct CholeskyOptions {
  CholeskyOrdering ordering = CholeskyOrdering::automatic;
  CholeskyMethod method = CholeskyMethod::automatic;
};

// One object holds one factorisation; it is movable, not copyable. solve() is const but
// uses CHOLMOD workspace inside the object, so one object must not be solved from several
// threads at once (use one object per thread). Objects in different threads may be used at
// once; their supernodal factorisations and solves take turns in the BLAS, which need not
// be safe from two threads (Debian's single-threaded OpenBLAS is not).
class SparseCholesky {
public:
  SparseCholesky();
  explicit SparseCholesky(const CholeskyOptions& options);
  ~SparseCholesky();
  SparseCholesky(SparseCholesky&&) noexcept;
  SparseCholesky& operator=(SparseCholesky&&) noexcept;
  SparseCholesky(const SparseCholesky&) = delete;
  SparseCholesky& operator=(const SparseCholesky&) = delete;

  // Symbolic analysis of the pattern of `matrix` (only its lower triangle is read).
  // Throws InputError for a non-square matrix.
  void analyse(const SparseMatrix& matrix);
  // The same with a fill-reducing ordering from the caller (ordering[k] is the column
  // eliminated k-th, a permutation of 0 .. rows - 1; InputError otherwise). With the
  // automatic ordering option CHOLMOD also tries its own and keeps the sparsest factor;
  // with any other option the ordering is used as given.
  void analyse(const SparseMatrix& matrix, const std::vector<int>& ordering);
  // Numeric factorisation; the pattern must be the analysed one (analyses first if none).
  // Throws NumericalError if the matrix is not positive definite, naming the column;
  // InputError for a non-finite entry or a lower-triangle pattern that is not the
  // analysed one.
  void factorise(const SparseMatrix& matrix);
  // analyse + factorise.
  void compute(const SparseMatrix& matrix);
  // The same for a complex Hermitian matrix (only its lower triangle is read; the
  // imaginary parts of its diagonal must be zero). A complex factorisation takes complex
  // right-hand sides.
  void analyse(const ComplexSparseMatrix& matrix);
  void analyse(const ComplexSparseMatrix& matrix, const std::vector<int>& ordering);
  void factorise(const ComplexSparseMatrix& matrix);
  void compute(const ComplexSparseMatrix& matrix);
  // Any other sparse expression, evaluated into a real or complex matrix by its scalar.
  template <typename Derived>
  void analyse(const Eigen::SparseMatrixBase<Derived>& expression) {
    analyse(evaluate(expression));
  }
  template <typename Derived>
  void analyse(const Eigen::SparseMatrixBase<Derived>& expression, const std::vector<int>& ordering) {
    analyse(evaluate(expression), ordering);
  }
  template <typename Derived>
  void factorise(const Eigen::SparseMatrixBase<Derived>& expression) {
    factorise(evaluate(expression));
  }
  template <typename Derived>
  void compute(const Eigen::SparseMatrixBase<Derived>& expression) {
    compute(evaluate(expression));
  }

  // Solves A x = b for one or several right-hand sides (columns of b). Throws InputError
  // if nothing is factorised, the row count differs from the matrix's, or b is not finite.
  // A complex b on a real factorisation is solved in its real and imaginary parts; a real
  // b on a complex factorisation raises InputError.
  Eigen::VectorXd solve(const Eigen::VectorXd& rhs) const;
  Eigen::MatrixXd solve(const Eigen::MatrixXd& rhs) const;
  Eigen::VectorXcd solve(const Eigen::VectorXcd& rhs) const;
  Eigen::MatrixXcd solve(const Eigen::MatrixXcd& rhs) const;
  // Any other dense expression: a vector result for a one-column type, else a matrix.
  template <typename Derived>
  auto solve(const Eigen::MatrixBase<Derived>& rhs) const {
    if constexpr (Eigen::NumTraits<typename Derived::Scalar>::IsComplex) {
      if constexpr (Derived::ColsAtCompileTime == 1) {
        return solve(Eigen::VectorXcd(rhs));
      } else {
        return solve(Eigen::MatrixXcd(rhs));
      }
    } else if constexpr (Derived::ColsAtCompileTime == 1) {
      return solve(Eigen::VectorXd(rhs));
    } else {
      return solve(Eigen::MatrixXd(rhs));
    }
  }

  bool analysed() const;
  bool factorised() const;
  // Whether the analysed matrix is complex Hermitian.
  bool is_complex() const;
  const CholeskyOptions& options() const;
  // The ordering the last analysis used (with automatic: the one CHOLMOD kept);
  // automatic if nothing is analysed.
  CholeskyOrdering ordering_used() const;
  // Whether the last factorisation is supernodal.
  bool supernodal() const;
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
  template <typename Derived>
  static auto evaluate(const Eigen::SparseMatrixBase<Derived>& expression) {
    if constexpr (Eigen::NumTraits<typename Derived::Scalar>::IsComplex) {
      return ComplexSparseMatrix(expression);
    } else {
      return SparseMatrix(expression);
    }
  }
  template <typename Scalar>
  void analyse_matrix(const Eigen::SparseMatrix<Scalar, Eigen::ColMajor, int>& matrix,
                      const std::vector<int>* ordering);
  template <typename Scalar>
  void factorise_matrix(const Eigen::SparseMatrix<Scalar, Eigen::ColMajor, int>& matrix);
  void check_solvable(Eigen::Index rows, bool finite, bool complex_rhs) const;
  CholeskyOptions options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fabcore
