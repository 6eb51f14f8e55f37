// Benchmarks of SparseCholesky on the 7-point Laplacian of an n x n x n grid with Dirichlet
// neighbours eliminated (diagonal 6, so symmetric positive definite):
//   Cholesky/analyse+factor/N  symbolic analysis (fill-reducing ordering) + numeric factor
//   Cholesky/refactor/N        numeric factorisation reusing the analysis
// N is the number of unknowns, n^3. And on the 5-point connection Laplacian of an m x m
// periodic grid (a torus, like a cross-field's system on a closed surface) with a unit
// phase per edge, N = m^2 complex unknowns, analysis + factorisation by ordering:
//   Cholesky2D/<ordering>/N           complex Hermitian
//   Cholesky2D/<ordering>-real/N      its real symmetric 2N x 2N form
#include "fabcore/sparse_cholesky.h"
#include "hermitian_support.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <complex>
#include <random>
#include <string>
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

struct ConnectionLaplacian {
  fabcore::ComplexSparseMatrix complex_matrix;
  fabcore::SparseMatrix real_form;
};

ConnectionLaplacian torus_connection_laplacian(int side) {
  using Complex = std::complex<double>;
  std::mt19937 generator(7);
  std::uniform_real_distribution<double> angle(-3.14, 3.14);
  std::vector<Eigen::Triplet<Complex, int>> entries;
  auto add = [&](int row, int column, Complex value) { entries.emplace_back(row, column, value); };
  const auto index = [side](int i, int j) { return ((j + side) % side) * side + (i + side) % side; };
  for (int j = 0; j < side; ++j) {
    for (int i = 0; i < side; ++i) {
      add(index(i, j), index(i, j), Complex(4.0 + 1e-3, 0.0));
      for (const int neighbour : {index(i + 1, j), index(i, j + 1)}) {
        const Complex value = -std::polar(1.0, angle(generator));
        add(neighbour, index(i, j), value);
        add(index(i, j), neighbour, std::conj(value));
      }
    }
  }
  const int size = side * side;
  ConnectionLaplacian system;
  system.complex_matrix.resize(size, size);
  system.complex_matrix.setFromTriplets(entries.begin(), entries.end());
  system.real_form = fabcore::test_grids::real_symmetric_form(system.complex_matrix);
  return system;
}

template <bool complex_values>
void connection_analyse_and_factor(benchmark::State& state, fabcore::CholeskyOrdering ordering) {
  const int side = static_cast<int>(std::lround(std::sqrt(static_cast<double>(state.range(0)))));
  const ConnectionLaplacian system = torus_connection_laplacian(side);
  fabcore::SparseCholesky solver({ordering, fabcore::CholeskyMethod::automatic});
  for (auto _ : state) {
    if constexpr (complex_values) {
      solver.compute(system.complex_matrix);
    } else {
      solver.compute(system.real_form);
    }
    benchmark::DoNotOptimize(solver.factorised());
  }
  state.counters["factor_nonzeros"] = static_cast<double>(solver.factor_nonzeros());
  state.counters["supernodal"] = solver.supernodal() ? 1.0 : 0.0;
}

[[maybe_unused]] const bool registered_2d = [] {
  for (const auto& [name, ordering] : {std::pair{"automatic", fabcore::CholeskyOrdering::automatic},
                                       std::pair{"amd", fabcore::CholeskyOrdering::amd},
                                       std::pair{"metis", fabcore::CholeskyOrdering::metis},
                                       std::pair{"nested_dissection", fabcore::CholeskyOrdering::nested_dissection}}) {
    const fabcore::CholeskyOrdering chosen = ordering;
    benchmark::RegisterBenchmark((std::string("Cholesky2D/") + name).c_str(),
                                 [chosen](benchmark::State& state) { connection_analyse_and_factor<true>(state, chosen); })
        ->Arg(100 * 100)
        ->Arg(224 * 224)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark((std::string("Cholesky2D/") + name + "-real").c_str(),
                                 [chosen](benchmark::State& state) { connection_analyse_and_factor<false>(state, chosen); })
        ->Arg(100 * 100)
        ->Arg(224 * 224)
        ->Unit(benchmark::kMillisecond);
  }
  return true;
}();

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
