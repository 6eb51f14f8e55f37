// KdTree: a static 3D KD-tree over a point set, built once in O(n log n), for k-nearest
// and fixed-radius queries. Queries are const and lock-free, so many threads may query
// one tree at once; the batch functions run in parallel (OpenMP) and give the same result
// for any thread count. Ties in distance are broken by the smaller point index.
#pragma once

#include "fabcore/mesh_data.h"

#include <Eigen/Core>
#include <vector>

namespace fabcore {

struct Neighbour {
  Index index;
  double squared_distance;
};

class KdTree {
public:
  KdTree() = default;
  // Keeps a copy of the points. leaf_size: points per leaf.
  explicit KdTree(const std::vector<Eigen::Vector3d>& points, int leaf_size = 12);

  std::size_t size() const { return points_.size(); }
  const std::vector<Eigen::Vector3d>& points() const { return points_; }

  // The k nearest points to `query`, nearest first (fewer if the tree is smaller).
  // The result is written to `result` (cleared first) to avoid allocations in loops.
  void knn(const Eigen::Vector3d& query, std::size_t k, std::vector<Neighbour>& result) const;
  std::vector<Neighbour> knn(const Eigen::Vector3d& query, std::size_t k) const;

  // Every point with squared distance <= radius^2, sorted by distance.
  void radius_search(const Eigen::Vector3d& query, double radius, std::vector<Neighbour>& result) const;
  std::vector<Neighbour> radius_search(const Eigen::Vector3d& query, double radius) const;

  // Batch queries in parallel: the k nearest of every query point, as a row-major
  // table (queries.size() x k indices; k = min(k, size())).
  std::vector<Index> knn_all(const std::vector<Eigen::Vector3d>& queries, std::size_t k) const;
  // Batch radius queries: neighbours of query q are indices[offsets[q] .. offsets[q+1]).
  void radius_all(const std::vector<Eigen::Vector3d>& queries, double radius,
                  std::vector<Index>& offsets, std::vector<Index>& indices) const;

private:
  struct Node;
  std::vector<Eigen::Vector3d> points_;
  std::vector<Index> order_;
  std::vector<Node> nodes_;
  int leaf_size_ = 12;
};

}  // namespace fabcore
