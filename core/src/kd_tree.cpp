// KdTree: sliding-midpoint splits of each node's tight bounding box (Maneewongvatana and
// Mount 1999) with a median fallback, over the bucket KD-tree of Friedman, Bentley and
// Finkel 1977; leaf buckets stored contiguously in tree order; a depth-first search that
// prunes a subtree by an exact lower bound on the squared distance to its points.
#include "fabcore/kd_tree.h"

#include "fabcore/error.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace fabcore {

namespace {

constexpr double infinity = std::numeric_limits<double>::infinity();

struct Box {
  double min[3];
  double max[3];
};

// The build works on the coordinates as consecutive (x, y, z) triples with the original
// indices alongside, partitioned in place; each leaf is rearranged at the end.
struct BuildArrays {
  double* coordinates;
  Index* order;

  void swap(std::size_t a, std::size_t b) const {
    std::swap(coordinates[3 * a], coordinates[3 * b]);
    std::swap(coordinates[3 * a + 1], coordinates[3 * b + 1]);
    std::swap(coordinates[3 * a + 2], coordinates[3 * b + 2]);
    std::swap(order[a], order[b]);
  }

  Box bounding_box(std::size_t begin, std::size_t end) const {
    Box box{{infinity, infinity, infinity}, {-infinity, -infinity, -infinity}};
    for (std::size_t i = begin; i < end; ++i) {
      const double* point = coordinates + 3 * i;
      for (int axis = 0; axis < 3; ++axis) {
        box.min[axis] = std::min(box.min[axis], point[axis]);
        box.max[axis] = std::max(box.max[axis], point[axis]);
      }
    }
    return box;
  }

  // Moves the points of [begin, end) with coordinate < cut along `axis` to the front and
  // returns where the others start. Block partitioning (Edelkamp and Weiss 2016,
  // "BlockQuicksort"): the sides of each element are first recorded without branches for
  // a block at each end, then the misplaced pairs are swapped, so the unpredictable
  // comparisons cost no branch mispredictions.
  std::size_t partition(std::size_t begin, std::size_t end, int axis, double cut) const {
    constexpr std::size_t block = 64;
    const double* key = coordinates + axis;
    std::uint8_t misplaced_low[block];
    std::uint8_t misplaced_high[block];
    std::size_t low = begin;  // [begin, low) < cut
    std::size_t high = end;   // [high, end) >= cut
    std::size_t count_low = 0;
    std::size_t count_high = 0;
    std::size_t start_low = 0;
    std::size_t start_high = 0;
    while (high - low > 2 * block) {
      if (count_low == 0) {
        start_low = 0;
        for (std::size_t j = 0; j < block; ++j) {
          misplaced_low[count_low] = static_cast<std::uint8_t>(j);
          count_low += !(key[3 * (low + j)] < cut);
        }
      }
      if (count_high == 0) {
        start_high = 0;
        for (std::size_t j = 0; j < block; ++j) {
          misplaced_high[count_high] = static_cast<std::uint8_t>(j);
          count_high += key[3 * (high - 1 - j)] < cut;
        }
      }
      const std::size_t pairs = std::min(count_low, count_high);
      for (std::size_t k = 0; k < pairs; ++k) {
        swap(low + misplaced_low[start_low + k], high - 1 - misplaced_high[start_high + k]);
      }
      count_low -= pairs;
      count_high -= pairs;
      start_low += pairs;
      start_high += pairs;
      if (count_low == 0) low += block;
      if (count_high == 0) high -= block;
    }
    // The rest (at most two blocks and a half-done one) by a plain two-sided scan.
    for (;;) {
      while (low < high && key[3 * low] < cut) ++low;
      while (low < high && !(key[3 * (high - 1)] < cut)) --high;
      if (low >= high) return low;
      swap(low, high - 1);
      ++low;
      --high;
    }
  }

  // Places the point of rank `middle` (along `axis`) at `middle`, smaller ones before it.
  // Only used where the midpoint split is badly unbalanced, so the copy does not matter.
  void select(std::size_t begin, std::size_t end, std::size_t middle, int axis) const {
    struct Record {
      double coordinate[3];
      Index index;
    };
    std::vector<Record> records(end - begin);
    for (std::size_t i = begin; i < end; ++i) {
      records[i - begin] = Record{{coordinates[3 * i], coordinates[3 * i + 1], coordinates[3 * i + 2]},
                                  order[i]};
    }
    std::nth_element(records.begin(), records.begin() + static_cast<std::ptrdiff_t>(middle - begin),
                     records.end(), [axis](const Record& a, const Record& b) {
                       return a.coordinate[axis] < b.coordinate[axis];
                     });
    for (std::size_t i = begin; i < end; ++i) {
      const Record& record = records[i - begin];
      for (int c = 0; c < 3; ++c) coordinates[3 * i + c] = record.coordinate[c];
      order[i] = record.index;
    }
  }
};

// Asks the kernel to back the untouched buffer with 2 MiB pages where it can. A large
// tree is otherwise dominated by the first-touch fault of every 4 KiB page of its copies;
// the advice is only a hint, so failure is harmless.
template <class Value>
void advise_huge_pages(const std::vector<Value>& buffer) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t huge_page = std::uintptr_t{1} << 21;
  const auto first = reinterpret_cast<std::uintptr_t>(buffer.data());
  const std::uintptr_t last = first + buffer.capacity() * sizeof(Value);
  const std::uintptr_t begin = (first + huge_page - 1) & ~(huge_page - 1);
  const std::uintptr_t end = last & ~(huge_page - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)buffer;
#endif
}

std::string describe_point(const Eigen::Vector3d& point) {
  std::ostringstream text;
  text.precision(17);
  text << "(" << point.x() << ", " << point.y() << ", " << point.z() << ")";
  return text.str();
}

void require_finite_query(const Eigen::Vector3d& query, const char* function) {
  if (!std::isfinite(query.x()) || !std::isfinite(query.y()) || !std::isfinite(query.z())) {
    throw InputError(std::string("KdTree::") + function + ": the query point " +
                     describe_point(query) + " is not finite; pass finite coordinates");
  }
}

void require_valid_radius(double radius, const char* function) {
  if (!(radius >= 0.0) || !std::isfinite(radius)) {
    std::ostringstream text;
    text << "KdTree::" << function << ": the radius " << radius
         << " is invalid; pass a finite radius >= 0";
    throw InputError(text.str());
  }
}

// Orders neighbours by squared distance, then by index: the tie rule of every query.
bool closer(double distance_a, Index index_a, double distance_b, Index index_b) {
  return distance_a < distance_b || (distance_a == distance_b && index_a < index_b);
}

// A function object rather than a function pointer, so that sorting inlines it.
struct NeighbourLess {
  bool operator()(const Neighbour& a, const Neighbour& b) const {
    return closer(a.squared_distance, a.index, b.squared_distance, b.index);
  }
};
constexpr NeighbourLess neighbour_less{};

// The k best candidates for small k, kept insertion-sorted in fixed arrays so that a
// query allocates nothing and the current worst distance is one load away.
class SmallKnnCollector {
public:
  static constexpr std::size_t capacity = 32;

  explicit SmallKnnCollector(std::size_t k) : k_(k) {}

  double bound() const { return worst_; }

  void add(const double* distances, const Index* indices, std::size_t count) {
    for (std::size_t i = 0; i < count; ++i) {
      if (distances[i] <= worst_) insert(distances[i], indices[i]);
    }
  }

  void write(std::vector<Neighbour>& result) const {
    result.resize(count_);
    for (std::size_t i = 0; i < count_; ++i) result[i] = Neighbour{index_[i], distance_[i]};
  }

private:
  void insert(double distance, Index index) {
    if (count_ == k_) {
      // A tie with the current worst enters only with a smaller index.
      if (distance == worst_ && index > index_[k_ - 1]) return;
      --count_;
    }
    std::size_t position = count_;
    while (position > 0 && closer(distance, index, distance_[position - 1], index_[position - 1])) {
      distance_[position] = distance_[position - 1];
      index_[position] = index_[position - 1];
      --position;
    }
    distance_[position] = distance;
    index_[position] = index;
    ++count_;
    if (count_ == k_) worst_ = distance_[k_ - 1];
  }

  std::size_t k_;
  std::size_t count_ = 0;
  double worst_ = infinity;
  double distance_[capacity];
  Index index_[capacity];
};

// The k best candidates for large k: a max-heap (by distance, then index) in the
// caller's result vector.
class LargeKnnCollector {
public:
  LargeKnnCollector(std::size_t k, std::vector<Neighbour>& heap) : k_(k), heap_(heap) {
    heap_.clear();
    heap_.reserve(k);
  }

  double bound() const { return worst_; }

  void add(const double* distances, const Index* indices, std::size_t count) {
    for (std::size_t i = 0; i < count; ++i) {
      if (distances[i] > worst_) continue;
      const Neighbour candidate{indices[i], distances[i]};
      if (heap_.size() < k_) {
        heap_.push_back(candidate);
        std::push_heap(heap_.begin(), heap_.end(), neighbour_less);
        if (heap_.size() == k_) worst_ = heap_.front().squared_distance;
      } else if (neighbour_less(candidate, heap_.front())) {
        std::pop_heap(heap_.begin(), heap_.end(), neighbour_less);
        heap_.back() = candidate;
        std::push_heap(heap_.begin(), heap_.end(), neighbour_less);
        worst_ = heap_.front().squared_distance;
      }
    }
  }

  void finish() { std::sort_heap(heap_.begin(), heap_.end(), neighbour_less); }

private:
  std::size_t k_;
  std::vector<Neighbour>& heap_;
  double worst_ = infinity;
};

class RadiusCollector {
public:
  RadiusCollector(double squared_radius, std::vector<Neighbour>& result)
      : squared_radius_(squared_radius), result_(result) {
    result_.clear();
  }

  double bound() const { return squared_radius_; }

  void add(const double* distances, const Index* indices, std::size_t count) {
    for (std::size_t i = 0; i < count; ++i) {
      if (distances[i] <= squared_radius_) result_.push_back(Neighbour{indices[i], distances[i]});
    }
  }

  void finish() { std::sort(result_.begin(), result_.end(), neighbour_less); }

private:
  double squared_radius_;
  std::vector<Neighbour>& result_;
};

// Lower bound on the squared distance from the query to any point of a node, from the
// per-axis gaps between the query and the node's extent. Rounding is monotone, so this
// evaluated bound never exceeds a point's evaluated squared distance (same order of
// operations): pruning with it is exact, not approximate.
inline double gap_bound(const double* gap) {
  return gap[0] * gap[0] + gap[1] * gap[1] + gap[2] * gap[2];
}

}  // namespace

KdTree::KdTree(const std::vector<Eigen::Vector3d>& points, int leaf_size) {
  if (leaf_size < 1) {
    throw InputError("KdTree: leaf_size is " + std::to_string(leaf_size) +
                     "; pass a leaf size of at least 1");
  }
  if (points.size() >= static_cast<std::size_t>(invalid_index)) {
    throw InputError("KdTree: " + std::to_string(points.size()) +
                     " points are more than a 32-bit index can number; split the point set");
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d& point = points[i];
    if (!std::isfinite(point.x()) || !std::isfinite(point.y()) || !std::isfinite(point.z())) {
      throw InputError("KdTree: point " + std::to_string(i) + " is not finite " +
                       describe_point(point) + "; remove or fix it before building the tree");
    }
  }
  const std::size_t count = points.size();
  if (count == 0) return;
  points_.reserve(count);
  advise_huge_pages(points_);
  points_.assign(points.begin(), points.end());

  // Eigen::Vector3d is three packed doubles, so the input is already a triple array.
  static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double), "Vector3d must be packed");
  coordinates_.reserve(3 * count);
  advise_huge_pages(coordinates_);
  coordinates_.assign(points.front().data(), points.front().data() + 3 * count);
  order_.reserve(count);
  advise_huge_pages(order_);
  for (std::size_t i = 0; i < count; ++i) order_.push_back(static_cast<Index>(i));

  const std::size_t leaf = static_cast<std::size_t>(leaf_size);
  nodes_.reserve(4 * (count / leaf) + 1);
  advise_huge_pages(nodes_);
  // Sliding-midpoint splits (Maneewongvatana and Mount 1999): cut the widest side of the
  // node's tight box in the middle, which follows the shape of clustered data; a cut
  // that leaves less than a sixteenth on one side falls back to the median, which
  // bounds the depth by log(n) / log(16 / 15).
  struct Builder {
    std::vector<Node>& nodes;
    BuildArrays arrays;
    std::size_t leaf;

    // Builds the subtree over [begin, end) and returns its tight bounding box.
    Box build(std::size_t begin, std::size_t end) {
      const Box box = arrays.bounding_box(begin, end);
      const std::size_t node = nodes.size();
      nodes.push_back(Node{0.0, 0.0, static_cast<Index>(begin), static_cast<Index>(end), 0, -1});
      const std::size_t count = end - begin;
      if (count <= leaf) return box;
      int axis = 0;
      for (int candidate = 1; candidate < 3; ++candidate) {
        if (box.max[candidate] - box.min[candidate] > box.max[axis] - box.min[axis]) axis = candidate;
      }
      const double cut = 0.5 * (box.min[axis] + box.max[axis]);
      std::size_t middle = arrays.partition(begin, end, axis, cut);
      const std::size_t smaller = std::min(middle - begin, end - middle);
      if (smaller < count / 16 || smaller == 0) {
        middle = begin + count / 2;
        arrays.select(begin, end, middle, axis);
      }
      const Box first = build(begin, middle);
      nodes[node].second = static_cast<Index>(nodes.size());
      const Box second = build(middle, end);
      nodes[node].axis = axis;
      nodes[node].first_max = first.max[axis];
      nodes[node].second_min = second.min[axis];
      return box;
    }
  };
  const Box box = Builder{nodes_, BuildArrays{coordinates_.data(), order_.data()}, leaf}.build(0, count);
  for (int axis = 0; axis < 3; ++axis) {
    bounds_[axis] = box.min[axis];
    bounds_[3 + axis] = box.max[axis];
  }

  // Each leaf's triples become its x values, then its y values, then its z values.
  std::vector<double> triples(3 * std::min(leaf, count));
  for (const Node& node : nodes_) {
    if (node.axis >= 0) continue;
    const std::size_t size = node.end - node.begin;
    double* block = coordinates_.data() + 3 * static_cast<std::size_t>(node.begin);
    std::copy(block, block + 3 * size, triples.begin());
    for (std::size_t i = 0; i < size; ++i) {
      block[i] = triples[3 * i];
      block[size + i] = triples[3 * i + 1];
      block[2 * size + i] = triples[3 * i + 2];
    }
  }
}

template <class Collector>
void KdTree::search(const double* query, Collector& collector) const {
  if (nodes_.empty()) return;
  struct Walker {
    const Node* nodes;
    const double* coordinates;
    const Index* order;
    const double* query;
    Collector& collector;

    void scan(const Node& node) {
      constexpr std::size_t chunk = 32;
      double distances[chunk];
      const std::size_t size = node.end - node.begin;
      const double* xs = coordinates + 3 * static_cast<std::size_t>(node.begin);
      const double* ys = xs + size;
      const double* zs = ys + size;
      const Index* indices = order + node.begin;
      const double qx = query[0];
      const double qy = query[1];
      const double qz = query[2];
      for (std::size_t start = 0; start < size; start += chunk) {
        const std::size_t stop = std::min(size, start + chunk);
        for (std::size_t i = start; i < stop; ++i) {
          const double dx = xs[i] - qx;
          const double dy = ys[i] - qy;
          const double dz = zs[i] - qz;
          distances[i - start] = dx * dx + dy * dy + dz * dz;
        }
        collector.add(distances, indices + start, stop - start);
      }
    }

    // gap[axis]: a lower bound on |query - p| along each axis for every point p of the
    // node (zero where the query lies within the node's extent).
    void visit(std::size_t index, double* gap) {
      const Node& node = nodes[index];
      if (node.axis < 0) {
        scan(node);
        return;
      }
      const int axis = node.axis;
      const double value = query[axis];
      const double saved = gap[axis];
      const double first_gap = value > node.first_max ? value - node.first_max : saved;
      const double second_gap = value < node.second_min ? node.second_min - value : saved;
      const bool first_is_near = (value - node.first_max) + (value - node.second_min) < 0.0;
      const std::size_t near = first_is_near ? index + 1 : node.second;
      const std::size_t far = first_is_near ? node.second : index + 1;
      const double near_gap = first_is_near ? first_gap : second_gap;
      const double far_gap = first_is_near ? second_gap : first_gap;

      // The far child is usually visited after the near one returns: fetch it now.
      __builtin_prefetch(nodes + far);
      gap[axis] = near_gap;
      if (near_gap == saved || gap_bound(gap) <= collector.bound()) visit(near, gap);
      gap[axis] = far_gap;
      if (gap_bound(gap) <= collector.bound()) visit(far, gap);
      gap[axis] = saved;
    }
  };
  double gap[3];
  for (int axis = 0; axis < 3; ++axis) {
    const double below = bounds_[axis] - query[axis];
    const double above = query[axis] - bounds_[3 + axis];
    gap[axis] = below > 0.0 ? below : (above > 0.0 ? above : 0.0);
  }
  if (gap_bound(gap) > collector.bound()) return;
  Walker{nodes_.data(), coordinates_.data(), order_.data(), query, collector}.visit(0, gap);
}

void KdTree::knn(const Eigen::Vector3d& query, std::size_t k, std::vector<Neighbour>& result) const {
  require_finite_query(query, "knn");
  k = std::min(k, size());
  if (k == 0) {
    result.clear();
    return;
  }
  if (k <= SmallKnnCollector::capacity) {
    SmallKnnCollector collector(k);
    search(query.data(), collector);
    collector.write(result);
  } else {
    LargeKnnCollector collector(k, result);
    search(query.data(), collector);
    collector.finish();
  }
}

std::vector<Neighbour> KdTree::knn(const Eigen::Vector3d& query, std::size_t k) const {
  std::vector<Neighbour> result;
  knn(query, k, result);
  return result;
}

void KdTree::radius_search(const Eigen::Vector3d& query, double radius,
                           std::vector<Neighbour>& result) const {
  require_finite_query(query, "radius_search");
  require_valid_radius(radius, "radius_search");
  RadiusCollector collector(radius * radius, result);
  search(query.data(), collector);
  collector.finish();
}

std::vector<Neighbour> KdTree::radius_search(const Eigen::Vector3d& query, double radius) const {
  std::vector<Neighbour> result;
  radius_search(query, radius, result);
  return result;
}

std::vector<Index> KdTree::knn_all(const std::vector<Eigen::Vector3d>& queries, std::size_t k) const {
  // Checked up front: an exception must not leave an OpenMP region.
  for (const Eigen::Vector3d& query : queries) require_finite_query(query, "knn_all");
  k = std::min(k, size());
  std::vector<Index> table(queries.size() * k);
  if (k == 0) return table;
  const std::int64_t count = static_cast<std::int64_t>(queries.size());
#pragma omp parallel
  {
    std::vector<Neighbour> neighbours;
#pragma omp for schedule(dynamic, 256)
    for (std::int64_t q = 0; q < count; ++q) {
      knn(queries[static_cast<std::size_t>(q)], k, neighbours);
      Index* row = table.data() + static_cast<std::size_t>(q) * k;
      for (std::size_t j = 0; j < k; ++j) row[j] = neighbours[j].index;
    }
  }
  return table;
}

void KdTree::radius_all(const std::vector<Eigen::Vector3d>& queries, double radius,
                        std::vector<Index>& offsets, std::vector<Index>& indices) const {
  for (const Eigen::Vector3d& query : queries) require_finite_query(query, "radius_all");
  require_valid_radius(radius, "radius_all");
  // Queries are processed in fixed blocks whose results are concatenated in block order,
  // so the output does not depend on how threads share the blocks.
  constexpr std::size_t block_size = 1024;
  const std::size_t count = queries.size();
  const std::size_t blocks = (count + block_size - 1) / block_size;
  std::vector<std::vector<Index>> block_indices(blocks);
  offsets.assign(count + 1, 0);
#pragma omp parallel
  {
    std::vector<Neighbour> neighbours;
#pragma omp for schedule(dynamic, 1)
    for (std::int64_t b = 0; b < static_cast<std::int64_t>(blocks); ++b) {
      const std::size_t block = static_cast<std::size_t>(b);
      const std::size_t first = block * block_size;
      const std::size_t last = std::min(count, first + block_size);
      std::vector<Index>& found = block_indices[block];
      for (std::size_t q = first; q < last; ++q) {
        radius_search(queries[q], radius, neighbours);
        offsets[q + 1] = static_cast<Index>(neighbours.size());
        for (const Neighbour& neighbour : neighbours) found.push_back(neighbour.index);
      }
    }
  }
  std::size_t total = 0;
  for (std::size_t q = 0; q < count; ++q) {
    total += offsets[q + 1];
    if (total >= static_cast<std::size_t>(invalid_index)) {
      throw InputError("KdTree::radius_all: more than 2^32 - 1 neighbours in total; use a smaller "
                       "radius or fewer queries per call");
    }
    offsets[q + 1] = static_cast<Index>(total);
  }
  indices.resize(total);
#pragma omp parallel for schedule(static)
  for (std::int64_t b = 0; b < static_cast<std::int64_t>(blocks); ++b) {
    const std::size_t block = static_cast<std::size_t>(b);
    std::copy(block_indices[block].begin(), block_indices[block].end(),
              indices.begin() + offsets[block * block_size]);
  }
}

}  // namespace fabcore
