// Benchmarks of SparseCholesky on the 7-point Laplacian of an n x n x n grid with Dirichlet
// neighbours eliminated (diagonal 6, so symmetric positive definite):
//   Cholesky/analyse+factor/N  symbolic analysis (fill-reducing ordering) + numeric factor
//   Cholesky/refactor/N        numeric factorisation reusing the analysis
// N is the number of unknowns, n^3.
#include "fabcore/sparse_cholesky.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <utility>
#include <vector>

namespace {

fabcore::SparseMatrix grid_laplacian(int side, double diagonal) {
  std::vector<Eigen::Triplet<double, int>> entries;
  const auto index = [side](int i, int j, int k) { return (k * side + j) * side + i; };
  for (int k = 0; k < side; ++k) {
    for (int j = 0; j < side; ++j) {
      for (int i = 0; i < side; ++i) {
        const int row = index(i, j, k);
        entries.emplace_back(row, row, diagonal);
        if (i > 0) entries.emplace_back(row, index(i - 1, j, k), -1.0);
        if (j > 0) entries.emplace_back(row, index(i, j - 1, k), -1.0);
        if (k > 0) entries.emplace_back(row, index(i, j, k - 1), -1.0);
      }
    }
  }
  // The lower triangle is all SparseCholesky reads.
  const int size = side * side * side;
  fabcore::SparseMatrix matrix(size, size);
  matrix.setFromTriplets(entries.begin(), entries.end());
  return matrix;
}

int side_of(benchmark::State& state) {
  return static_cast<int>(std::lround(std::cbrt(static_cast<double>(state.range(0)))));
}

void analyse_and_factor(benchmark::State& state) {
  const fabcore::SparseMatrix matrix = grid_laplacian(side_of(state), 6.0);
  fabcore::SparseCholesky solver;
  for (auto _ : state) {
    solver.compute(matrix);
    benchmark::DoNotOptimize(solver.factorised());
  }
  state.counters["factor_nonzeros"] = static_cast<double>(solver.factor_nonzeros());
}

void refactor(benchmark::State& state) {
  // Alternate two shifts so every iteration factorises new values.
  const fabcore::SparseMatrix first = grid_laplacian(side_of(state), 6.0);
  const fabcore::SparseMatrix second = grid_laplacian(side_of(state), 6.5);
  fabcore::SparseCholesky solver;
  solver.compute(first);
  bool use_second = true;
  for (auto _ : state) {
    solver.factorise(use_second ? second : first);
    use_second = !use_second;
    benchmark::DoNotOptimize(solver.factorised());
  }
  state.counters["factor_nonzeros"] = static_cast<double>(solver.factor_nonzeros());
  state.counters["refactorisations"] = solver.refactorisations();
}

[[maybe_unused]] const bool registered = [] {
  for (const auto& [name, function] :
       {std::pair{"Cholesky/analyse+factor", &analyse_and_factor},
        std::pair{"Cholesky/refactor", &refactor}}) {
    benchmark::RegisterBenchmark(name, function)
        ->Arg(16 * 16 * 16)
        ->Arg(32 * 32 * 32)
        ->Unit(benchmark::kMillisecond);
  }
  return true;
}();

}  // namespace
