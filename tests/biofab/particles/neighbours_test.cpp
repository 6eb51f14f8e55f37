// The per-step pair search (particles/neighbours_internal.h) against brute force: the same
// pairs within and between spheroids, the fluid's kernel criterion, far-apart and
// spread-out spheroids, the same table for every thread count, and the pairs taken from a
// list searched with a skin after the particles have moved.
#include "particles/neighbours_internal.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <set>
#include <utility>
#include <vector>

namespace biofab::detail {
namespace {

struct Cloud {
  Vectors positions;
  std::vector<std::uint32_t> spheroid;
  std::vector<double> supports;
};

// `count` random points in each ball of radius 1 at the given centres, with support radii
// between 0.15 and 0.3.
Cloud random_cloud(const std::vector<Eigen::Vector3d>& centres, std::size_t count, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), support(0.15, 0.3);
  Cloud cloud;
  for (std::size_t s = 0; s < centres.size(); ++s) {
    for (std::size_t a = 0; a < count;) {
      const Eigen::Vector3d offset(unit(random), unit(random), unit(random));
      if (offset.squaredNorm() > 1.0) continue;
      cloud.positions.push_back(centres[s] + offset);
      cloud.spheroid.push_back(static_cast<std::uint32_t>(s));
      cloud.supports.push_back(support(random));
      ++a;
    }
  }
  return cloud;
}

using PairSet = std::set<std::pair<Index, Index>>;

PairSet as_set(const NeighbourTable& table) {
  PairSet pairs;
  for (std::size_t i = 0; i + 1 < table.offsets.size(); ++i) {
    for (Index slot = table.offsets[i]; slot < table.offsets[i + 1]; ++slot) {
      const bool inserted = pairs.emplace(static_cast<Index>(i), table.indices[slot]).second;
      EXPECT_TRUE(inserted) << "pair " << i << ", " << table.indices[slot] << " listed twice";
    }
  }
  return pairs;
}

PairSet brute_force(const Cloud& cloud, double same_radius, double cross_radius, SameRule rule) {
  PairSet pairs;
  const std::size_t n = cloud.positions.size();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      if (i == j) continue;
      const double d = (cloud.positions[i] - cloud.positions[j]).norm();
      const bool same = cloud.spheroid[i] == cloud.spheroid[j];
      const double support = rule == SameRule::MeanSupport ? 0.5 * (cloud.supports[i] + cloud.supports[j])
                             : rule == SameRule::OwnSupport ? cloud.supports[i]
                                                            : same_radius + 1.0;
      const bool wanted = same ? same_radius > 0.0 && d <= same_radius && d < support
                               : cross_radius > 0.0 && d <= cross_radius;
      if (wanted) pairs.emplace(static_cast<Index>(i), static_cast<Index>(j));
    }
  }
  return pairs;
}

TEST(PairSearch, FindsThePairsOfBruteForceWithinAndBetweenSpheroids) {
  const Cloud cloud = random_cloud({{-0.9, 0, 0}, {0.9, 0.1, 0}, {0, 1.5, 0.2}}, 400, 3);
  const std::size_t spheroids = 3;
  struct Case {
    double same, cross;
    SameRule rule;
  };
  for (const Case& c : {Case{0.3, 0.3, SameRule::Radius}, Case{0.0, 0.5, SameRule::Radius},
                        Case{0.3, 0.0, SameRule::Radius}, Case{0.3, 0.6, SameRule::MeanSupport},
                        Case{0.3, 0.2, SameRule::MeanSupport}, Case{0.3, 0.0, SameRule::OwnSupport},
                        Case{0.0, 0.0, SameRule::Radius}}) {
    SCOPED_TRACE("same " + std::to_string(c.same) + ", cross " + std::to_string(c.cross) + ", rule " +
                 std::to_string(static_cast<int>(c.rule)));
    const std::vector<double>* supports = c.rule == SameRule::Radius ? nullptr : &cloud.supports;
    const NeighbourTable one = find_pairs(cloud.positions, cloud.spheroid, spheroids, c.same, c.cross, 1, supports, c.rule);
    const PairSet expected = brute_force(cloud, c.same, c.cross, c.rule);
    EXPECT_EQ(as_set(one), expected);
    if (c.same > 0.0 || c.cross > 0.0) {
      EXPECT_FALSE(expected.empty());  // so the comparison can fail
    }
    for (int threads : {2, 3}) {
      const NeighbourTable many =
          find_pairs(cloud.positions, cloud.spheroid, spheroids, c.same, c.cross, threads, supports, c.rule);
      EXPECT_EQ(many.offsets, one.offsets) << threads << " threads";
      EXPECT_EQ(many.indices, one.indices) << threads << " threads";
    }
  }
}

// A spheroid far from the others and one spread over a large box (its grid coarsened to a
// few cells per particle) still give exactly the pairs of brute force.
TEST(PairSearch, FarApartAndSpreadOutSpheroids) {
  Cloud cloud = random_cloud({{0, 0, 0}, {1e6, 0, 0}}, 300, 4);
  // Spread the second spheroid's particles over a box 1000 wide, a few of them in clusters.
  std::mt19937 random(5);
  std::uniform_real_distribution<double> wide(-500.0, 500.0);
  for (std::size_t i = 300; i < 600; ++i) {
    if (i % 3 != 0) cloud.positions[i] = Eigen::Vector3d(1e6 + wide(random), wide(random), wide(random));
  }
  const NeighbourTable table = find_pairs(cloud.positions, cloud.spheroid, 2, 0.3, 0.3, 2);
  EXPECT_EQ(as_set(table), brute_force(cloud, 0.3, 0.3, SameRule::Radius));
}

// A non-finite position (a diverged state, reported by the step's checks) is in no pair.
TEST(PairSearch, NonFinitePositionsArePairedWithNothing) {
  Cloud cloud = random_cloud({{0, 0, 0}, {1.5, 0, 0}}, 200, 6);
  cloud.positions[7] = Eigen::Vector3d(std::nan(""), 0.0, 0.0);
  cloud.positions[250] = Eigen::Vector3d(0.0, std::numeric_limits<double>::infinity(), 0.0);
  const NeighbourTable table = find_pairs(cloud.positions, cloud.spheroid, 2, 0.3, 0.3, 1);
  const PairSet pairs = as_set(table);
  for (const auto& [i, j] : pairs) {
    EXPECT_TRUE(i != 7 && j != 7 && i != 250 && j != 250) << i << ", " << j;
  }
  EXPECT_FALSE(pairs.empty());
}

// A list searched with a skin, after every particle has moved up to half the skin in a
// random direction: the pairs within the ranges taken from it are those of brute force at
// the new positions, in the list's order, for every thread count; the skin widens each range
// by its length.
TEST(PairSearch, PairsWithinTheRangesOfAListWithASkin) {
  const Cloud start = random_cloud({{-0.9, 0, 0}, {0.9, 0.1, 0}, {0, 1.5, 0.2}}, 400, 8);
  const double skin = 0.05;
  std::mt19937 random(9);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> fraction(0.0, 1.0);
  Cloud moved = start;
  for (Eigen::Vector3d& x : moved.positions) {
    const Eigen::Vector3d direction = Eigen::Vector3d(normal(random), normal(random), normal(random)).normalized();
    // Up to half the skin, some exactly that far (less a rounding margin).
    const double length = 0.5 * skin * (fraction(random) < 0.2 ? 1.0 - 1e-12 : fraction(random));
    x += length * direction;
  }
  struct Case {
    double same, cross;
    SameRule rule;
  };
  for (const Case& c : {Case{0.3, 0.3, SameRule::Radius}, Case{0.0, 0.5, SameRule::Radius},
                        Case{0.3, 0.6, SameRule::MeanSupport}, Case{0.3, 0.2, SameRule::MeanSupport},
                        Case{0.3, 0.0, SameRule::OwnSupport}}) {
    SCOPED_TRACE("same " + std::to_string(c.same) + ", cross " + std::to_string(c.cross) + ", rule " +
                 std::to_string(static_cast<int>(c.rule)));
    const std::vector<double>* supports = c.rule == SameRule::Radius ? nullptr : &start.supports;
    const NeighbourTable list =
        find_pairs(start.positions, start.spheroid, 3, c.same, c.cross, 1, supports, c.rule, skin);
    // The skin widens the ranges: the list is brute force with every range longer by it.
    Cloud widened = start;
    for (double& h : widened.supports) h += skin;  // so do the mean and own supports
    const double same = c.same > 0.0 ? c.same + skin : 0.0, cross = c.cross > 0.0 ? c.cross + skin : 0.0;
    const PairSet wide = brute_force(widened, same, cross, c.rule);
    EXPECT_EQ(as_set(list), wide);
    const NeighbourTable taken = within_ranges(list, moved.positions, moved.spheroid, c.same, c.cross, 1, supports, c.rule);
    const PairSet expected = brute_force(moved, c.same, c.cross, c.rule);
    EXPECT_FALSE(expected.empty());
    EXPECT_EQ(as_set(taken), expected);
    EXPECT_LT(expected.size(), wide.size());  // the list holds more, so the filter can fail
    // In the list's order.
    for (std::size_t i = 0; i < moved.positions.size(); ++i) {
      std::size_t slot = list.offsets[i];
      for (Index t = taken.offsets[i]; t < taken.offsets[i + 1]; ++t) {
        while (slot < list.offsets[i + 1] && list.indices[slot] != taken.indices[t]) ++slot;
        ASSERT_LT(slot, list.offsets[i + 1]) << "particle " << i << ": out of the list's order";
      }
    }
    for (int threads : {2, 3}) {
      const NeighbourTable many =
          within_ranges(list, moved.positions, moved.spheroid, c.same, c.cross, threads, supports, c.rule);
      EXPECT_EQ(many.offsets, taken.offsets) << threads << " threads";
      EXPECT_EQ(many.indices, taken.indices) << threads << " threads";
    }
  }
}

}  // namespace
}  // namespace biofab::detail
