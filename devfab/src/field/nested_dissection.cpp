// Geometric nested dissection (see nested_dissection_internal.h). For the mesh graphs of
// the cross-field it is as sparse as graph partitioning at a fraction of its cost, and
// CHOLMOD keeps it only when it beats AMD.
#include "field/nested_dissection_internal.h"

#include <algorithm>
#include <cstdint>

namespace devfab::internal {
namespace {

class GeometricDissection {
public:
  GeometricDissection(const std::vector<Eigen::Vector3d>& points, const std::vector<Index>& neighbour_offsets,
                      const std::vector<Index>& neighbours)
      : points_(points), offsets_(neighbour_offsets), neighbours_(neighbours),
        side_(points.size(), 0), stamp_(points.size(), 0) {}

  std::vector<int> order() {
    std::vector<Index> ids(points_.size());
    for (Index i = 0; i < ids.size(); ++i) ids[i] = i;
    result_.clear();
    result_.reserve(ids.size());
    dissect(ids);
    return result_;
  }

private:
  static constexpr std::size_t leaf_size = 16;

  void dissect(std::vector<Index>& ids) {
    if (ids.size() <= leaf_size) {
      for (Index i : ids) result_.push_back(static_cast<int>(i));
      return;
    }
    Eigen::Vector3d low = points_[ids[0]], high = low;
    for (Index i : ids) {
      low = low.cwiseMin(points_[i]);
      high = high.cwiseMax(points_[i]);
    }
    int axis = 0;
    (high - low).maxCoeff(&axis);
    const std::size_t half = ids.size() / 2;
    std::nth_element(ids.begin(), ids.begin() + static_cast<std::ptrdiff_t>(half), ids.end(), [&](Index a, Index b) {
      const double pa = points_[a][axis], pb = points_[b][axis];
      return pa < pb || (pa == pb && a < b);
    });
    ++current_;
    for (std::size_t k = 0; k < ids.size(); ++k) {
      stamp_[ids[k]] = current_;
      side_[ids[k]] = k < half ? 0 : 1;
    }
    std::vector<Index> first, second, separator;
    for (std::size_t k = 0; k < half; ++k) {
      const Index i = ids[k];
      bool touches = false;
      for (Index j = offsets_[i]; j < offsets_[i + 1] && !touches; ++j) {
        const Index n = neighbours_[j];
        touches = stamp_[n] == current_ && side_[n] == 1;
      }
      (touches ? separator : first).push_back(i);
    }
    second.assign(ids.begin() + static_cast<std::ptrdiff_t>(half), ids.end());
    std::vector<Index>().swap(ids);
    dissect(first);
    dissect(second);
    for (Index i : separator) result_.push_back(static_cast<int>(i));
  }

  const std::vector<Eigen::Vector3d>& points_;
  const std::vector<Index>& offsets_;
  const std::vector<Index>& neighbours_;
  std::vector<std::uint8_t> side_;
  std::vector<Index> stamp_;
  Index current_ = 0;
  std::vector<int> result_;
};

}  // namespace

std::vector<int> nested_dissection_order(const std::vector<Eigen::Vector3d>& points,
                                         const std::vector<Index>& neighbour_offsets,
                                         const std::vector<Index>& neighbours) {
  return GeometricDissection(points, neighbour_offsets, neighbours).order();
}

}  // namespace devfab::internal
