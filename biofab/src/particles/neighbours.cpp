// Per-step neighbour pairs over the current positions on a uniform cell grid per spheroid
// (cells half a search radius wide, filled by a counting sort; Green 2008 and Ihmsen et al. 2011
// for the grid searches of SPH). A particle visits another spheroid's grid only when it lies
// within the search radius of that spheroid's bounding box, so the pairs between spheroids
// cost in proportion to the particles near their contact, not to all particles.
#include "particles/neighbours_internal.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>

namespace biofab::detail {

namespace {

// Cells half a search radius wide: a search visits 5 x 5 x 5 cells, 15.6 r^3 of space
// around a ball of 4.2 r^3, where cells one radius wide make it 3 x 3 x 3 cells and 27 r^3.
constexpr double cell_fraction = 0.5;

// The particles of one spheroid sorted into the cells of its bounding box.
class CellGrid {
public:
  CellGrid(const Vectors& positions, const std::vector<Index>& members, double cell) {
    // Non-finite positions (a diverged state, about to be reported) are in no cell.
    std::vector<Index> finite;
    finite.reserve(members.size());
    for (Index i : members) {
      if (positions[i].allFinite()) finite.push_back(i);
    }
    if (finite.empty()) return;
    low_ = high_ = positions[finite.front()];
    for (Index i : finite) {
      low_ = low_.cwiseMin(positions[i]);
      high_ = high_.cwiseMax(positions[i]);
    }
    // Cells of the given width, coarser where a spread-out spheroid would need more cells than
    // a few per particle (each visit then checks more particles, but stays correct).
    const double budget = 4.0 * static_cast<double>(finite.size()) + 64.0;
    cell_ = cell > 0.0 ? cell : 1.0;
    for (int attempt = 0; attempt < 64; ++attempt) {
      double total = 1.0;
      for (int k = 0; k < 3; ++k) total *= std::floor((high_(k) - low_(k)) / cell_) + 1.0;
      if (total <= budget) break;
      cell_ *= std::cbrt(total / budget) * (1.0 + 1e-9);
    }
    for (int k = 0; k < 3; ++k) size_[k] = static_cast<std::int64_t>(std::floor((high_(k) - low_(k)) / cell_)) + 1;
    const std::size_t cells = static_cast<std::size_t>(size_[0] * size_[1] * size_[2]);
    start_.assign(cells + 1, 0);
    std::vector<std::size_t> cell_of(finite.size());
    for (std::size_t a = 0; a < finite.size(); ++a) {
      cell_of[a] = cell_index(positions[finite[a]]);
      ++start_[cell_of[a] + 1];
    }
    for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
    // A stable counting sort: within a cell the particles keep ascending index.
    std::vector<Index> fill(start_.begin(), start_.end() - 1);
    sorted_.resize(finite.size());
    for (std::size_t a = 0; a < finite.size(); ++a) sorted_[fill[cell_of[a]]++] = finite[a];
  }

  // Appends to `out` every particle j of the grid within `radius` of x (squared distance at
  // most radius^2) for which keep(j, squared distance) holds, except `self`.
  template <class Keep>
  void gather(const Vectors& positions, const Eigen::Vector3d& x, double radius, Index self, const Keep& keep,
              std::vector<Index>& out) const {
    if (sorted_.empty() || !x.allFinite()) return;
    // Beyond the bounding box by more than the radius: nothing to find.
    const Eigen::Vector3d below = (low_ - x).cwiseMax(0.0), above = (x - high_).cwiseMax(0.0);
    if ((below + above).squaredNorm() > radius * radius) return;
    std::array<std::int64_t, 3> first{}, last{};
    for (int k = 0; k < 3; ++k) {
      first[k] = std::max<std::int64_t>(0, coordinate(x(k) - radius, k));
      last[k] = std::min<std::int64_t>(size_[k] - 1, coordinate(x(k) + radius, k));
    }
    const double r2 = radius * radius;
    for (std::int64_t cz = first[2]; cz <= last[2]; ++cz) {
      for (std::int64_t cy = first[1]; cy <= last[1]; ++cy) {
        const std::size_t row = static_cast<std::size_t>((cz * size_[1] + cy) * size_[0]);
        // The cells of a row are contiguous in the sorted order.
        const std::size_t begin = start_[row + static_cast<std::size_t>(first[0])];
        const std::size_t end = start_[row + static_cast<std::size_t>(last[0]) + 1];
        // Written unconditionally and kept by advancing the end: no branch to mispredict
        // on the about half of the candidates that lie outside.
        std::size_t size = out.size();
        out.resize(size + (end - begin));
        for (std::size_t s = begin; s < end; ++s) {
          const Index j = sorted_[s];
          const double d2 = (positions[j] - x).squaredNorm();
          out[size] = j;
          size += static_cast<std::size_t>((j != self) & (d2 <= r2) & keep(j, d2));
        }
        out.resize(size);
      }
    }
  }

private:
  std::int64_t coordinate(double value, int axis) const {
    const double c = std::floor((value - low_(axis)) / cell_);
    // Outside the box (clamped by the caller): kept within the integer range.
    if (!(c >= 0.0)) return -1;
    return c < static_cast<double>(size_[axis]) ? static_cast<std::int64_t>(c) : size_[axis];
  }
  std::size_t cell_index(const Eigen::Vector3d& x) const {
    std::array<std::int64_t, 3> c{};
    for (int k = 0; k < 3; ++k) c[k] = std::clamp<std::int64_t>(coordinate(x(k), k), 0, size_[k] - 1);
    return static_cast<std::size_t>((c[2] * size_[1] + c[1]) * size_[0] + c[0]);
  }

  Eigen::Vector3d low_ = Eigen::Vector3d::Zero(), high_ = Eigen::Vector3d::Zero();
  double cell_ = 1.0;
  std::array<std::int64_t, 3> size_{1, 1, 1};
  std::vector<std::size_t> start_;  // cell c holds sorted_[start_[c] .. start_[c + 1])
  std::vector<Index> sorted_;
};

// The ranges of a search (find_pairs' arguments), each widened by the skin: the radius
// within which particle i pairs with its own spheroid and the rule each such j must pass,
// and the radius between spheroids. find_pairs gathers by them, within_ranges filters by them.
class SearchRanges {
public:
  SearchRanges(double same_radius, double cross_radius, const std::vector<double>* supports, SameRule rule,
               double skin)
      : same_(same_radius),
        cross_(cross_radius),
        skin_(std::max(skin, 0.0)),
        supports_(rule == SameRule::Radius ? nullptr : supports),
        rule_(supports_ != nullptr ? rule : SameRule::Radius) {
    if (supports_ != nullptr) {
      for (double h : *supports_) largest_support_ = std::max(largest_support_, h);
    }
  }
  bool same() const { return same_ > 0.0; }
  bool cross() const { return cross_ > 0.0; }
  double cross_reach() const { return cross_ + skin_; }
  // The radius particle i searches its own spheroid within.
  double same_reach(std::size_t i) const {
    switch (rule_) {
      case SameRule::MeanSupport: return std::min(same_, 0.5 * ((*supports_)[i] + largest_support_)) + skin_;
      case SameRule::OwnSupport: return std::min(same_, (*supports_)[i]) + skin_;
      case SameRule::Radius: break;
    }
    return same_ + skin_;
  }
  // Calls body(keep) with keep(i, j, d2), whether j of i's own spheroid at squared distance
  // d2 within same_reach(i) pairs with it, specialised to the rule, so that the loops over
  // candidates carry no branch on it.
  template <class Body>
  void with_same_rule(const Body& body) const {
    switch (rule_) {
      case SameRule::MeanSupport:
        body([this](std::size_t i, Index j, double d2) {
          const double mean = 0.5 * ((*supports_)[i] + (*supports_)[j]) + skin_;
          return d2 < mean * mean;
        });
        return;
      case SameRule::OwnSupport:
        body([this](std::size_t i, Index, double d2) {
          const double h = same_reach(i);
          return d2 < h * h;
        });
        return;
      case SameRule::Radius: break;
    }
    body([](std::size_t, Index, double) { return true; });
  }
  bool per_particle() const { return supports_ != nullptr; }
  // The supports where the rule is MeanSupport (else null); whether it is OwnSupport.
  const double* mean_supports() const { return rule_ == SameRule::MeanSupport ? supports_->data() : nullptr; }
  bool own_support() const { return rule_ == SameRule::OwnSupport; }

private:
  double same_, cross_, skin_;
  const std::vector<double>* supports_;
  SameRule rule_;
  double largest_support_ = 0.0;
};

}  // namespace

NeighbourTable find_pairs(const Vectors& positions, const std::vector<std::uint32_t>& spheroid,
                          std::size_t spheroids, double same_radius, double cross_radius, int threads,
                          const std::vector<double>* supports, SameRule rule, double skin) {
  const std::size_t n = positions.size();
  NeighbourTable table;
  table.offsets.assign(n + 1, 0);
  if (n == 0 || (same_radius <= 0.0 && cross_radius <= 0.0)) return table;
  std::vector<std::vector<Index>> members(spheroids);
  for (std::size_t i = 0; i < n; ++i) members[spheroid[i]].push_back(static_cast<Index>(i));
  const SearchRanges ranges(same_radius, cross_radius, supports, rule, skin);
  // Cells as wide as the searches: the cross radius, or the mean support where each particle
  // searches its own spheroid within its own (a few particles of a larger support visit
  // more cells).
  double same_cell = same_radius;
  if (ranges.per_particle()) {
    same_cell = 0.0;
    for (std::size_t i = 0; i < n; ++i) same_cell += (*supports)[i] / static_cast<double>(n);
  }
  const double cell = cell_fraction * (std::max(same_cell, cross_radius) + std::max(skin, 0.0));
  std::vector<CellGrid> grids;
  grids.reserve(spheroids);
  for (std::size_t s = 0; s < spheroids; ++s) grids.emplace_back(positions, members[s], cell);

  // Contiguous blocks of particles, one per thread, each into its own buffer; joined in
  // block order, so the table does not depend on the thread count.
  const int blocks = std::max(1, threads);
  std::vector<std::vector<Index>> found(static_cast<std::size_t>(blocks));
  ranges.with_same_rule([&](const auto& keep_same) {
#pragma omp parallel for schedule(static, 1) num_threads(blocks)
    for (int b = 0; b < blocks; ++b) {
      const std::size_t begin = n * static_cast<std::size_t>(b) / static_cast<std::size_t>(blocks);
      const std::size_t end = n * static_cast<std::size_t>(b + 1) / static_cast<std::size_t>(blocks);
      std::vector<Index>& out = found[static_cast<std::size_t>(b)];
      for (std::size_t i = begin; i < end; ++i) {
        const std::size_t before = out.size();
        const std::uint32_t own = spheroid[i];
        const auto self = static_cast<Index>(i);
        if (ranges.same()) {
          grids[own].gather(positions, positions[i], ranges.same_reach(i), self,
                            [&](Index j, double d2) { return keep_same(i, j, d2); }, out);
        }
        if (ranges.cross()) {
          for (std::size_t s = 0; s < spheroids; ++s) {
            if (s != own) {
              grids[s].gather(positions, positions[i], ranges.cross_reach(), self, [](Index, double) { return true; },
                              out);
            }
          }
        }
        table.offsets[i + 1] = static_cast<Index>(out.size() - before);
      }
    }
  });
  for (std::size_t i = 0; i < n; ++i) table.offsets[i + 1] += table.offsets[i];
  table.indices.resize(table.offsets[n]);
  for (int b = 0; b < blocks; ++b) {
    const std::size_t begin = n * static_cast<std::size_t>(b) / static_cast<std::size_t>(blocks);
    const std::vector<Index>& out = found[static_cast<std::size_t>(b)];
    std::copy(out.begin(), out.end(), table.indices.begin() + table.offsets[begin]);
  }
  return table;
}

NeighbourTable within_ranges(const NeighbourTable& list, const Vectors& positions,
                             const std::vector<std::uint32_t>& spheroid, double same_radius, double cross_radius,
                             int threads, const std::vector<double>* supports, SameRule rule) {
  const std::size_t n = positions.size();
  NeighbourTable table;
  table.offsets.assign(n + 1, 0);
  if (n == 0 || list.offsets.size() != n + 1) return table;
  const SearchRanges ranges(same_radius, cross_radius, supports, rule, 0.0);
  // Each particle's kept pairs compacted at the front of its own segment, without a branch,
  // then the segments joined. Not zeroed: every slot read is written first.
  const std::unique_ptr<Index[]> kept(new Index[std::max<std::size_t>(1, list.indices.size())]);
  const auto count = static_cast<std::int64_t>(n);
  const double cross2 = ranges.cross() ? ranges.cross_reach() * ranges.cross_reach() : -1.0;
  // The rule's test inline (through SearchRanges' dispatch the loop ran a fifth slower).
  const double* h = ranges.mean_supports();
#pragma omp parallel for schedule(static) num_threads(std::max(1, threads))
  for (std::int64_t p = 0; p < count; ++p) {
    const auto i = static_cast<std::size_t>(p);
    const std::uint32_t own = spheroid[i];
    const Eigen::Vector3d& x = positions[i];
    // The tests of find_pairs' gathers: within the reach, and (mean support) closer than
    // (h_i + h_j) / 2, or (own support, whose reach is h_i) closer than the reach.
    const double reach = ranges.same() ? ranges.same_reach(i) : 0.0;
    const double reach2 = ranges.same() ? reach * reach : -1.0;
    const bool strict = ranges.own_support();
    Index size = list.offsets[i];
    for (Index slot = list.offsets[i]; slot < list.offsets[i + 1]; ++slot) {
      const Index j = list.indices[slot];
      const double d2 = (positions[j] - x).squaredNorm();
      bool keep;
      if (spheroid[j] != own) {
        keep = d2 <= cross2;
      } else if (h != nullptr) {
        const double mean = 0.5 * (h[i] + h[j]);
        keep = (d2 <= reach2) & (d2 < mean * mean);
      } else {
        keep = strict ? d2 < reach2 : d2 <= reach2;
      }
      kept[size] = j;
      size += static_cast<Index>(keep);
    }
    table.offsets[i + 1] = size - list.offsets[i];
  }
  for (std::size_t i = 0; i < n; ++i) table.offsets[i + 1] += table.offsets[i];
  table.indices.resize(table.offsets[n]);
#pragma omp parallel for schedule(static) num_threads(std::max(1, threads))
  for (std::int64_t p = 0; p < count; ++p) {
    const auto i = static_cast<std::size_t>(p);
    std::copy(kept.get() + list.offsets[i], kept.get() + list.offsets[i] + table.count(i),
              table.indices.begin() + table.offsets[i]);
  }
  return table;
}

}  // namespace biofab::detail
