// The real symmetric 2n x 2n form of a complex Hermitian matrix, for checking the complex
// Cholesky path against the real one (tests and fabcore-bench): each entry a + ib becomes
// the block [a -b; b a], so x solves A x = b exactly when the interleaved real and
// imaginary parts of x solve the real form with those of b.
#pragma once

#include "fabcore/sparse_cholesky.h"

#include <Eigen/SparseCore>

#include <vector>

namespace fabcore::test_grids {

inline SparseMatrix real_symmetric_form(const ComplexSparseMatrix& matrix) {
  std::vector<Eigen::Triplet<double, int>> entries;
  entries.reserve(4 * static_cast<std::size_t>(matrix.nonZeros()));
  for (int column = 0; column < matrix.outerSize(); ++column) {
    for (ComplexSparseMatrix::InnerIterator it(matrix, column); it; ++it) {
      const int row = static_cast<int>(it.row());
      const std::complex<double> value = it.value();
      entries.emplace_back(2 * row, 2 * column, value.real());
      entries.emplace_back(2 * row + 1, 2 * column, value.imag());
      entries.emplace_back(2 * row, 2 * column + 1, -value.imag());
      entries.emplace_back(2 * row + 1, 2 * column + 1, value.real());
    }
  }
  SparseMatrix real(2 * matrix.rows(), 2 * matrix.cols());
  real.setFromTriplets(entries.begin(), entries.end());
  return real;
}

}  // namespace fabcore::test_grids
