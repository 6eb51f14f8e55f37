// KdTree: a static 3D KD-tree over a point set, built once in O(n log n), for k-nearest
// and fixed-radius queries. Queries are const and lock-free, so many threads may query
// one tree at once; the batch functions run in parallel (OpenMP) and give the same result
// for any thread count. Ties in distance are broken by the smaller point index.
#pragma once

#include "fabcore/mesh_data.h"

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

namespace fabcore {

struct Neighbour {
  Index index;
  double squared_distance;
};

class KdTree {
public:
  KdTree() = default;
  // Keeps a copy of the points. leaf_size: the most points a leaf holds.
  // Throws InputError for a non-finite point (naming its index), leaf_size < 1, or more
  // points than Index can number.
  explicit KdTree(const std::vector<Eigen::Vector3d>& points, int leaf_size = 12);

  std::size_t size() const { return points_.size(); }
  const std::vector<Eigen::Vector3d>& points() const { return points_; }

  // The k nearest points to `query`, nearest first (fewer if the tree is smaller).
  // The result is written to `result` (cleared first) to avoid allocations in loops.
  // Squared distances are (px-qx)^2 + (py-qy)^2 + (pz-qz)^2 evaluated in that order, so
  // results equal a brute-force scan that does the same. Throws InputError for a
  // non-finite query.
  void knn(const Eigen::Vector3d& query, std::size_t k, std::vector<Neighbour>& result) const;
  std::vector<Neighbour> knn(const Eigen::Vector3d& query, std::size_t k) const;

  // Every point with squared distance <= radius^2, sorted by distance, then by index.
  // Throws InputError for a non-finite query or a radius that is negative or not finite.
  void radius_search(const Eigen::Vector3d& query, double radius, std::vector<Neighbour>& result) const;
  std::vector<Neighbour> radius_search(const Eigen::Vector3d& query, double radius) const;

  // Batch queries in parallel: the k nearest of every query point, as a row-major
  // table (queries.size() x k indices; k = min(k, size())).
  std::vector<Index> knn_all(const std::vector<Eigen::Vector3d>& queries, std::size_t k) const;
  // Batch radius queries: neighbours of query q are indices[offsets[q] .. offsets[q+1]).
  void radius_all(const std::vector<Eigen::Vector3d>& queries, double radius,
                  std::vector<Index>& offsets, std::vector<Index>& indices) const;

private:
  // Nodes are stored in depth-first order: an inner node's first child follows it, its
  // second child is at `second`. Every node covers tree positions [begin, end).
  struct Node {
    // Inner node: the largest coordinate along `axis` in the first child and the
    // smallest in the second child (the empty slab between them is never searched).
    double first_max;
    double second_min;
    Index begin;
    Index end;
    Index second;
    std::int32_t axis;  // -1 for a leaf
  };

  template <class Collector>
  void search(const double* query, Collector& collector) const;

  std::vector<Eigen::Vector3d> points_;
  // Coordinates in tree order, one block per leaf: the leaf's x values, then its y
  // values, then its z values, so that a leaf scan reads contiguous memory.
  std::vector<double> coordinates_;
  std::vector<Index> order_;  // original index of the point at each tree position
  std::vector<Node> nodes_;
  std::array<double, 6> bounds_{};  // min x, y, z, max x, y, z of all points
};

}  // namespace fabcore
