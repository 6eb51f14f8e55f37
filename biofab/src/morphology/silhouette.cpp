// The silhouette of the material a doublet's particles sample (see morphology_internal.h).
#include "morphology/morphology_internal.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace biofab::detail {

namespace {

// The body is where the kernel sum reaches one half: at a plane boundary of a uniform
// sampling the sum falls from 1 inside to 0 outside and crosses 1/2 on the boundary itself,
// about half a spacing beyond the outermost particle centres, where the material ends.
constexpr double threshold = 0.5;
// The grid is coarsened beyond this many samples (16 MiB), which only doublets of some 10^5
// particles, or a run whose particles have flown far apart, reach.
constexpr std::int64_t largest_grid = std::int64_t(1) << 22;

// The Catmull-Rom cubic through samples f0..f3 at u in [0, 1] between f1 and f2: between
// samples a quarter of the kernel's reach apart it follows the smooth kernel sum to third
// order, where a straight line follows it to first.
double cubic(double f0, double f1, double f2, double f3, double u) {
  return f1 + 0.5 * u * (f2 - f0 + u * (2.0 * f0 - 5.0 * f1 + 4.0 * f2 - f3 + u * (3.0 * (f1 - f2) + f3 - f0)));
}

// Where in [0, 1] the cubic through f0..f3 crosses the threshold, f1 and f2 lying on either
// side of it (bisection: the bracket holds whatever the cubic does between the samples).
double crossing(double f0, double f1, double f2, double f3) {
  const bool rising = f1 < threshold;
  double low = 0.0, high = 1.0;
  for (int iteration = 0; iteration < 24; ++iteration) {
    const double middle = 0.5 * (low + high);
    if ((cubic(f0, f1, f2, f3, middle) < threshold) == rising) low = middle;
    else high = middle;
  }
  return 0.5 * (low + high);
}

// The maximum of a smooth function from its largest sample and the two beside it (the
// vertex of the parabola through them).
double refined_peak(double before, double peak, double after) {
  const double curvature = before - 2.0 * peak + after;
  if (!(curvature < 0.0)) return peak;
  const double slope = after - before;
  return peak - slope * slope / (8.0 * curvature);
}

// Sample `index` of `values`, the end samples continued beyond the ends.
template <typename Value>
double sample(const Value* values, std::int64_t count, std::int64_t index) {
  return static_cast<double>(values[std::clamp<std::int64_t>(index, 0, count - 1)]);
}

// floor and ceil of moderate values as integers without a library call (the grid loops
// round a few times per particle, row and plane).
std::int64_t floor_index(double value) {
  const auto truncated = static_cast<std::int64_t>(value);
  return static_cast<double>(truncated) > value ? truncated - 1 : truncated;
}
std::int64_t ceil_index(double value) {
  const auto truncated = static_cast<std::int64_t>(value);
  return static_cast<double>(truncated) < value ? truncated + 1 : truncated;
}

// Grid lines at integer multiples of the step cover [low - reach, high + reach].
struct Lines {
  std::int64_t first = 0, count = 0;
};
// How many lines that takes, in floating point (a diverging run's particles can lie further
// apart than an integer count of steps can hold).
double lines_needed(double low, double high, double reach, double step) {
  return std::ceil((high + reach) / step) - std::floor((low - reach) / step) + 1.0;
}
Lines lines_over(double low, double high, double reach, double step) {
  Lines lines;
  lines.first = static_cast<std::int64_t>(std::floor((low - reach) / step));
  lines.count = static_cast<std::int64_t>(std::ceil((high + reach) / step)) - lines.first + 1;
  return lines;
}

// The grid: lines at integer multiples of the step in each frame direction (along the axis,
// across it, in depth), the samples stored plane by plane along the axis.
struct Grid {
  Lines lines[3];
  double step = 0.0;
  std::size_t index(std::int64_t i, std::int64_t k, std::int64_t l) const {
    return static_cast<std::size_t>((i * lines[1].count + k) * lines[2].count + l);
  }
};

// Whether a particle of the other spheroid lies within each particle's kernel (closer than
// two spacings of the larger along every frame direction): a sweep along the axis over the
// particles sorted by their position on it.
std::vector<bool> reached_by_other_spheroid(const std::vector<FramePoint>& points) {
  const std::size_t count = points.size();
  std::vector<std::size_t> order(count);
  for (std::size_t j = 0; j < count; ++j) order[j] = j;
  std::sort(order.begin(), order.end(), [&points](std::size_t a, std::size_t b) {
    return points[a].along != points[b].along ? points[a].along < points[b].along : a < b;
  });
  double largest = 0.0;
  for (const FramePoint& p : points) largest = std::max(largest, p.spacing);
  std::vector<bool> reached(count, false);
  for (std::size_t m = 0; m < count; ++m) {
    const FramePoint& p = points[order[m]];
    for (std::size_t n = m + 1; n < count; ++n) {
      const FramePoint& q = points[order[n]];
      if (q.along - p.along >= 2.0 * largest) break;
      if (q.first == p.first) continue;
      const double reach = 2.0 * std::max(p.spacing, q.spacing);
      if (q.along - p.along < reach && std::abs(q.across - p.across) < reach && std::abs(q.depth - p.depth) < reach)
        reached[order[m]] = reached[order[n]] = true;
    }
  }
  return reached;
}

// Adds weight_j W_j(x - x_j) at every grid point, W_j the tensor product of the three 1D
// B-splines N(u / s_j) / s_j of particle j's spacing: each particle's footprint is the
// outer product of three short rows of 1D weights (eight samples each at the smallest
// spacing). Large grids are shared among threads by planes along the axis, each written by
// one thread adding the particles in their order, so that the sums do not depend on the
// thread count.
void splat(const Grid& grid, const std::vector<FramePoint>& points, const std::vector<double>& weight,
           std::vector<float>& field) {
  struct Footprint {
    std::int64_t first[3] = {0, 0, 0}, count[3] = {0, 0, 0};
    std::size_t offset[3] = {0, 0, 0};  // of its 1D weights in `weights`
  };
  const std::size_t count = points.size();
  std::vector<std::size_t> active;
  std::vector<Footprint> footprints(count);
  std::vector<float> weights;
  weights.reserve(count * 27);
  for (std::size_t j = 0; j < count; ++j) {
    if (weight[j] == 0.0) continue;
    active.push_back(j);
    const FramePoint& p = points[j];
    const double coordinates[3] = {p.along, p.across, p.depth};
    const double inverse_spacing = 1.0 / p.spacing;
    Footprint& f = footprints[j];
    for (int axis = 0; axis < 3; ++axis) {
      const Lines& lines = grid.lines[axis];
      const double x = coordinates[axis] / grid.step, reach = 2.0 * p.spacing / grid.step;
      const std::int64_t begin = std::max<std::int64_t>(ceil_index(x - reach), lines.first);
      const std::int64_t end = std::min<std::int64_t>(floor_index(x + reach), lines.first + lines.count - 1);
      f.first[axis] = begin - lines.first;
      f.count[axis] = std::max<std::int64_t>(0, end - begin + 1);
      f.offset[axis] = weights.size();
      // The product of the three 1D weights carries the particle's weight once.
      const double scale = (axis == 0 ? weight[j] : 1.0) * inverse_spacing;
      const double ratio = grid.step * inverse_spacing;
      for (std::int64_t n = begin; n <= end; ++n)
        weights.push_back(static_cast<float>(scale * bspline((static_cast<double>(n) - x) * ratio)));
    }
  }
  // One particle's footprint in plane i (index along the axis within the grid).
  auto add = [&](std::size_t j, std::int64_t i) {
    const Footprint& f = footprints[j];
    const float wa = weights[f.offset[0] + static_cast<std::size_t>(i - f.first[0])];
    const float* wt = weights.data() + f.offset[1];
    const float* wv = weights.data() + f.offset[2];
    float* plane = field.data();
    const std::int64_t depth_count = f.count[2];
    if (depth_count == 8) {
      // The footprint of a particle of the smallest spacing, eight lines in depth, from a
      // local copy of its depth weights (which the field cannot alias: the loop vectorises).
      float depth_weights[8];
      std::copy(wv, wv + 8, depth_weights);
      for (std::int64_t k = 0; k < f.count[1]; ++k) {
        const float wat = wa * wt[k];
        float* line = plane + grid.index(i, f.first[1] + k, f.first[2]);
#pragma omp simd
        for (int l = 0; l < 8; ++l) line[l] += wat * depth_weights[l];
      }
      return;
    }
    for (std::int64_t k = 0; k < f.count[1]; ++k) {
      const float wat = wa * wt[k];
      float* line = plane + grid.index(i, f.first[1] + k, f.first[2]);
#pragma omp simd
      for (std::int64_t l = 0; l < depth_count; ++l) line[l] += wat * wv[l];
    }
  };
  const std::int64_t planes = grid.lines[0].count;
  if (static_cast<double>(active.size()) * static_cast<double>(planes) < 5.0e4) {
    for (std::size_t j : active)
      for (std::int64_t i = footprints[j].first[0]; i < footprints[j].first[0] + footprints[j].count[0]; ++i) add(j, i);
    return;
  }
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < planes; ++i)
    for (std::size_t j : active)
      if (i >= footprints[j].first[0] && i < footprints[j].first[0] + footprints[j].count[0]) add(j, i);
}

// The field at a point by trilinear interpolation between the grid samples.
double interpolate(const Grid& grid, const std::vector<float>& field, const FramePoint& p) {
  const double coordinates[3] = {p.along, p.across, p.depth};
  std::int64_t cell[3];
  double fraction[3];
  for (int axis = 0; axis < 3; ++axis) {
    const double position = coordinates[axis] / grid.step - static_cast<double>(grid.lines[axis].first);
    cell[axis] = std::clamp<std::int64_t>(floor_index(position), 0, grid.lines[axis].count - 2);
    fraction[axis] = std::clamp(position - static_cast<double>(cell[axis]), 0.0, 1.0);
  }
  double value = 0.0;
  for (int corner = 0; corner < 8; ++corner) {
    const int x = corner >> 2 & 1, y = corner >> 1 & 1, z = corner & 1;
    const double w = (x ? fraction[0] : 1.0 - fraction[0]) * (y ? fraction[1] : 1.0 - fraction[1]) *
                     (z ? fraction[2] : 1.0 - fraction[2]);
    value += w * field[grid.index(cell[0] + x, cell[1] + y, cell[2] + z)];
  }
  return value;
}

}  // namespace

Silhouette project_silhouette(const std::vector<FramePoint>& points) {
  const std::size_t count = points.size();
  double spacing = std::numeric_limits<double>::infinity(), reach = 0.0;
  double low[3], high[3];
  for (int axis = 0; axis < 3; ++axis) {
    low[axis] = std::numeric_limits<double>::infinity();
    high[axis] = -low[axis];
  }
  for (const FramePoint& p : points) {
    spacing = std::min(spacing, p.spacing);
    reach = std::max(reach, 2.0 * p.spacing);
    const double coordinates[3] = {p.along, p.across, p.depth};
    for (int axis = 0; axis < 3; ++axis) {
      low[axis] = std::min(low[axis], coordinates[axis]);
      high[axis] = std::max(high[axis], coordinates[axis]);
    }
  }

  // Samples half the smallest spacing apart, a quarter of the kernel's reach: halving the
  // step again moves the outline by about a hundredth of a spacing.
  double step = 0.5 * spacing;
  auto samples = [&](double trial) {
    double product = 1.0;
    for (int axis = 0; axis < 3; ++axis) product *= lines_needed(low[axis], high[axis], reach, trial);
    return product;
  };
  for (double needed = samples(step); needed > static_cast<double>(largest_grid); needed = samples(step))
    step *= std::max(1.01, std::cbrt(needed / static_cast<double>(largest_grid)));
  Grid grid;
  grid.step = step;
  for (int axis = 0; axis < 3; ++axis) grid.lines[axis] = lines_over(low[axis], high[axis], reach, step);
  const Lines& along = grid.lines[0];
  const Lines& across = grid.lines[1];
  const Lines& depth = grid.lines[2];
  const std::int64_t plane_size = across.count * depth.count;
  // Single precision: a sum of a few hundred terms near 1 keeps seven digits, and halves the
  // memory the splat writes.
  std::vector<float> field(static_cast<std::size_t>(along.count * plane_size), 0.0f);

  std::vector<double> weight(count);
  for (std::size_t j = 0; j < count; ++j) weight[j] = points[j].volume;
  splat(grid, points, weight, field);
  // Where the particles of two spheroids overlap (clouds that pass through each other) the
  // kernel sum counts the material twice and the outline would bulge: the body is the
  // material's extent, not its density. A particle within the kernel of the other
  // spheroid's particles whose kernel sum exceeds 1, the value of a uniform sampling, is
  // weighted down by that sum (its excess taken back out of the grid). Within one spheroid
  // the sampling's own clusters are left as they are.
  const std::vector<bool> overlapping = reached_by_other_spheroid(points);
  std::vector<double> excess(count, 0.0);
  bool any = false;
  for (std::size_t j = 0; j < count; ++j) {
    if (!overlapping[j]) continue;
    const double sum = interpolate(grid, field, points[j]);
    if (sum > 1.0) {
      excess[j] = -weight[j] * (1.0 - 1.0 / sum);
      any = true;
    }
  }
  if (any) splat(grid, points, excess, field);
  const bool parallel = static_cast<double>(field.size()) > 5.0e4;

  // The image: the largest kernel sum along each line of sight, and the largest of each
  // column (for the ends of the silhouette along the axis).
  std::vector<double> image(static_cast<std::size_t>(along.count * across.count));
  std::vector<double> column_peak(static_cast<std::size_t>(along.count));
#pragma omp parallel for schedule(static) if (parallel)
  for (std::int64_t i = 0; i < along.count; ++i) {
    double* row = image.data() + i * across.count;
    for (std::int64_t k = 0; k < across.count; ++k) {
      const float* line = field.data() + i * plane_size + k * depth.count;
      const std::int64_t l = std::max_element(line, line + depth.count) - line;
      row[k] = refined_peak(sample(line, depth.count, l - 1), sample(line, depth.count, l),
                            sample(line, depth.count, l + 1));
    }
    const std::int64_t k = std::max_element(row, row + across.count) - row;
    column_peak[static_cast<std::size_t>(i)] =
        refined_peak(sample(row, across.count, k - 1), row[k], sample(row, across.count, k + 1));
  }

  Silhouette silhouette;
  silhouette.start = static_cast<double>(along.first) * step;
  silhouette.step = step;
  silhouette.top.assign(static_cast<std::size_t>(along.count), -std::numeric_limits<double>::infinity());
  silhouette.bottom.assign(static_cast<std::size_t>(along.count), std::numeric_limits<double>::infinity());
  // The outermost crossings of each column, between the outermost sample inside and the
  // one beyond it.
  for (std::int64_t i = 0; i < along.count; ++i) {
    const double* row = image.data() + i * across.count;
    std::int64_t first = -1, last = -1;
    for (std::int64_t k = 0; k < across.count; ++k)
      if (row[k] >= threshold) {
        if (first < 0) first = k;
        last = k;
      }
    if (first < 0) continue;
    auto at = [&](std::int64_t k) { return sample(row, across.count, k); };
    const double top = last + 1 < across.count
                           ? static_cast<double>(last) + crossing(at(last - 1), at(last), at(last + 1), at(last + 2))
                           : static_cast<double>(last);
    const double bottom =
        first > 0 ? static_cast<double>(first - 1) + crossing(at(first - 2), at(first - 1), at(first), at(first + 1))
                  : static_cast<double>(first);
    silhouette.top[static_cast<std::size_t>(i)] = (static_cast<double>(across.first) + top) * step;
    silhouette.bottom[static_cast<std::size_t>(i)] = (static_cast<double>(across.first) + bottom) * step;
  }
  silhouette.row_start = static_cast<double>(across.first) * step;
  silhouette.row_front.assign(static_cast<std::size_t>(across.count), std::numeric_limits<double>::infinity());
  silhouette.row_back.assign(static_cast<std::size_t>(across.count), -std::numeric_limits<double>::infinity());
  std::vector<double> row(static_cast<std::size_t>(along.count));
  for (std::int64_t k = 0; k < across.count; ++k) {
    std::int64_t first = -1, last = -1;
    for (std::int64_t i = 0; i < along.count; ++i) {
      row[static_cast<std::size_t>(i)] = image[static_cast<std::size_t>(i * across.count + k)];
      if (row[static_cast<std::size_t>(i)] >= threshold) {
        if (first < 0) first = i;
        last = i;
      }
    }
    if (first <= 0 || last + 1 >= along.count) continue;
    auto at = [&](std::int64_t i) { return sample(row.data(), along.count, i); };
    const double front =
        static_cast<double>(first - 1) + crossing(at(first - 2), at(first - 1), at(first), at(first + 1));
    const double back = static_cast<double>(last) + crossing(at(last - 1), at(last), at(last + 1), at(last + 2));
    silhouette.row_front[static_cast<std::size_t>(k)] = (static_cast<double>(along.first) + front) * step;
    silhouette.row_back[static_cast<std::size_t>(k)] = (static_cast<double>(along.first) + back) * step;
  }
  // The ends along the axis, where the largest kernel sum of a column crosses the threshold.
  const double* peak = column_peak.data();
  std::int64_t first = -1, last = -1;
  for (std::int64_t i = 0; i < along.count; ++i)
    if (peak[i] >= threshold) {
      if (first < 0) first = i;
      last = i;
    }
  if (first >= 0) {
    auto at = [&](std::int64_t i) { return sample(peak, along.count, i); };
    const double front =
        first > 0 ? static_cast<double>(first - 1) + crossing(at(first - 2), at(first - 1), at(first), at(first + 1))
                  : static_cast<double>(first);
    const double back = last + 1 < along.count
                            ? static_cast<double>(last) + crossing(at(last - 1), at(last), at(last + 1), at(last + 2))
                            : static_cast<double>(last);
    silhouette.front = (static_cast<double>(along.first) + front) * step;
    silhouette.back = (static_cast<double>(along.first) + back) * step;
  }
  return silhouette;
}

}  // namespace biofab::detail
