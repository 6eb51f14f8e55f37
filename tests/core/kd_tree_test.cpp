// KdTree against a brute-force scan: k-nearest and fixed-radius results must be the same
// index sequences with the same squared distances (ties by index), on uniform, clustered,
// duplicate-heavy and degenerate point sets, for queries inside and outside the set.
#include "fabcore/error.h"
#include "fabcore/kd_tree.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <omp.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>


namespace {

using fabcore::Index;
using fabcore::KdTree;
using fabcore::Neighbour;
using Points = std::vector<Eigen::Vector3d>;

double squared_distance(const Eigen::Vector3d& point, const Eigen::Vector3d& query) {
  const double dx = point.x() - query.x();
  const double dy = point.y() - query.y();
  const double dz = point.z() - query.z();
  return dx * dx + dy * dy + dz * dz;
}

bool neighbour_less(const Neighbour& a, const Neighbour& b) {
  return a.squared_distance < b.squared_distance ||
         (a.squared_distance == b.squared_distance && a.index < b.index);
}

std::vector<Neighbour> all_neighbours(const Points& points, const Eigen::Vector3d& query) {
  std::vector<Neighbour> all(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    all[i] = Neighbour{static_cast<Index>(i), squared_distance(points[i], query)};
  }
  return all;
}

std::vector<Neighbour> brute_knn(const Points& points, const Eigen::Vector3d& query, std::size_t k) {
  std::vector<Neighbour> all = all_neighbours(points, query);
  k = std::min(k, all.size());
  std::partial_sort(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(k), all.end(), neighbour_less);
  all.resize(k);
  return all;
}

std::vector<Neighbour> brute_radius(const Points& points, const Eigen::Vector3d& query, double radius) {
  std::vector<Neighbour> all = all_neighbours(points, query);
  const double squared_radius = radius * radius;
  all.erase(std::remove_if(all.begin(), all.end(),
                           [&](const Neighbour& n) { return n.squared_distance > squared_radius; }),
            all.end());
  std::sort(all.begin(), all.end(), neighbour_less);
  return all;
}

// Returns an empty string when equal, else a description of the first difference.
std::string difference(const std::vector<Neighbour>& expected, const std::vector<Neighbour>& actual) {
  if (expected.size() != actual.size()) {
    return "size " + std::to_string(actual.size()) + " instead of " + std::to_string(expected.size());
  }
  for (std::size_t i = 0; i < expected.size(); ++i) {
    if (expected[i].index != actual[i].index || expected[i].squared_distance != actual[i].squared_distance) {
      return "entry " + std::to_string(i) + ": index " + std::to_string(actual[i].index) + " d2 " +
             std::to_string(actual[i].squared_distance) + " instead of index " +
             std::to_string(expected[i].index) + " d2 " + std::to_string(expected[i].squared_distance);
    }
  }
  return "";
}

Points uniform(std::size_t count, unsigned seed) {
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Points points(count);
  for (Eigen::Vector3d& point : points) {
    const double x = unit(generator);
    const double y = unit(generator);
    const double z = unit(generator);
    point = Eigen::Vector3d(x, y, z);
  }
  return points;
}

// Gaussian blobs with a tiny spread around a few far-apart centres.
Points clustered(std::size_t count, unsigned seed) {
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1e-6);
  Points centres(6);
  for (Eigen::Vector3d& centre : centres) {
    const double x = unit(generator);
    const double y = unit(generator);
    const double z = unit(generator);
    centre = Eigen::Vector3d(x, y, z);
  }
  Points points(count);
  for (std::size_t i = 0; i < count; ++i) {
    const double x = normal(generator);
    const double y = normal(generator);
    const double z = normal(generator);
    points[i] = centres[i % centres.size()] + Eigen::Vector3d(x, y, z);
  }
  return points;
}

// Few distinct positions, each repeated many times, in shuffled order.
Points duplicates(std::size_t count, unsigned seed) {
  const Points positions = uniform(37, seed);
  std::mt19937 generator(seed + 1);
  Points points(count);
  for (std::size_t i = 0; i < count; ++i) points[i] = positions[generator() % positions.size()];
  return points;
}

// Integer lattice: many exactly equal distances.
Points lattice(int side) {
  Points points;
  for (int x = 0; x < side; ++x) {
    for (int y = 0; y < side; ++y) {
      for (int z = 0; z < side; ++z) points.emplace_back(x, y, z);
    }
  }
  // A shuffled order so that ties are not broken by the tree's own layout.
  std::mt19937 generator(5);
  std::shuffle(points.begin(), points.end(), generator);
  return points;
}

Points on_line(std::size_t count, unsigned seed) {
  std::mt19937 generator(seed);
  std::uniform_int_distribution<int> step(0, 200);
  Points points(count);
  for (Eigen::Vector3d& point : points) {
    const double t = step(generator) * 0.01;
    point = Eigen::Vector3d(t, 2.0 * t, -t);
  }
  return points;
}

Points on_plane(std::size_t count, unsigned seed) {
  Points points = uniform(count, seed);
  for (Eigen::Vector3d& point : points) point.z() = 0.25;
  return points;
}

// Queries: the points themselves, random points in a box twice the set's size (many
// outside the bounding box) and a few far away.
Points queries_for(const Points& points, std::size_t count, unsigned seed) {
  Eigen::Vector3d low = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d high = -low;
  for (const Eigen::Vector3d& point : points) {
    low = low.cwiseMin(point);
    high = high.cwiseMax(point);
  }
  const Eigen::Vector3d centre = 0.5 * (low + high);
  const Eigen::Vector3d extent = (high - low).cwiseMax(Eigen::Vector3d::Constant(1e-3));
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> symmetric(-1.0, 1.0);
  Points queries;
  for (std::size_t i = 0; i < points.size() && i < count / 2; ++i) queries.push_back(points[i]);
  while (queries.size() < count) {
    const double x = symmetric(generator);
    const double y = symmetric(generator);
    const double z = symmetric(generator);
    queries.push_back(centre + Eigen::Vector3d(x, y, z).cwiseProduct(extent));
  }
  queries.push_back(centre + Eigen::Vector3d(100.0, -50.0, 30.0).cwiseProduct(extent));
  queries.push_back(low - extent);
  return queries;
}

void expect_knn_matches(const Points& points, int leaf_size, const std::vector<std::size_t>& ks,
                        std::size_t query_count) {
  const KdTree tree(points, leaf_size);
  ASSERT_EQ(tree.size(), points.size());
  const Points queries = queries_for(points, query_count, 11);
  std::vector<Neighbour> found;
  for (const std::size_t k : ks) {
    for (std::size_t q = 0; q < queries.size(); ++q) {
      tree.knn(queries[q], k, found);
      const std::string message = difference(brute_knn(points, queries[q], k), found);
      ASSERT_EQ(message, "") << "k = " << k << ", query " << q << ", leaf size " << leaf_size;
    }
  }
}

void expect_radius_matches(const Points& points, int leaf_size, const std::vector<double>& radii,
                           std::size_t query_count) {
  const KdTree tree(points, leaf_size);
  const Points queries = queries_for(points, query_count, 13);
  std::vector<Neighbour> found;
  for (const double radius : radii) {
    for (std::size_t q = 0; q < queries.size(); ++q) {
      tree.radius_search(queries[q], radius, found);
      const std::string message = difference(brute_radius(points, queries[q], radius), found);
      ASSERT_EQ(message, "") << "radius = " << radius << ", query " << q << ", leaf size " << leaf_size;
    }
  }
}

const std::vector<std::size_t> ks = {1, 2, 7, 15, 32, 33, 60};

TEST(KdTreeKnn, UniformMatchesBruteForce) {
  const Points points = uniform(3000, 1);
  for (const int leaf : {1, 5, 12, 40}) expect_knn_matches(points, leaf, ks, 200);
}

TEST(KdTreeKnn, ClusteredMatchesBruteForce) {
  const Points points = clustered(2400, 2);
  for (const int leaf : {3, 12}) expect_knn_matches(points, leaf, ks, 200);
}

TEST(KdTreeKnn, DuplicatesMatchBruteForce) {
  const Points points = duplicates(1500, 3);
  for (const int leaf : {1, 12}) expect_knn_matches(points, leaf, ks, 150);
}

TEST(KdTreeKnn, LatticeTiesMatchBruteForce) {
  const Points points = lattice(9);
  for (const int leaf : {2, 12}) expect_knn_matches(points, leaf, ks, 200);
}

TEST(KdTreeKnn, LineAndPlaneMatchBruteForce) {
  expect_knn_matches(on_line(1200, 4), 12, ks, 150);
  expect_knn_matches(on_plane(1500, 5), 12, ks, 150);
}

TEST(KdTreeKnn, IdenticalPointsComeInIndexOrder) {
  const Points points(300, Eigen::Vector3d(0.5, -1.0, 2.0));
  const KdTree tree(points, 4);
  const std::vector<Neighbour> found = tree.knn(Eigen::Vector3d(0.5, -1.0, 2.5), 20);
  ASSERT_EQ(found.size(), 20u);
  for (std::size_t i = 0; i < found.size(); ++i) {
    EXPECT_EQ(found[i].index, i);
    EXPECT_EQ(found[i].squared_distance, 0.25);
  }
  expect_knn_matches(points, 4, {1, 15, 50}, 20);
}

TEST(KdTreeKnn, MoreThanSizeReturnsAllSorted) {
  const Points points = uniform(50, 6);
  const KdTree tree(points);
  const Eigen::Vector3d query(0.3, 0.3, 0.3);
  const std::vector<Neighbour> found = tree.knn(query, 80);
  EXPECT_EQ(difference(brute_knn(points, query, 50), found), "");
  EXPECT_TRUE(tree.knn(query, 0).empty());
}

TEST(KdTreeKnn, LeafLargerThanSetIsOneBucket) {
  expect_knn_matches(uniform(100, 25), 1 << 30, {1, 15, 100}, 30);
}

TEST(KdTreeKnn, EmptyTreeGivesNothing) {
  const KdTree tree(Points{});
  EXPECT_EQ(tree.size(), 0u);
  EXPECT_TRUE(tree.knn(Eigen::Vector3d(1, 2, 3), 5).empty());
  EXPECT_TRUE(tree.radius_search(Eigen::Vector3d(1, 2, 3), 10.0).empty());
  EXPECT_TRUE(tree.knn_all(Points(4, Eigen::Vector3d::Zero()), 3).empty());
  std::vector<Index> offsets;
  std::vector<Index> indices;
  tree.radius_all(Points(3, Eigen::Vector3d::Zero()), 1.0, offsets, indices);
  EXPECT_EQ(offsets, std::vector<Index>(4, 0));
  EXPECT_TRUE(indices.empty());
  const KdTree default_tree;
  EXPECT_TRUE(default_tree.knn(Eigen::Vector3d(1, 2, 3), 5).empty());
}

TEST(KdTreeRadius, UniformMatchesBruteForce) {
  const Points points = uniform(3000, 7);
  for (const int leaf : {1, 12, 40}) expect_radius_matches(points, leaf, {0.0, 0.03, 0.1, 0.3, 5.0}, 150);
}

TEST(KdTreeRadius, ClusteredMatchesBruteForce) {
  expect_radius_matches(clustered(2400, 8), 12, {0.0, 1e-6, 3e-6, 0.2, 2.0}, 150);
}

TEST(KdTreeRadius, DuplicatesAndLatticeMatchBruteForce) {
  expect_radius_matches(duplicates(1500, 9), 12, {0.0, 0.1, 0.4}, 150);
  // Radii equal to lattice distances: points exactly on the sphere are included.
  expect_radius_matches(lattice(8), 6, {0.0, 1.0, std::sqrt(2.0), std::sqrt(3.0), 2.0}, 150);
}

TEST(KdTreeRadius, LineAndPlaneMatchBruteForce) {
  expect_radius_matches(on_line(1200, 10), 12, {0.0, 0.01, 0.1}, 150);
  expect_radius_matches(on_plane(1500, 11), 12, {0.0, 0.05, 0.2}, 150);
}

TEST(KdTreeRadius, ZeroRadiusFindsExactCopies) {
  Points points = uniform(200, 12);
  points.push_back(points[17]);
  points.push_back(points[17]);
  const KdTree tree(points);
  const std::vector<Neighbour> found = tree.radius_search(points[17], 0.0);
  ASSERT_EQ(found.size(), 3u);
  EXPECT_EQ(found[0].index, 17u);
  EXPECT_EQ(found[1].index, 200u);
  EXPECT_EQ(found[2].index, 201u);
  EXPECT_TRUE(tree.radius_search(Eigen::Vector3d(0.5, 0.5, 7.0), 0.0).empty());
}

Points batch_queries() {
  Points queries = uniform(700, 21);
  for (Eigen::Vector3d& query : queries) query = 1.4 * query - Eigen::Vector3d::Constant(0.2);
  return queries;
}

TEST(KdTreeBatch, KnnAllEqualsSingleQueries) {
  const Points points = clustered(1000, 14);
  Points all_points = uniform(1500, 15);
  all_points.insert(all_points.end(), points.begin(), points.end());
  const KdTree tree(all_points);
  const Points queries = batch_queries();
  for (const std::size_t k : {std::size_t{1}, std::size_t{15}, std::size_t{40}}) {
    const std::vector<Index> table = tree.knn_all(queries, k);
    ASSERT_EQ(table.size(), queries.size() * k);
    for (std::size_t q = 0; q < queries.size(); ++q) {
      const std::vector<Neighbour> expected = brute_knn(all_points, queries[q], k);
      for (std::size_t j = 0; j < k; ++j) ASSERT_EQ(table[q * k + j], expected[j].index) << q << " " << j;
    }
  }
  // k larger than the set: rows of size() entries.
  const KdTree small(uniform(10, 16));
  EXPECT_EQ(small.knn_all(queries, 25).size(), queries.size() * 10);
}

TEST(KdTreeBatch, RadiusAllEqualsSingleQueries) {
  const Points points = uniform(2500, 17);
  const KdTree tree(points);
  const Points queries = batch_queries();
  std::vector<Index> offsets;
  std::vector<Index> indices;
  tree.radius_all(queries, 0.12, offsets, indices);
  ASSERT_EQ(offsets.size(), queries.size() + 1);
  EXPECT_EQ(offsets.front(), 0u);
  EXPECT_EQ(offsets.back(), indices.size());
  std::size_t nonempty = 0;
  for (std::size_t q = 0; q < queries.size(); ++q) {
    const std::vector<Neighbour> expected = brute_radius(points, queries[q], 0.12);
    ASSERT_EQ(offsets[q + 1] - offsets[q], expected.size()) << q;
    for (std::size_t j = 0; j < expected.size(); ++j) {
      ASSERT_EQ(indices[offsets[q] + j], expected[j].index) << q << " " << j;
    }
    nonempty += expected.empty() ? 0 : 1;
  }
  EXPECT_GT(nonempty, queries.size() / 2);
}

TEST(KdTreeBatch, SameResultWithOneAndTwoThreads) {
  const int threads = omp_get_max_threads();
  Points points = clustered(2000, 18);
  const Points spread = uniform(2000, 19);
  points.insert(points.end(), spread.begin(), spread.end());
  const KdTree tree(points);
  // More queries than one radius_all block, so that several threads share the work.
  Points queries = uniform(5000, 20);

  std::vector<std::vector<Index>> tables;
  std::vector<std::vector<Index>> offsets(2);
  std::vector<std::vector<Index>> indices(2);
  for (const int count : {1, 2}) {
    omp_set_num_threads(count);
    tables.push_back(tree.knn_all(queries, 15));
    tree.radius_all(queries, 0.07, offsets[tables.size() - 1], indices[tables.size() - 1]);
  }
  omp_set_num_threads(threads);
  EXPECT_EQ(tables[0], tables[1]);
  EXPECT_EQ(offsets[0], offsets[1]);
  EXPECT_EQ(indices[0], indices[1]);
  EXPECT_GT(indices[0].size(), queries.size());
  // Spot-check one row against brute force so that equal-but-wrong cannot pass.
  const std::vector<Neighbour> expected = brute_knn(points, queries[4321], 15);
  for (std::size_t j = 0; j < 15; ++j) EXPECT_EQ(tables[1][4321 * 15 + j], expected[j].index);
}

TEST(KdTreeErrors, NonFinitePointNamesItsIndex) {
  Points points = uniform(30, 22);
  points[23].y() = std::numeric_limits<double>::quiet_NaN();
  try {
    const KdTree tree(points);
    FAIL() << "no exception for a NaN point";
  } catch (const fabcore::InputError& error) {
    EXPECT_NE(std::string(error.what()).find("point 23 "), std::string::npos) << error.what();
  }
  points[23].y() = 0.0;
  points[5].z() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(KdTree{points}, fabcore::InputError);
}

TEST(KdTreeErrors, BadQueriesAndArgumentsThrow) {
  const KdTree tree(uniform(100, 23));
  const Eigen::Vector3d bad(0.0, std::numeric_limits<double>::quiet_NaN(), 0.0);
  const Eigen::Vector3d infinite(std::numeric_limits<double>::infinity(), 0.0, 0.0);
  EXPECT_THROW(tree.knn(bad, 3), fabcore::InputError);
  EXPECT_THROW(tree.knn(infinite, 3), fabcore::InputError);
  EXPECT_THROW(tree.radius_search(bad, 0.1), fabcore::InputError);
  EXPECT_THROW(tree.radius_search(Eigen::Vector3d::Zero(), -0.1), fabcore::InputError);
  EXPECT_THROW(tree.radius_search(Eigen::Vector3d::Zero(), std::nan("")), fabcore::InputError);
  Points queries(10, Eigen::Vector3d::Zero());
  queries[7] = bad;
  EXPECT_THROW(tree.knn_all(queries, 3), fabcore::InputError);
  std::vector<Index> offsets;
  std::vector<Index> indices;
  EXPECT_THROW(tree.radius_all(queries, 0.1, offsets, indices), fabcore::InputError);
  EXPECT_THROW(KdTree(uniform(10, 24), 0), fabcore::InputError);
  // The empty tree still rejects a non-finite query.
  EXPECT_THROW(KdTree().knn(bad, 1), fabcore::InputError);
}

}  // namespace
