// LeastSquares against closed forms and dense references: a weighted line fit, Laplacian
// smoothing of a jittered planar grid with a fixed boundary (linear functions are
// reproduced exactly), hard constraints, refactorisation when weights change, and the
// errors for undetermined unknowns and bad input.
#include "fabcore/least_squares.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "fabcore/error.h"
#include "test_grids.h"

namespace {

using Row = std::vector<std::pair<Eigen::Index, double>>;

// The row of the graph Laplacian at vertex i with the given neighbour weights.
template <class Neighbours>
Row laplacian_row(Eigen::Index i, const Neighbours& neighbours) {
  Row row;
  double diagonal = 0.0;
  for (const auto& [j, w] : neighbours) {
    row.emplace_back(j, -w);
    diagonal += w;
  }
  row.emplace_back(i, diagonal);
  return row;
}

Eigen::RowVectorXd values(std::initializer_list<double> list) {
  Eigen::RowVectorXd row(static_cast<Eigen::Index>(list.size()));
  Eigen::Index k = 0;
  for (const double value : list) row(k++) = value;
  return row;
}

TEST(LeastSquaresTest, WeightedLineFitMatchesClosedForm) {
  // Two right-hand columns: two independent lines y = slope t + intercept.
  std::mt19937 generator(5);
  std::uniform_real_distribution<double> noise(-0.1, 0.1);
  fabcore::LeastSquares problem(2, 2);
  std::vector<double> t, w;
  std::vector<Eigen::RowVector2d> y;
  for (int i = 0; i < 30; ++i) {
    t.push_back(-1.0 + 0.1 * i);
    w.push_back(1.0 + i % 3);
    y.emplace_back(2.5 * t.back() - 0.7 + noise(generator), -t.back() + 3.0 + noise(generator));
    problem.add_row({{0, t.back()}, {1, 1.0}}, y.back(), w.back());
  }
  const Eigen::MatrixXd x = problem.solve();
  ASSERT_EQ(x.rows(), 2);
  ASSERT_EQ(x.cols(), 2);
  double s = 0, st = 0, stt = 0;
  Eigen::RowVector2d sy = Eigen::RowVector2d::Zero(), sty = Eigen::RowVector2d::Zero();
  for (size_t i = 0; i < t.size(); ++i) {
    s += w[i];
    st += w[i] * t[i];
    stt += w[i] * t[i] * t[i];
    sy += w[i] * y[i];
    sty += w[i] * t[i] * y[i];
  }
  const Eigen::RowVector2d slope = (s * sty - st * sy) / (s * stt - st * st);
  const Eigen::RowVector2d intercept = (sy - st * slope) / s;
  std::printf("line fit: slopes %.6f %.6f, intercepts %.6f %.6f\n", x(0, 0), x(0, 1), x(1, 0),
              x(1, 1));
  EXPECT_LT((x.row(0) - slope).norm(), 1e-12);
  EXPECT_LT((x.row(1) - intercept).norm(), 1e-12);
  double energy = 0;
  for (size_t i = 0; i < t.size(); ++i) {
    energy += w[i] * (slope * t[i] + intercept - y[i]).squaredNorm();
  }
  EXPECT_NEAR(problem.energy(x), energy, 1e-12 * energy);
  Eigen::MatrixXd perturbed = x;
  perturbed(0, 1) += 1e-3;
  EXPECT_GT(problem.energy(perturbed), problem.energy(x));
}

using Grid = fabcore::test_grids::TriangleMesh;
using fabcore::test_grids::jittered_grid;

// Cotangent weights w_ij, summed over the (one or two) triangles of edge ij.
std::vector<std::map<int, double>> cotangent_weights(const Grid& grid) {
  std::vector<std::map<int, double>> weights(grid.positions.size());
  for (const auto& triangle : grid.triangles) {
    for (int corner = 0; corner < 3; ++corner) {
      const int i = triangle[corner], j = triangle[(corner + 1) % 3],
                k = triangle[(corner + 2) % 3];
      const Eigen::Vector2d a = (grid.positions[j] - grid.positions[i]).head<2>();
      const Eigen::Vector2d b = (grid.positions[k] - grid.positions[i]).head<2>();
      const double cotangent = a.dot(b) / std::abs(a.x() * b.y() - a.y() * b.x());
      weights[j][k] += 0.5 * cotangent;
      weights[k][j] += 0.5 * cotangent;
    }
  }
  return weights;
}

TEST(LeastSquaresTest, LaplacianSmoothingReproducesLinearFunctions) {
  // The cotangent Laplacian has linear precision on a planar mesh, so the discrete
  // harmonic interpolant of linear boundary data is that linear function.
  const Grid grid = jittered_grid(30, 13);
  const auto weights = cotangent_weights(grid);
  const auto linear = [](const Eigen::Vector2d& p) {
    return values({p.x(), p.y(), 1.0 + 2.0 * p.x() - 3.0 * p.y()});
  };
  const Eigen::Index count = static_cast<Eigen::Index>(grid.positions.size());
  fabcore::LeastSquares problem(count, 3);
  for (Eigen::Index i = 0; i < count; ++i) {
    if (grid.boundary[i]) {
      problem.fix(i, linear(grid.positions[i].head<2>()));
      continue;
    }
    problem.add_row(laplacian_row(i, weights[i]), Eigen::RowVector3d::Zero());
  }
  const Eigen::MatrixXd x = problem.solve();
  double largest_error = 0.0;
  for (Eigen::Index i = 0; i < count; ++i) {
    largest_error =
        std::max(largest_error, (x.row(i) - linear(grid.positions[i].head<2>())).cwiseAbs().maxCoeff());
  }
  std::printf("Laplacian smoothing, %ld vertices: largest error against the linear function %.3e\n",
              static_cast<long>(count), largest_error);
  EXPECT_LT(largest_error, 1e-10);
  EXPECT_LT(problem.energy(x), 1e-20);
}

// The solver options reach the factorisation: the ordering asked for is the one used, and
// the minimiser does not depend on it.
TEST(LeastSquaresTest, SolverOptionsChooseTheOrdering) {
  const Grid grid = jittered_grid(20, 5);
  const auto weights = cotangent_weights(grid);
  const Eigen::Index count = static_cast<Eigen::Index>(grid.positions.size());
  Eigen::MatrixXd first;
  for (const auto ordering : {fabcore::CholeskyOrdering::amd, fabcore::CholeskyOrdering::natural}) {
    fabcore::CholeskyOptions options;
    options.ordering = ordering;
    fabcore::LeastSquares problem(count, 1, options);
    for (Eigen::Index i = 0; i < count; ++i) {
      problem.add_row(laplacian_row(i, weights[i]), values({grid.boundary[i] ? 1.0 : 0.0}));
      problem.add_row({{i, 1.0}}, values({grid.positions[i].x()}), 1e-3);
    }
    const Eigen::MatrixXd x = problem.solve();
    EXPECT_EQ(problem.solver().ordering_used(), ordering);
    if (first.size() == 0) first = x;
    else EXPECT_LT((x - first).cwiseAbs().maxCoeff(), 1e-10);
  }
}

TEST(LeastSquaresTest, DirichletEnergyReproducesQuadraticHarmonicOnRegularGrid) {
  // On a regular grid of right isosceles triangles the cotangent weights are 1 on axis
  // edges and 0 on diagonals: minimising the Dirichlet energy sum w_ij (u_i - u_j)^2 gives
  // the 5-point Laplace equation, which the harmonic u = x^2 - y^2 satisfies exactly.
  const auto harmonic = [](const Eigen::Vector2d& p) { return p.x() * p.x() - p.y() * p.y(); };
  const Grid grid = jittered_grid(16, 0, 0.0);
  const auto weights = cotangent_weights(grid);
  const Eigen::Index count = static_cast<Eigen::Index>(grid.positions.size());
  fabcore::LeastSquares problem(count, 1);
  for (Eigen::Index i = 0; i < count; ++i) {
    if (grid.boundary[i]) problem.fix(i, values({harmonic(grid.positions[i].head<2>())}));
    for (const auto& [j, w] : weights[i]) {
      if (j > i && w > 1e-12) problem.add_row({{i, 1.0}, {j, -1.0}}, values({0.0}), w);
    }
  }
  const Eigen::MatrixXd x = problem.solve();
  double error = 0.0;
  for (Eigen::Index i = 0; i < count; ++i) {
    error = std::max(error, std::abs(x(i, 0) - harmonic(grid.positions[i].head<2>())));
  }
  std::printf("harmonic x^2 - y^2 on a regular grid: largest error %.3e\n", error);
  EXPECT_LT(error, 1e-10);
}

struct RandomProblem {
  Eigen::Index unknowns = 8;
  Eigen::Index columns = 2;
  std::vector<Row> rows;
  std::vector<Eigen::RowVectorXd> rhs;
  std::vector<double> weights;
  std::map<Eigen::Index, Eigen::RowVectorXd> fixed;

  fabcore::LeastSquares build() const {
    fabcore::LeastSquares problem(unknowns, columns);
    for (size_t r = 0; r < rows.size(); ++r) problem.add_row(rows[r], rhs[r], weights[r]);
    for (const auto& [index, value] : fixed) problem.fix(index, value);
    return problem;
  }

  // Dense reference: QR of the weighted reduced system.
  Eigen::MatrixXd reference() const {
    std::vector<Eigen::Index> free;
    for (Eigen::Index i = 0; i < unknowns; ++i) {
      if (fixed.count(i) == 0) free.push_back(i);
    }
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(rows.size()), unknowns);
    Eigen::MatrixXd b(static_cast<Eigen::Index>(rows.size()), columns);
    for (size_t r = 0; r < rows.size(); ++r) {
      for (const auto& [index, value] : rows[r]) a(static_cast<Eigen::Index>(r), index) += value;
      b.row(static_cast<Eigen::Index>(r)) = rhs[r];
    }
    Eigen::MatrixXd x = Eigen::MatrixXd::Zero(unknowns, columns);
    for (const auto& [index, value] : fixed) {
      x.row(index) = value;
      b -= a.col(index) * value;
    }
    Eigen::MatrixXd reduced(a.rows(), static_cast<Eigen::Index>(free.size()));
    for (size_t k = 0; k < free.size(); ++k)
      reduced.col(static_cast<Eigen::Index>(k)) = a.col(free[k]);
    for (Eigen::Index r = 0; r < a.rows(); ++r) {
      const double root = std::sqrt(weights[static_cast<size_t>(r)]);
      reduced.row(r) *= root;
      b.row(r) *= root;
    }
    const Eigen::MatrixXd free_x = reduced.colPivHouseholderQr().solve(b);
    for (size_t k = 0; k < free.size(); ++k)
      x.row(free[k]) = free_x.row(static_cast<Eigen::Index>(k));
    return x;
  }
};

RandomProblem random_problem(unsigned seed) {
  RandomProblem problem;
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  std::uniform_int_distribution<Eigen::Index> index(0, problem.unknowns - 1);
  for (int r = 0; r < 24; ++r) {
    Row row;
    for (int k = 0; k < 3; ++k) row.emplace_back(index(generator), value(generator));
    problem.rows.push_back(row);
    problem.rhs.push_back(values({value(generator), value(generator)}));
    problem.weights.push_back(1.0 + 0.5 * value(generator));
  }
  // Make sure every unknown is touched.
  for (Eigen::Index i = 0; i < problem.unknowns; ++i) {
    problem.rows.push_back({{i, 1.0}});
    problem.rhs.push_back(values({0.1 * double(i), -0.2}));
    problem.weights.push_back(0.25);
  }
  problem.fixed[2] = values({1.25, -3.5});
  problem.fixed[5] = values({-0.75, 0.125});
  return problem;
}

double relative_difference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).norm() / b.norm();
}

TEST(LeastSquaresTest, HardConstraintsHoldExactlyAndMatchDenseReference) {
  const RandomProblem data = random_problem(21);
  fabcore::LeastSquares problem = data.build();
  const Eigen::MatrixXd x = problem.solve();
  for (const auto& [index, value] : data.fixed) {
    EXPECT_EQ(x(index, 0), value(0));
    EXPECT_EQ(x(index, 1), value(1));
  }
  EXPECT_LT(relative_difference(x, data.reference()), 1e-10);
  // Stationarity in each free unknown: moving it either way raises the energy.
  for (Eigen::Index i = 0; i < data.unknowns; ++i) {
    if (data.fixed.count(i) != 0) continue;
    for (const double step : {-1e-4, 1e-4}) {
      Eigen::MatrixXd moved = x;
      moved(i, 1) += step;
      EXPECT_GT(problem.energy(moved), problem.energy(x));
    }
  }
}

TEST(LeastSquaresTest, ChangingWeightsResolvesWithoutNewAnalysis) {
  RandomProblem data = random_problem(4);
  fabcore::LeastSquares problem = data.build();
  const Eigen::MatrixXd before = problem.solve();
  EXPECT_EQ(problem.solver().analyses(), 1);
  EXPECT_EQ(problem.solver().refactorisations(), 0);
  for (const Eigen::Index row : {0, 3, 7, 11}) {
    data.weights[static_cast<size_t>(row)] *= 5.0;
    problem.set_weight(row, data.weights[static_cast<size_t>(row)]);
  }
  const Eigen::MatrixXd after = problem.solve();
  EXPECT_GT(relative_difference(after, before), 1e-3);
  EXPECT_LT(relative_difference(after, data.build().solve()), 1e-12);
  EXPECT_LT(relative_difference(after, data.reference()), 1e-10);
  EXPECT_EQ(problem.solver().analyses(), 1);
  EXPECT_EQ(problem.solver().refactorisations(), 1);

  // A new right-hand side or a new value of a fixed unknown needs no refactorisation.
  data.rhs[2] = values({4.0, -4.0});
  problem.set_rhs(2, data.rhs[2]);
  data.fixed[5] = values({2.0, 1.0});
  problem.fix(5, data.fixed[5]);
  const Eigen::MatrixXd moved = problem.solve();
  EXPECT_LT(relative_difference(moved, data.reference()), 1e-10);
  EXPECT_EQ(moved(5, 0), 2.0);
  EXPECT_EQ(problem.solver().analyses(), 1);
  EXPECT_EQ(problem.solver().refactorisations(), 1);

  // A new row changes the structure: one new analysis.
  data.rows.push_back({{0, 1.0}, {7, -1.0}});
  data.rhs.push_back(values({0.5, 0.5}));
  data.weights.push_back(3.0);
  problem.add_row(data.rows.back(), data.rhs.back(), data.weights.back());
  EXPECT_LT(relative_difference(problem.solve(), data.reference()), 1e-10);
  EXPECT_EQ(problem.solver().analyses(), 2);
}

TEST(LeastSquaresTest, RepeatedIndicesInARowAreSummed) {
  fabcore::LeastSquares problem(2, 1);
  problem.add_row({{0, 1.0}, {1, 1.0}, {0, 1.0}}, values({5.0}));  // 2 x0 + x1 = 5
  problem.add_row({{1, 1.0}}, values({1.0}));                      // x1 = 1
  const Eigen::MatrixXd x = problem.solve();
  EXPECT_NEAR(x(0, 0), 2.0, 1e-14);
  EXPECT_NEAR(x(1, 0), 1.0, 1e-14);
}

TEST(LeastSquaresTest, EnergyMatchesHandComputedValue) {
  fabcore::LeastSquares problem(2, 1);
  problem.add_row({{0, 1.0}, {1, 2.0}}, values({1.0}), 2.0);
  problem.add_row({{0, 1.0}}, values({3.0}), 1.0);
  // Residuals at (1, 1): 1 + 2 - 1 = 2 and 1 - 3 = -2: 2 * 4 + 1 * 4.
  EXPECT_DOUBLE_EQ(problem.energy(Eigen::MatrixXd::Ones(2, 1)), 12.0);
  EXPECT_THROW(problem.energy(Eigen::MatrixXd::Ones(3, 1)), fabcore::InputError);
  EXPECT_THROW(problem.energy(Eigen::MatrixXd::Ones(2, 2)), fabcore::InputError);
}

TEST(LeastSquaresTest, AllUnknownsFixedReturnsTheirValues) {
  fabcore::LeastSquares problem(2, 1);
  problem.add_row({{0, 1.0}, {1, 1.0}}, values({1.0}));
  problem.fix(0, values({3.0}));
  problem.fix(1, values({-4.0}));
  const Eigen::MatrixXd x = problem.solve();
  EXPECT_EQ(x(0, 0), 3.0);
  EXPECT_EQ(x(1, 0), -4.0);
}

TEST(LeastSquaresTest, UnknownWithoutRowsRaisesNumericalErrorNamingIt) {
  fabcore::LeastSquares problem(4, 1);
  problem.add_row({{0, 1.0}, {1, 1.0}}, values({1.0}));
  problem.add_row({{1, 1.0}, {3, -1.0}}, values({2.0}));
  problem.add_row({{3, 1.0}}, values({0.5}));
  try {
    problem.solve();
    FAIL() << "an unknown without rows was solved for";
  } catch (const fabcore::NumericalError& error) {
    EXPECT_NE(std::string(error.what()).find("unknown 2 "), std::string::npos) << error.what();
  }
  // A row with zero weight does not determine it either.
  const Eigen::Index row = problem.add_row({{2, 1.0}}, values({7.0}), 0.0);
  EXPECT_THROW(problem.solve(), fabcore::NumericalError);
  problem.set_weight(row, 1.0);
  const Eigen::MatrixXd x = problem.solve();
  EXPECT_NEAR(x(2, 0), 7.0, 1e-13);
  EXPECT_NEAR(x(3, 0), 0.5, 1e-13);
  EXPECT_NEAR(x(1, 0), 2.5, 1e-13);
  EXPECT_NEAR(x(0, 0), -1.5, 1e-13);
}

TEST(LeastSquaresTest, RankDeficientRowsRaiseNumericalError) {
  // Rows that constrain only differences leave a constant undetermined.
  for (const double weight : {1.0, 0.3}) {
    fabcore::LeastSquares problem(3, 1);
    problem.add_row({{0, 1.0}, {1, -1.0}}, values({1.0}), weight);
    problem.add_row({{1, 1.0}, {2, -1.0}}, values({2.0}), 1.0 - weight / 3.0);
    try {
      problem.solve();
      FAIL() << "a rank-deficient system was solved (weight " << weight << ")";
    } catch (const fabcore::NumericalError& error) {
      EXPECT_NE(std::string(error.what()).find("singular"), std::string::npos) << error.what();
    }
    problem.fix(0, values({0.0}));
    const Eigen::MatrixXd x = problem.solve();
    EXPECT_NEAR(x(1, 0), -1.0, 1e-13);
    EXPECT_NEAR(x(2, 0), -3.0, 1e-13);
  }
}

TEST(LeastSquaresTest, InvalidInputRaisesInputError) {
  EXPECT_THROW(fabcore::LeastSquares(-1, 1), fabcore::InputError);
  EXPECT_THROW(fabcore::LeastSquares(3, 0), fabcore::InputError);
  fabcore::LeastSquares problem(3, 2);
  EXPECT_THROW(problem.add_row({{3, 1.0}}, values({0.0, 0.0})), fabcore::InputError);
  EXPECT_THROW(problem.add_row({{-1, 1.0}}, values({0.0, 0.0})), fabcore::InputError);
  EXPECT_THROW(problem.add_row({{0, 1.0}}, values({0.0})), fabcore::InputError);
  EXPECT_THROW(problem.add_row({{0, 1.0}}, values({0.0, 0.0}), -1.0), fabcore::InputError);
  EXPECT_THROW(problem.add_row({{0, std::nan("")}}, values({0.0, 0.0})), fabcore::InputError);
  EXPECT_EQ(problem.rows(), 0);
  EXPECT_THROW(problem.fix(3, values({0.0, 0.0})), fabcore::InputError);
  EXPECT_THROW(problem.fix(0, values({0.0, 0.0, 0.0})), fabcore::InputError);
  const Eigen::Index row = problem.add_row({{0, 1.0}}, values({0.0, 0.0}));
  EXPECT_THROW(problem.set_weight(row + 1, 1.0), fabcore::InputError);
  EXPECT_THROW(problem.set_weight(row, std::nan("")), fabcore::InputError);
  EXPECT_THROW(problem.set_rhs(row, values({1.0})), fabcore::InputError);
  EXPECT_THROW(problem.set_rhs(-1, values({1.0, 1.0})), fabcore::InputError);
}

}  // namespace
