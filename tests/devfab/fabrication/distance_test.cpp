// part_distances against distances known in closed form: parts of a unit square lying on
// it, lifted off it, and far from it, with bounds below and above their distances (the
// per-part measure crops the input near each part and must give the exact distance either
// way); the result does not depend on the thread count.
#include "devfab/fabrication.h"

#include <gtest/gtest.h>
#include <omp.h>

namespace {

// The square [x0, x1] x [0, 1] at height z, an n x n grid of cells split into triangles.
devfab::TriangleSoup square(double x0, double x1, double z, int n) {
  devfab::TriangleSoup soup;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      soup.positions.emplace_back(x0 + (x1 - x0) * i / n, static_cast<double>(j) / n, z);
  auto id = [n](int i, int j) { return static_cast<devfab::Index>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      soup.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      soup.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return soup;
}

TEST(DevfabDistance, PartsOnOffAndFarFromTheInputAtEveryBound) {
  const devfab::TriangleSoup input = square(0.0, 1.0, 0.0, 20);
  const double error = 1e-4;
  for (double bound : {0.02, 0.1, 1.0}) {
    // On the left half; the right half lifted by 0.05; a strip over the left half 0.5 above.
    const std::vector<devfab::TriangleSoup> parts = {square(0.0, 0.5, 0.0, 10), square(0.5, 1.0, 0.05, 10),
                                                     square(0.0, 0.25, 0.5, 4)};
    const devfab::PartDistances d = devfab::part_distances(parts, input, bound, error);
    ASSERT_EQ(d.away.size(), 3u);
    EXPECT_NEAR(d.away[0], 0.0, error) << bound;
    EXPECT_NEAR(d.away[1], 0.05, error) << bound;
    EXPECT_NEAR(d.away[2], 0.5, error) << bound;
    // The input's right half is 0.05 from the lifted part; the far part is 0.5 from the input.
    EXPECT_NEAR(d.total.hausdorff, 0.5, error) << bound;
    // The mean lies between the closed-form ends: no point is farther than the Hausdorff distance.
    EXPECT_GT(d.total.mean, 0.0);
    EXPECT_LT(d.total.mean, 0.5);
  }
  // Without the far part the input side decides: its right half is 0.05 from the lifted part.
  const std::vector<devfab::TriangleSoup> near = {square(0.0, 0.5, 0.0, 10), square(0.5, 1.0, 0.05, 10)};
  const devfab::PartDistances d = devfab::part_distances(near, input, 0.02, error);
  EXPECT_NEAR(d.total.hausdorff, 0.05, error);
  // The parts and the input: half the area at 0, half at 0.05 from the strips' side; from the
  // input's side the right half at min(x - 0.5, 0.05), whose mean over the whole is 0.02375.
  // Both are linear on every triangle (the kink at x = 0.55 is a grid line), which the
  // seven-point rule integrates exactly: the mean holds to rounding.
  EXPECT_NEAR(d.total.mean, 0.5 * (0.025 + 0.02375), 1e-12);
}

TEST(DevfabDistance, ResultDoesNotDependOnTheThreadCount) {
  const devfab::TriangleSoup input = square(0.0, 1.0, 0.0, 30);
  const std::vector<devfab::TriangleSoup> parts = {square(0.0, 0.5, 0.01, 7), square(0.5, 1.0, -0.03, 9)};
  const int previous = omp_get_max_threads();
  omp_set_num_threads(1);
  const devfab::PartDistances one = devfab::part_distances(parts, input, 0.02, 1e-4);
  omp_set_num_threads(2);
  const devfab::PartDistances two = devfab::part_distances(parts, input, 0.02, 1e-4);
  omp_set_num_threads(previous);
  EXPECT_EQ(one.total.hausdorff, two.total.hausdorff);
  EXPECT_EQ(one.total.mean, two.total.mean);
  EXPECT_EQ(one.away, two.away);
}

}  // namespace
