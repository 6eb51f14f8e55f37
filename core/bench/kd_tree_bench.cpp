// Benchmark of fabcore::KdTree against nanoflann on uniform random points in the unit
// cube: tree build, 15-nearest-neighbour queries and fixed-radius queries (a ball holds
// about 30 points), single-threaded, every point of the set queried in the same order.
#include "fabcore/constants.h"
#include "fabcore/kd_tree.h"

#include <benchmark/benchmark.h>
#include <nanoflann.hpp>

#include <cmath>
#include <cstdint>
#include <map>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace {

// The same maximum leaf size for both trees.
constexpr int leaf_size = 12;
constexpr std::size_t neighbour_count = 15;
constexpr double points_per_ball = 30.0;
using fabcore::pi;

const std::vector<Eigen::Vector3d>& uniform_points(std::size_t count) {
  static std::map<std::size_t, std::vector<Eigen::Vector3d>> cache;
  std::vector<Eigen::Vector3d>& points = cache[count];
  if (points.empty()) {
    std::mt19937_64 generator(20240601);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    points.resize(count);
    for (Eigen::Vector3d& point : points) {
      const double x = uniform(generator);
      const double y = uniform(generator);
      const double z = uniform(generator);
      point = Eigen::Vector3d(x, y, z);
    }
  }
  return points;
}

// Radius of a ball that holds points_per_ball points on average at this density.
double ball_radius(std::size_t count) {
  return std::cbrt(points_per_ball / (static_cast<double>(count) * 4.0 / 3.0 * pi));
}

// nanoflann's dataset interface over the same point vector.
struct PointCloud {
  const std::vector<Eigen::Vector3d>& points;
  std::size_t kdtree_get_point_count() const { return points.size(); }
  double kdtree_get_pt(std::size_t index, std::size_t axis) const {
    return points[index][static_cast<Eigen::Index>(axis)];
  }
  template <class BoundingBox>
  bool kdtree_get_bbox(BoundingBox&) const {
    return false;
  }
};

using NanoflannTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointCloud>,
                                        PointCloud, 3, std::uint32_t>;

void build_fabcore(benchmark::State& state, std::size_t count) {
  const std::vector<Eigen::Vector3d>& points = uniform_points(count);
  for (auto _ : state) {
    fabcore::KdTree tree(points, leaf_size);
    benchmark::DoNotOptimize(tree.size());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(count));
}

void build_nanoflann(benchmark::State& state, std::size_t count) {
  const std::vector<Eigen::Vector3d>& points = uniform_points(count);
  const PointCloud cloud{points};
  for (auto _ : state) {
    NanoflannTree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(leaf_size));
    benchmark::DoNotOptimize(tree.root_node);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(count));
}

void knn_fabcore(benchmark::State& state, std::size_t count) {
  const std::vector<Eigen::Vector3d>& points = uniform_points(count);
  const fabcore::KdTree tree(points, leaf_size);
  std::vector<fabcore::Neighbour> neighbours;
  for (auto _ : state) {
    std::uint64_t checksum = 0;
    for (const Eigen::Vector3d& point : points) {
      tree.knn(point, neighbour_count, neighbours);
      checksum += neighbours.back().index;
    }
    benchmark::DoNotOptimize(checksum);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(count));
}

void knn_nanoflann(benchmark::State& state, std::size_t count) {
  const std::vector<Eigen::Vector3d>& points = uniform_points(count);
  const PointCloud cloud{points};
  const NanoflannTree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(leaf_size));
  std::uint32_t indices[neighbour_count];
  double squared_distances[neighbour_count];
  for (auto _ : state) {
    std::uint64_t checksum = 0;
    for (const Eigen::Vector3d& point : points) {
      tree.knnSearch(point.data(), neighbour_count, indices, squared_distances);
      checksum += indices[neighbour_count - 1];
    }
    benchmark::DoNotOptimize(checksum);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(count));
}

void radius_fabcore(benchmark::State& state, std::size_t count) {
  const std::vector<Eigen::Vector3d>& points = uniform_points(count);
  const fabcore::KdTree tree(points, leaf_size);
  const double radius = ball_radius(count);
  std::vector<fabcore::Neighbour> neighbours;
  std::uint64_t found = 0;
  for (auto _ : state) {
    found = 0;
    for (const Eigen::Vector3d& point : points) {
      tree.radius_search(point, radius, neighbours);
      found += neighbours.size();
    }
    benchmark::DoNotOptimize(found);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(count));
  state.counters["neighbours"] = static_cast<double>(found) / static_cast<double>(count);
}

void radius_nanoflann(benchmark::State& state, std::size_t count) {
  const std::vector<Eigen::Vector3d>& points = uniform_points(count);
  const PointCloud cloud{points};
  const NanoflannTree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(leaf_size));
  const double radius = ball_radius(count);
  // With the L2 metrics nanoflann compares squared distances with this "radius".
  const double squared_radius = radius * radius;
  std::vector<std::pair<std::uint32_t, double>> matches;
  const nanoflann::SearchParams sorted(32, 0.0f, true);
  std::uint64_t found = 0;
  for (auto _ : state) {
    found = 0;
    for (const Eigen::Vector3d& point : points) {
      tree.radiusSearch(point.data(), squared_radius, matches, sorted);
      found += matches.size();
    }
    benchmark::DoNotOptimize(found);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(count));
  state.counters["neighbours"] = static_cast<double>(found) / static_cast<double>(count);
}

// Registered by name so that they read e.g. "KnnQuery/fabcore/1000000".
const bool registered = [] {
  using Function = void (*)(benchmark::State&, std::size_t);
  const std::pair<const char*, Function> benchmarks[] = {
      {"KdBuild/fabcore/", build_fabcore},   {"KdBuild/nanoflann/", build_nanoflann},
      {"KnnQuery/fabcore/", knn_fabcore},    {"KnnQuery/nanoflann/", knn_nanoflann},
      {"RadiusQuery/fabcore/", radius_fabcore}, {"RadiusQuery/nanoflann/", radius_nanoflann},
  };
  for (const std::size_t count : {std::size_t{100000}, std::size_t{1000000}}) {
    for (const auto& [prefix, function] : benchmarks) {
      benchmark::RegisterBenchmark((prefix + std::to_string(count)).c_str(), function, count)
          ->Unit(benchmark::kMillisecond);
    }
  }
  return true;
}();

}  // namespace
