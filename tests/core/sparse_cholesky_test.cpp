// SparseCholesky on cotangent Laplacians of generated meshes (a jittered planar grid with
// Dirichlet boundary, an icosphere with a mass shift) and on 3D grid Laplacians: residuals,
// refactorisation against a fresh factorisation, multi-column solves, indefinite and
// malformed input; every fill-reducing ordering and both numeric methods against a known
// solution; complex Hermitian systems (a connection Laplacian) against their real form.
#include "fabcore/sparse_cholesky.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <complex>
#include <cstdint>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iterator>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "fabcore/error.h"
#include "hermitian_support.h"
#include "test_grids.h"

namespace {

using fabcore::SparseMatrix;
using Triplet = Eigen::Triplet<double, int>;

using fabcore::test_grids::TriangleMesh;
using fabcore::test_grids::jittered_grid;

TriangleMesh icosphere(int levels) {
  TriangleMesh mesh;
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  const double base[12][3] = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                              {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                              {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (const auto& p : base)
    mesh.positions.push_back(Eigen::Vector3d(p[0], p[1], p[2]).normalized());
  mesh.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                    {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                    {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                    {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<int, int>, int> midpoints;
    const auto midpoint = [&](int a, int b) {
      const std::pair<int, int> key(std::min(a, b), std::max(a, b));
      const auto found = midpoints.find(key);
      if (found != midpoints.end()) return found->second;
      mesh.positions.push_back((mesh.positions[a] + mesh.positions[b]).normalized());
      const int index = static_cast<int>(mesh.positions.size()) - 1;
      midpoints.emplace(key, index);
      return index;
    };
    std::vector<std::array<int, 3>> finer;
    for (const auto& [a, b, c] : mesh.triangles) {
      const int ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
      finer.push_back({a, ab, ca});
      finer.push_back({b, bc, ab});
      finer.push_back({c, ca, bc});
      finer.push_back({ab, bc, ca});
    }
    mesh.triangles = std::move(finer);
  }
  mesh.boundary.assign(mesh.positions.size(), false);
  return mesh;
}

// Cotangent Laplacian (positive semidefinite sign convention) and lumped mass matrix.
struct Operators {
  SparseMatrix laplacian;
  SparseMatrix mass;
};

Operators cotangent_operators(const TriangleMesh& mesh) {
  std::vector<Triplet> stiffness, mass;
  for (const auto& triangle : mesh.triangles) {
    const Eigen::Vector3d& p0 = mesh.positions[triangle[0]];
    const Eigen::Vector3d& p1 = mesh.positions[triangle[1]];
    const Eigen::Vector3d& p2 = mesh.positions[triangle[2]];
    const double area = 0.5 * (p1 - p0).cross(p2 - p0).norm();
    for (int corner = 0; corner < 3; ++corner) {
      const int i = triangle[corner], j = triangle[(corner + 1) % 3],
                k = triangle[(corner + 2) % 3];
      const Eigen::Vector3d a = mesh.positions[j] - mesh.positions[i];
      const Eigen::Vector3d b = mesh.positions[k] - mesh.positions[i];
      const double weight = 0.5 * a.dot(b) / a.cross(b).norm();
      stiffness.emplace_back(j, j, weight);
      stiffness.emplace_back(k, k, weight);
      stiffness.emplace_back(j, k, -weight);
      stiffness.emplace_back(k, j, -weight);
      mass.emplace_back(i, i, area / 3.0);
    }
  }
  const int size = static_cast<int>(mesh.positions.size());
  Operators operators;
  operators.laplacian.resize(size, size);
  operators.laplacian.setFromTriplets(stiffness.begin(), stiffness.end());
  operators.mass.resize(size, size);
  operators.mass.setFromTriplets(mass.begin(), mass.end());
  return operators;
}

// Boundary rows and columns replaced by the identity: symmetric positive definite.
SparseMatrix dirichlet_matrix(const SparseMatrix& laplacian, const std::vector<bool>& boundary) {
  std::vector<Triplet> entries;
  for (int column = 0; column < laplacian.outerSize(); ++column) {
    for (SparseMatrix::InnerIterator it(laplacian, column); it; ++it) {
      if (boundary[it.row()] || boundary[column]) continue;
      entries.emplace_back(static_cast<int>(it.row()), column, it.value());
    }
    if (boundary[column]) entries.emplace_back(column, column, 1.0);
  }
  SparseMatrix matrix(laplacian.rows(), laplacian.cols());
  matrix.setFromTriplets(entries.begin(), entries.end());
  return matrix;
}

// 7-point Laplacian of an n^3 grid with Dirichlet neighbours eliminated (diagonal 6).
SparseMatrix grid_laplacian_3d(int n) {
  std::vector<Triplet> entries;
  const auto index = [n](int i, int j, int k) { return (k * n + j) * n + i; };
  for (int k = 0; k < n; ++k) {
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        const int row = index(i, j, k);
        entries.emplace_back(row, row, 6.0);
        if (i > 0) entries.emplace_back(row, index(i - 1, j, k), -1.0);
        if (i + 1 < n) entries.emplace_back(row, index(i + 1, j, k), -1.0);
        if (j > 0) entries.emplace_back(row, index(i, j - 1, k), -1.0);
        if (j + 1 < n) entries.emplace_back(row, index(i, j + 1, k), -1.0);
        if (k > 0) entries.emplace_back(row, index(i, j, k - 1), -1.0);
        if (k + 1 < n) entries.emplace_back(row, index(i, j, k + 1), -1.0);
      }
    }
  }
  SparseMatrix matrix(n * n * n, n * n * n);
  matrix.setFromTriplets(entries.begin(), entries.end());
  return matrix;
}

Eigen::MatrixXd random_matrix(Eigen::Index rows, Eigen::Index columns, unsigned seed) {
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  Eigen::MatrixXd matrix(rows, columns);
  for (Eigen::Index j = 0; j < columns; ++j) {
    for (Eigen::Index i = 0; i < rows; ++i) matrix(i, j) = value(generator);
  }
  return matrix;
}

double relative_residual(const SparseMatrix& matrix, const Eigen::MatrixXd& x,
                         const Eigen::MatrixXd& b) {
  return (matrix * x - b).norm() / b.norm();
}

TEST(SparseCholeskyTest, DirichletGridLaplacianResidualIsTiny) {
  const TriangleMesh mesh = jittered_grid(40, 7);
  const SparseMatrix matrix = dirichlet_matrix(cotangent_operators(mesh).laplacian, mesh.boundary);
  fabcore::SparseCholesky solver;
  solver.compute(matrix);
  EXPECT_TRUE(solver.analysed());
  EXPECT_TRUE(solver.factorised());
  EXPECT_EQ(solver.rows(), matrix.rows());
  EXPECT_GT(solver.factor_nonzeros(), matrix.nonZeros() / 2);
  const Eigen::VectorXd expected = random_matrix(matrix.rows(), 1, 11).col(0);
  const Eigen::VectorXd rhs = matrix * expected;
  const Eigen::VectorXd x = solver.solve(rhs);
  const double residual = relative_residual(matrix, x, rhs);
  std::printf("grid Dirichlet Laplacian, %ld unknowns: relative residual %.3e\n",
              static_cast<long>(matrix.rows()), residual);
  EXPECT_LT(residual, 1e-10);
  EXPECT_LT((x - expected).norm() / expected.norm(), 1e-8);
}

TEST(SparseCholeskyTest, ShiftedSphereLaplacianResidualIsTiny) {
  const TriangleMesh mesh = icosphere(4);
  const Operators operators = cotangent_operators(mesh);
  const SparseMatrix matrix = operators.laplacian + 0.5 * operators.mass;
  fabcore::SparseCholesky solver;
  solver.compute(matrix);
  const Eigen::VectorXd rhs = random_matrix(matrix.rows(), 1, 3).col(0);
  const double residual = relative_residual(matrix, solver.solve(rhs), rhs);
  std::printf("icosphere L + 0.5 M, %ld unknowns: relative residual %.3e\n",
              static_cast<long>(matrix.rows()), residual);
  EXPECT_LT(residual, 1e-10);
}

TEST(SparseCholeskyTest, SupernodalGridLaplacianResidualIsTiny) {
  const SparseMatrix matrix = grid_laplacian_3d(18);
  fabcore::SparseCholesky solver;
  solver.compute(matrix);
  const Eigen::VectorXd rhs = random_matrix(matrix.rows(), 1, 5).col(0);
  const double residual = relative_residual(matrix, solver.solve(rhs), rhs);
  std::printf("3D grid Laplacian, %ld unknowns: relative residual %.3e\n",
              static_cast<long>(matrix.rows()), residual);
  EXPECT_LT(residual, 1e-10);
}

// The threads of this process, from /proc (Linux).
long process_threads() {
  const std::filesystem::directory_iterator tasks("/proc/self/task");
  return std::distance(std::filesystem::begin(tasks), std::filesystem::end(tasks));
}

// CHOLMOD's supernodal factorisation has OpenMP loops with a thread count fixed when it
// was built (4 on Debian); the factorisation runs them on the calling thread alone, and
// gives the caller its parallel regions back afterwards. ctest runs each test in a fresh
// process, where no OpenMP thread exists before the factorisation.
TEST(SparseCholeskyTest, FactorisationStartsNoThreadsAndLeavesTheCallersParallelism) {
  const long before = process_threads();
  if (before != 1) GTEST_SKIP() << "other threads exist already (" << before << "); run the test alone";
  const int levels = omp_get_max_active_levels();
  const SparseMatrix matrix = grid_laplacian_3d(18);  // supernodes of over 300 columns
  fabcore::SparseCholesky solver(fabcore::CholeskyOptions{fabcore::CholeskyOrdering::automatic,
                                                          fabcore::CholeskyMethod::supernodal});
  solver.compute(matrix);
  solver.factorise(matrix);
  ASSERT_TRUE(solver.supernodal());
  const Eigen::VectorXd rhs = random_matrix(matrix.rows(), 1, 5).col(0);
  EXPECT_LT(relative_residual(matrix, solver.solve(rhs), rhs), 1e-10);
  EXPECT_EQ(process_threads(), 1);
  EXPECT_EQ(omp_get_max_active_levels(), levels);
  int team = 0;
#pragma omp parallel num_threads(2)
  {
#pragma omp single
    team = omp_get_num_threads();
  }
  EXPECT_EQ(team, 2);
}

// Two supernodal factorisations and solves at once, in two threads, give what each gives
// alone, bit for bit: the BLAS they call may be one that is not safe from two threads
// (Debian's single-threaded OpenBLAS), so they take turns in it.
TEST(SparseCholeskyTest, SupernodalSolversInTwoThreadsMatchOneAtATime) {
  const SparseMatrix matrix = grid_laplacian_3d(16);
  const Eigen::MatrixXd rhs = random_matrix(matrix.rows(), 3, 11);
  const fabcore::CholeskyOptions supernodal{fabcore::CholeskyOrdering::automatic, fabcore::CholeskyMethod::supernodal};
  fabcore::SparseCholesky alone(supernodal);
  alone.compute(matrix);
  ASSERT_TRUE(alone.supernodal());
  const Eigen::MatrixXd expected = alone.solve(rhs);
  std::array<double, 2> largest{0.0, 0.0};
#pragma omp parallel num_threads(2)
  {
    const int thread = omp_get_thread_num();
    for (int round = 0; round < 6; ++round) {
      fabcore::SparseCholesky solver(supernodal);
      solver.compute(matrix);
      const Eigen::MatrixXd x = solver.solve(rhs);
      largest[static_cast<std::size_t>(thread)] =
          std::max(largest[static_cast<std::size_t>(thread)], (x - expected).cwiseAbs().maxCoeff());
    }
  }
  EXPECT_EQ(largest[0], 0.0);
  EXPECT_EQ(largest[1], 0.0);
}

TEST(SparseCholeskyTest, RefactorisationMatchesFreshFactorisation) {
  // Level 3 is factorised by CHOLMOD's simplicial method, level 4 by the supernodal one.
  for (const int level : {3, 4}) {
    const TriangleMesh mesh = icosphere(level);
    const Operators operators = cotangent_operators(mesh);
    const Eigen::MatrixXd rhs = random_matrix(operators.laplacian.rows(), 1, 17);
    fabcore::SparseCholesky reused;
    reused.compute(operators.laplacian + 1.0 * operators.mass);
    EXPECT_EQ(reused.refactorisations(), 0);
    const Eigen::MatrixXd first = reused.solve(rhs);
    for (const double shift : {10.0, 0.1}) {
      const SparseMatrix matrix = operators.laplacian + shift * operators.mass;
      reused.factorise(matrix);
      fabcore::SparseCholesky fresh;
      fresh.compute(matrix);
      const Eigen::MatrixXd refactored = reused.solve(rhs);
      const Eigen::MatrixXd reference = fresh.solve(rhs);
      EXPECT_LT((refactored - reference).norm() / reference.norm(), 1e-12) << "shift " << shift;
      EXPECT_LT(relative_residual(matrix, refactored, rhs), 1e-10);
      // A different shift must give a different solution, or the test proves nothing.
      EXPECT_GT((refactored - first).norm() / first.norm(), 1e-3);
    }
    EXPECT_EQ(reused.refactorisations(), 2);
    EXPECT_EQ(reused.analyses(), 1);
  }
}

TEST(SparseCholeskyTest, FactoriseWithoutAnalysisAnalysesFirst) {
  const SparseMatrix matrix = grid_laplacian_3d(5);
  fabcore::SparseCholesky solver;
  solver.factorise(matrix);
  EXPECT_EQ(solver.analyses(), 1);
  EXPECT_EQ(solver.refactorisations(), 0);
  const Eigen::VectorXd rhs = Eigen::VectorXd::Ones(matrix.rows());
  EXPECT_LT(relative_residual(matrix, solver.solve(rhs), rhs), 1e-12);
}

TEST(SparseCholeskyTest, MultiColumnSolveEqualsColumnByColumn) {
  const TriangleMesh mesh = jittered_grid(25, 2);
  const SparseMatrix grid = dirichlet_matrix(cotangent_operators(mesh).laplacian, mesh.boundary);
  for (const SparseMatrix& matrix : {grid, grid_laplacian_3d(16)}) {
    fabcore::SparseCholesky solver;
    solver.compute(matrix);
    const Eigen::MatrixXd rhs = random_matrix(matrix.rows(), 4, 23);
    const Eigen::MatrixXd together = solver.solve(rhs);
    ASSERT_EQ(together.rows(), matrix.rows());
    ASSERT_EQ(together.cols(), 4);
    for (Eigen::Index column = 0; column < rhs.cols(); ++column) {
      const Eigen::VectorXd alone = solver.solve(Eigen::VectorXd(rhs.col(column)));
      EXPECT_LT((together.col(column) - alone).norm() / alone.norm(), 1e-12);
      EXPECT_LT(relative_residual(matrix, alone, rhs.col(column)), 1e-10);
    }
  }
}

TEST(SparseCholeskyTest, ReadsOnlyTheLowerTriangle) {
  const TriangleMesh mesh = jittered_grid(12, 4);
  const SparseMatrix full = dirichlet_matrix(cotangent_operators(mesh).laplacian, mesh.boundary);
  const SparseMatrix lower = full.triangularView<Eigen::Lower>();
  fabcore::SparseCholesky from_full, from_lower;
  from_full.compute(full);
  from_lower.compute(lower);
  const Eigen::VectorXd rhs = random_matrix(full.rows(), 1, 8).col(0);
  const Eigen::VectorXd x = from_lower.solve(rhs);
  EXPECT_LT(relative_residual(full, x, rhs), 1e-10);
  EXPECT_LT((from_full.solve(rhs) - x).norm() / x.norm(), 1e-14);
}

TEST(SparseCholeskyTest, UncompressedMatrixIsAccepted) {
  SparseMatrix matrix = grid_laplacian_3d(4);
  const SparseMatrix compressed = matrix;
  matrix.uncompress();
  ASSERT_FALSE(matrix.isCompressed());
  fabcore::SparseCholesky solver;
  solver.compute(matrix);
  const Eigen::VectorXd rhs = Eigen::VectorXd::LinSpaced(matrix.rows(), -1.0, 2.0);
  EXPECT_LT(relative_residual(compressed, solver.solve(rhs), rhs), 1e-12);
}

// One negative diagonal entry at `column` of an otherwise positive definite matrix: every
// principal minor without that column is definite, so the factorisation breaks down
// exactly there, whatever the ordering.
void expect_breakdown_at(SparseMatrix matrix, Eigen::Index column) {
  matrix.coeffRef(column, column) = -1.0;
  fabcore::SparseCholesky solver;
  try {
    solver.compute(matrix);
    FAIL() << "an indefinite matrix was factorised";
  } catch (const fabcore::NumericalError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("not positive definite"), std::string::npos) << message;
    EXPECT_NE(message.find("column " + std::to_string(column) + " "), std::string::npos) << message;
  }
  EXPECT_EQ(solver.failed_column(), column);
  EXPECT_FALSE(solver.factorised());
  EXPECT_THROW(solver.solve(Eigen::VectorXd::Ones(matrix.rows())), fabcore::InputError);
}

TEST(SparseCholeskyTest, NegativeDiagonalRaisesNumericalErrorNamingTheColumn) {
  const TriangleMesh mesh = jittered_grid(20, 9);
  const SparseMatrix grid = dirichlet_matrix(cotangent_operators(mesh).laplacian, mesh.boundary);
  for (const Eigen::Index column : {Eigen::Index(0), Eigen::Index(230), grid.rows() - 1}) {
    expect_breakdown_at(grid, column);
  }
  const SparseMatrix cube = grid_laplacian_3d(14);
  for (const Eigen::Index column : {Eigen::Index(3), Eigen::Index(1500), cube.rows() - 1}) {
    expect_breakdown_at(cube, column);
  }
}

TEST(SparseCholeskyTest, RecoversAfterIndefiniteFactorisation) {
  for (const SparseMatrix& good : {grid_laplacian_3d(6), grid_laplacian_3d(14)}) {
    SparseMatrix bad = good;
    bad.coeffRef(7, 7) = -2.0;
    fabcore::SparseCholesky solver;
    solver.analyse(good);
    EXPECT_THROW(solver.factorise(bad), fabcore::NumericalError);
    solver.factorise(good);
    EXPECT_EQ(solver.failed_column(), -1);
    EXPECT_EQ(solver.analyses(), 1);
    const Eigen::VectorXd rhs = random_matrix(good.rows(), 1, 1).col(0);
    EXPECT_LT(relative_residual(good, solver.solve(rhs), rhs), 1e-10);
  }
}

TEST(SparseCholeskyTest, LaplacianMinusShiftIsIndefinite) {
  // The first nonzero eigenvalue of the Laplace-Beltrami operator of the unit sphere is 2,
  // and the constant function has 0, so L - M is indefinite.
  const TriangleMesh mesh = icosphere(3);
  const Operators operators = cotangent_operators(mesh);
  fabcore::SparseCholesky solver;
  solver.compute(operators.laplacian + 1.0 * operators.mass);
  EXPECT_THROW(solver.factorise(operators.laplacian - 1.0 * operators.mass),
               fabcore::NumericalError);
  EXPECT_GE(solver.failed_column(), 0);
  EXPECT_LT(solver.failed_column(), operators.laplacian.rows());
  // The singular Laplacian itself is not definite either (constant null vector); its
  // last pivot is zero up to rounding, so only a clear shift is tested above.
}

TEST(SparseCholeskyTest, NonSquareMatrixRaisesInputError) {
  SparseMatrix matrix(3, 4);
  matrix.insert(0, 0) = 1.0;
  fabcore::SparseCholesky solver;
  EXPECT_THROW(solver.analyse(matrix), fabcore::InputError);
  EXPECT_THROW(solver.factorise(matrix), fabcore::InputError);
  EXPECT_THROW(solver.compute(matrix), fabcore::InputError);
  EXPECT_FALSE(solver.analysed());
}

TEST(SparseCholeskyTest, WrongSizeRightHandSideRaisesInputError) {
  const SparseMatrix matrix = grid_laplacian_3d(4);
  fabcore::SparseCholesky solver;
  EXPECT_THROW(solver.solve(Eigen::VectorXd::Ones(matrix.rows())), fabcore::InputError);
  solver.compute(matrix);
  EXPECT_THROW(solver.solve(Eigen::VectorXd::Ones(matrix.rows() + 1)), fabcore::InputError);
  EXPECT_THROW(solver.solve(Eigen::MatrixXd::Ones(matrix.rows() - 1, 2)), fabcore::InputError);
  Eigen::VectorXd not_finite = Eigen::VectorXd::Ones(matrix.rows());
  not_finite(3) = std::nan("");
  EXPECT_THROW(solver.solve(not_finite), fabcore::InputError);
}

TEST(SparseCholeskyTest, ChangedPatternRaisesInputError) {
  const SparseMatrix matrix = grid_laplacian_3d(5);
  fabcore::SparseCholesky solver;
  solver.compute(matrix);
  // An extra entry in the lower triangle.
  SparseMatrix extra = matrix;
  extra.coeffRef(100, 2) = -0.01;
  extra.coeffRef(2, 100) = -0.01;
  EXPECT_THROW(solver.factorise(extra), fabcore::InputError);
  // Same count, moved entry.
  SparseMatrix moved = matrix;
  moved.coeffRef(1, 0) = 0.0;
  moved.prune(0.0, 0.0);
  moved.coeffRef(2, 0) = -1.0;
  ASSERT_EQ(moved.nonZeros(), matrix.nonZeros() - 1 + 1);
  EXPECT_THROW(solver.factorise(moved), fabcore::InputError);
  // A different size.
  EXPECT_THROW(solver.factorise(grid_laplacian_3d(4)), fabcore::InputError);
  // Only the upper triangle differing is not a pattern change (it is not read).
  SparseMatrix upper_only = matrix;
  upper_only.coeffRef(0, 100) = 5.0;
  EXPECT_NO_THROW(solver.factorise(upper_only));
}

TEST(SparseCholeskyTest, NonFiniteEntryRaisesInputError) {
  SparseMatrix matrix = grid_laplacian_3d(4);
  fabcore::SparseCholesky solver;
  solver.analyse(matrix);
  matrix.coeffRef(5, 5) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(solver.factorise(matrix), fabcore::InputError);
  matrix.coeffRef(5, 5) = 6.0;
  matrix.coeffRef(6, 5) = std::nan("");
  EXPECT_THROW(solver.factorise(matrix), fabcore::InputError);
}

TEST(SparseCholeskyTest, ConditionEstimateOfDiagonalMatrix) {
  SparseMatrix matrix(3, 3);
  matrix.insert(0, 0) = 4.0;
  matrix.insert(1, 1) = 1.0;
  matrix.insert(2, 2) = 100.0;
  fabcore::SparseCholesky solver;
  solver.compute(matrix);
  EXPECT_NEAR(solver.reciprocal_condition_estimate(), 0.01, 1e-15);
  EXPECT_LT((solver.solve(Eigen::Vector3d(4.0, 2.0, 50.0)) - Eigen::Vector3d(1.0, 2.0, 0.5)).norm(),
            1e-15);
}

TEST(SparseCholeskyTest, MovedSolverKeepsItsFactorisation) {
  const SparseMatrix matrix = grid_laplacian_3d(6);
  fabcore::SparseCholesky original;
  original.compute(matrix);
  fabcore::SparseCholesky moved(std::move(original));
  const Eigen::VectorXd rhs = random_matrix(matrix.rows(), 1, 4).col(0);
  EXPECT_LT(relative_residual(matrix, moved.solve(rhs), rhs), 1e-12);
  fabcore::SparseCholesky assigned;
  assigned.compute(grid_laplacian_3d(3));
  assigned = std::move(moved);
  EXPECT_EQ(assigned.rows(), matrix.rows());
  EXPECT_LT(relative_residual(matrix, assigned.solve(rhs), rhs), 1e-12);
  // A moved-from solver is empty but usable again.
  EXPECT_FALSE(original.factorised());  // NOLINT(bugprone-use-after-move)
  original.compute(matrix);
  EXPECT_LT(relative_residual(matrix, original.solve(rhs), rhs), 1e-12);
}

TEST(SparseCholeskyTest, EmptyMatrixSolvesTrivially) {
  const SparseMatrix matrix(0, 0);
  fabcore::SparseCholesky solver;
  solver.compute(matrix);
  EXPECT_TRUE(solver.factorised());
  EXPECT_EQ(solver.solve(Eigen::VectorXd(0)).size(), 0);
}

// Dirichlet grid Laplacian with a known solution: b = A x for a random x.
struct KnownSystem {
  SparseMatrix matrix;
  Eigen::VectorXd solution;
  Eigen::VectorXd rhs;
};

KnownSystem known_grid_system() {
  const TriangleMesh mesh = jittered_grid(30, 13);
  KnownSystem system;
  system.matrix = dirichlet_matrix(cotangent_operators(mesh).laplacian, mesh.boundary);
  system.solution = random_matrix(system.matrix.rows(), 1, 17).col(0);
  system.rhs = system.matrix * system.solution;
  return system;
}

TEST(SparseCholeskyOrderingTest, EveryOrderingAndMethodSolvesTheKnownSystem) {
  const KnownSystem system = known_grid_system();
  using fabcore::CholeskyMethod;
  using fabcore::CholeskyOrdering;
  std::int64_t natural_nonzeros = 0, amd_nonzeros = 0;
  for (const CholeskyOrdering ordering : {CholeskyOrdering::automatic, CholeskyOrdering::natural, CholeskyOrdering::amd,
                                          CholeskyOrdering::metis, CholeskyOrdering::nested_dissection}) {
    for (const CholeskyMethod method : {CholeskyMethod::simplicial, CholeskyMethod::supernodal}) {
      fabcore::SparseCholesky solver({ordering, method});
      solver.compute(system.matrix);
      const Eigen::VectorXd x = solver.solve(system.rhs);
      const double error = (x - system.solution).norm() / system.solution.norm();
      EXPECT_LT(error, 1e-10) << "ordering " << static_cast<int>(ordering) << ", method " << static_cast<int>(method);
      EXPECT_EQ(solver.supernodal(), method == CholeskyMethod::supernodal);
      if (ordering == CholeskyOrdering::automatic) {
        EXPECT_TRUE(solver.ordering_used() == CholeskyOrdering::amd ||
                    solver.ordering_used() == CholeskyOrdering::metis);
      } else {
        EXPECT_EQ(solver.ordering_used(), ordering);
      }
      if (ordering == CholeskyOrdering::natural) natural_nonzeros = solver.factor_nonzeros();
      if (ordering == CholeskyOrdering::amd) amd_nonzeros = solver.factor_nonzeros();
    }
  }
  // A fill-reducing ordering does reduce the fill of a 2D grid.
  std::printf("grid Laplacian, %ld unknowns: factor nonzeros natural %ld, AMD %ld\n",
              static_cast<long>(system.matrix.rows()), static_cast<long>(natural_nonzeros),
              static_cast<long>(amd_nonzeros));
  EXPECT_LT(2 * amd_nonzeros, natural_nonzeros);
}

TEST(SparseCholeskyOrderingTest, GivenOrderingIsUsedAndChecked) {
  const KnownSystem system = known_grid_system();
  const int size = static_cast<int>(system.matrix.rows());
  std::vector<int> reversed(static_cast<std::size_t>(size));
  for (int k = 0; k < size; ++k) reversed[static_cast<std::size_t>(k)] = size - 1 - k;

  fabcore::SparseCholesky given({fabcore::CholeskyOrdering::given, fabcore::CholeskyMethod::automatic});
  given.analyse(system.matrix, reversed);
  EXPECT_EQ(given.ordering_used(), fabcore::CholeskyOrdering::given);
  given.factorise(system.matrix);
  EXPECT_LT((given.solve(system.rhs) - system.solution).norm() / system.solution.norm(), 1e-10);

  // With the automatic option CHOLMOD keeps the sparser of the given ordering and its own.
  fabcore::SparseCholesky automatic, amd({fabcore::CholeskyOrdering::amd, fabcore::CholeskyMethod::automatic});
  automatic.analyse(system.matrix, reversed);
  amd.analyse(system.matrix);
  EXPECT_LE(automatic.factor_nonzeros(), std::min(given.factor_nonzeros(), amd.factor_nonzeros()));
  automatic.factorise(system.matrix);
  EXPECT_LT((automatic.solve(system.rhs) - system.solution).norm() / system.solution.norm(), 1e-10);

  std::vector<int> repeated = reversed;
  repeated[3] = repeated[4];
  EXPECT_THROW(automatic.analyse(system.matrix, repeated), fabcore::InputError);
  EXPECT_THROW(automatic.analyse(system.matrix, std::vector<int>(reversed.begin() + 1, reversed.end())),
               fabcore::InputError);
  fabcore::SparseCholesky needs_ordering({fabcore::CholeskyOrdering::given, fabcore::CholeskyMethod::automatic});
  EXPECT_THROW(needs_ordering.analyse(system.matrix), fabcore::InputError);
}

// Connection Laplacian of the jittered grid with a random unit phase per edge, plus a
// shift: Hermitian positive definite, with its real symmetric 2n x 2n form.
struct HermitianSystem {
  fabcore::ComplexSparseMatrix matrix;
  SparseMatrix real_form;
};

HermitianSystem connection_laplacian(int side, unsigned seed) {
  using Complex = std::complex<double>;
  const TriangleMesh mesh = jittered_grid(side, seed);
  const SparseMatrix laplacian = cotangent_operators(mesh).laplacian;
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> angle(-3.0, 3.0);
  std::vector<Eigen::Triplet<Complex, int>> entries;
  auto add = [&](int row, int column, Complex value) { entries.emplace_back(row, column, value); };
  for (int column = 0; column < laplacian.outerSize(); ++column) {
    for (SparseMatrix::InnerIterator it(laplacian, column); it; ++it) {
      const int row = static_cast<int>(it.row());
      if (row == column) {
        add(row, row, Complex(it.value() + 0.05, 0.0));
      } else if (row > column) {
        const Complex value = it.value() * std::polar(1.0, angle(generator));
        add(row, column, value);
        add(column, row, std::conj(value));
      }
    }
  }
  const int size = static_cast<int>(laplacian.rows());
  HermitianSystem system;
  system.matrix.resize(size, size);
  system.matrix.setFromTriplets(entries.begin(), entries.end());
  system.real_form = fabcore::test_grids::real_symmetric_form(system.matrix);
  return system;
}

Eigen::VectorXcd random_complex(Eigen::Index rows, unsigned seed) {
  const Eigen::MatrixXd parts = random_matrix(rows, 2, seed);
  Eigen::VectorXcd vector(rows);
  vector.real() = parts.col(0);
  vector.imag() = parts.col(1);
  return vector;
}

TEST(SparseCholeskyComplexTest, HermitianSolveMatchesKnownSolutionAndRealForm) {
  const HermitianSystem system = connection_laplacian(30, 21);
  const Eigen::VectorXcd solution = random_complex(system.matrix.rows(), 22);
  const Eigen::VectorXcd rhs = system.matrix * solution;
  // The real form gives the same numbers (interleaved real and imaginary parts).
  fabcore::SparseCholesky real_solver;
  real_solver.compute(system.real_form);
  Eigen::VectorXd interleaved(2 * rhs.size());
  for (Eigen::Index i = 0; i < rhs.size(); ++i) interleaved(2 * i) = rhs(i).real(), interleaved(2 * i + 1) = rhs(i).imag();
  const Eigen::VectorXd y = real_solver.solve(interleaved);
  for (const auto ordering : {fabcore::CholeskyOrdering::automatic, fabcore::CholeskyOrdering::metis}) {
    fabcore::SparseCholesky complex_solver({ordering, fabcore::CholeskyMethod::automatic});
    complex_solver.compute(system.matrix);
    EXPECT_TRUE(complex_solver.is_complex());
    const Eigen::VectorXcd x = complex_solver.solve(rhs);
    const double error = (x - solution).norm() / solution.norm();
    std::printf("connection Laplacian, %ld complex unknowns: relative error %.3e\n",
                static_cast<long>(system.matrix.rows()), error);
    EXPECT_LT(error, 1e-10);
    double difference = 0.0;
    for (Eigen::Index i = 0; i < x.size(); ++i) difference = std::max(difference, std::abs(x(i) - std::complex<double>(y(2 * i), y(2 * i + 1))));
    EXPECT_LT(difference, 1e-10 * solution.cwiseAbs().maxCoeff());
  }
}

TEST(SparseCholeskyComplexTest, RefactorisationAndLowerTriangleOnly) {
  const HermitianSystem system = connection_laplacian(15, 5);
  const fabcore::ComplexSparseMatrix lower = system.matrix.triangularView<Eigen::Lower>();
  fabcore::SparseCholesky solver;
  solver.analyse(lower);
  solver.factorise(lower);
  const fabcore::ComplexSparseMatrix doubled = 2.0 * lower;
  solver.factorise(doubled);
  EXPECT_EQ(solver.refactorisations(), 1);
  const Eigen::VectorXcd solution = random_complex(system.matrix.rows(), 6);
  const Eigen::VectorXcd x = solver.solve(Eigen::VectorXcd(2.0 * (system.matrix * solution)));
  EXPECT_LT((x - solution).norm() / solution.norm(), 1e-10);
}

TEST(SparseCholeskyComplexTest, MisusedComplexInputRaisesErrors) {
  const HermitianSystem system = connection_laplacian(10, 3);
  fabcore::SparseCholesky solver;
  solver.compute(system.matrix);
  // A real right-hand side on a complex factorisation.
  EXPECT_THROW(solver.solve(Eigen::VectorXd::Ones(system.matrix.rows())), fabcore::InputError);
  // A diagonal with an imaginary part is not Hermitian.
  fabcore::ComplexSparseMatrix skewed = system.matrix;
  skewed.coeffRef(4, 4) += std::complex<double>(0.0, 0.5);
  EXPECT_THROW(solver.compute(skewed), fabcore::InputError);
  // A real factorisation cannot take complex values of the same pattern without analysis.
  fabcore::SparseCholesky real_solver;
  real_solver.compute(system.real_form);
  EXPECT_THROW(real_solver.factorise(system.matrix), fabcore::InputError);
  // An indefinite Hermitian matrix fails at a pivot.
  fabcore::ComplexSparseMatrix indefinite = system.matrix;
  indefinite.coeffRef(7, 7) = -1.0;
  EXPECT_THROW(solver.compute(indefinite), fabcore::NumericalError);
  EXPECT_EQ(solver.failed_column(), 7);
}

TEST(SparseCholeskyComplexTest, ComplexRightHandSideOnRealFactorisation) {
  const KnownSystem system = known_grid_system();
  fabcore::SparseCholesky solver;
  solver.compute(system.matrix);
  Eigen::VectorXcd solution(system.solution.size());
  solution.real() = system.solution;
  solution.imag() = -2.0 * system.solution;
  const Eigen::VectorXcd rhs = system.matrix.cast<std::complex<double>>() * solution;
  const Eigen::VectorXcd x = solver.solve(rhs);
  EXPECT_LT((x - solution).norm() / solution.norm(), 1e-10);
}

}  // namespace
