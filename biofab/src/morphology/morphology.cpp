// Doublet morphology on the microscope projection (see morphology.h and biofab/README.md).
#include "biofab/morphology.h"

#include "fabcore/error.h"
#include "fabcore/kd_tree.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace biofab {

namespace {

Eigen::Vector3d mean_of(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& point : points) sum += point;
  return sum / static_cast<double>(points.size());
}

// Direction of largest spread, for a doublet whose two centres coincide (complete fusion
// of intermixed particles); the sign is fixed so the result does not flip between calls.
Eigen::Vector3d principal_direction(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& centre) {
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& point : points) covariance += (point - centre) * (point - centre).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  Eigen::Vector3d direction = solver.eigenvectors().col(2);
  int largest = 0;
  direction.cwiseAbs().maxCoeff(&largest);
  if (direction[largest] < 0.0) direction = -direction;
  return direction;
}

}  // namespace

DoubletMorphology measure_doublet(const std::vector<Eigen::Vector3d>& first,
                                  const std::vector<Eigen::Vector3d>& second, double initial_radius,
                                  const MorphologyOptions& options) {
  if (first.empty() || second.empty())
    throw fabcore::InputError("measure_doublet: each spheroid of the doublet needs at least one particle");
  if (!(initial_radius > 0.0))
    throw fabcore::InputError("measure_doublet: the initial spheroid radius " + std::to_string(initial_radius) +
                              " must be positive");
  if (!(options.tolerance >= 0.0) || !(options.padding >= 0.0))
    throw fabcore::InputError("measure_doublet: the tolerance and the padding must be non-negative");

  std::vector<Eigen::Vector3d> points(first);
  points.insert(points.end(), second.begin(), second.end());
  const Eigen::Vector3d centre_first = mean_of(first);
  const Eigen::Vector3d centre_second = mean_of(second);

  Eigen::Vector3d low = points.front(), high = points.front();
  for (const Eigen::Vector3d& point : points) {
    low = low.cwiseMin(point);
    high = high.cwiseMax(point);
  }
  const double extent = (high - low).norm();
  const Eigen::Vector3d separation = centre_second - centre_first;
  const Eigen::Vector3d middle = 0.5 * (centre_first + centre_second);
  const Eigen::Vector3d axis = separation.norm() > 1e-9 * std::max(extent, 1e-300)
                                   ? Eigen::Vector3d(separation.normalized())
                                   : principal_direction(points, middle);

  // The image plane is spanned by the axis and `across`; the viewing direction is the
  // part of options.view perpendicular to the axis.
  Eigen::Vector3d view = options.view - options.view.dot(axis) * axis;
  if (view.norm() < 1e-6) view = Eigen::Vector3d::UnitY() - axis.y() * axis;
  if (view.norm() < 1e-6) view = Eigen::Vector3d::UnitX() - axis.x() * axis;
  view.normalize();
  const Eigen::Vector3d across = view.cross(axis).normalized();

  struct Projected {
    double along, across;
  };
  std::vector<Projected> projected;
  projected.reserve(points.size());
  double along_min = std::numeric_limits<double>::infinity(), along_max = -along_min;
  double across_min = along_min, across_max = -along_min;
  for (const Eigen::Vector3d& point : points) {
    const Projected p{(point - middle).dot(axis), (point - middle).dot(across)};
    projected.push_back(p);
    along_min = std::min(along_min, p.along);
    along_max = std::max(along_max, p.along);
    across_min = std::min(across_min, p.across);
    across_max = std::max(across_max, p.across);
  }
  const double pad = 2.0 * options.padding;
  DoubletMorphology result;
  result.length = along_max - along_min + pad;
  result.width = across_max - across_min + pad;

  // Neck: the narrowest slab width between the two centres, slabs sliding by a quarter of
  // their thickness. A slab holding no particle (a gap between the spheroids) has width 0.
  std::sort(projected.begin(), projected.end(),
            [](const Projected& a, const Projected& b) { return a.along < b.along; });
  const double thickness = options.tolerance > 0.0 ? 2.0 * options.tolerance : (along_max - along_min) / 100.0;
  const double centre_a = (centre_first - middle).dot(axis), centre_b = (centre_second - middle).dot(axis);
  const double from = std::min(centre_a, centre_b), to = std::max(centre_a, centre_b);
  const std::size_t positions =
      thickness > 0.0 ? std::min<std::size_t>(4096, 1 + static_cast<std::size_t>(std::ceil(4.0 * (to - from) / thickness)))
                      : 1;
  double narrowest = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < positions; ++k) {
    const double position =
        positions == 1 ? 0.5 * (from + to) : from + (to - from) * static_cast<double>(k) / static_cast<double>(positions - 1);
    const auto begin = std::lower_bound(projected.begin(), projected.end(), position - 0.5 * thickness,
                                        [](const Projected& p, double value) { return p.along < value; });
    double slab_min = std::numeric_limits<double>::infinity(), slab_max = -slab_min;
    for (auto it = begin; it != projected.end() && it->along <= position + 0.5 * thickness; ++it) {
      slab_min = std::min(slab_min, it->across);
      slab_max = std::max(slab_max, it->across);
    }
    const double width = slab_max >= slab_min ? slab_max - slab_min + pad : 0.0;
    narrowest = std::min(narrowest, width);
  }
  // Spheroids whose closest particles are farther apart than two particle radii do not
  // touch, whatever a slab that catches the outer particles of one of them says.
  if (options.tolerance > 0.0 && narrowest > 0.0) {
    const fabcore::KdTree tree(second);
    double closest = std::numeric_limits<double>::infinity();
    std::vector<fabcore::Neighbour> nearest;
    for (const Eigen::Vector3d& point : first) {
      tree.knn(point, 1, nearest);
      closest = std::min(closest, nearest.front().squared_distance);
    }
    if (std::sqrt(closest) > 2.0 * options.tolerance) narrowest = 0.0;
  }
  result.contact_length = narrowest;
  const double half = 0.5 * result.contact_length / initial_radius;
  result.sin2theta = half * half;
  return result;
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> adjacent_pairs(const std::vector<Eigen::Vector3d>& centres) {
  // Prim's algorithm on the complete graph of centre distances; ties go to smaller ids.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  const std::size_t count = centres.size();
  if (count < 2) return pairs;
  std::vector<bool> in_tree(count, false);
  std::vector<double> best(count, std::numeric_limits<double>::infinity());
  std::vector<std::size_t> parent(count, 0);
  in_tree[0] = true;
  for (std::size_t j = 1; j < count; ++j) best[j] = (centres[j] - centres[0]).squaredNorm();
  for (std::size_t added = 1; added < count; ++added) {
    std::size_t next = count;
    for (std::size_t j = 0; j < count; ++j)
      if (!in_tree[j] && (next == count || best[j] < best[next])) next = j;
    in_tree[next] = true;
    pairs.emplace_back(static_cast<std::uint32_t>(std::min(parent[next], next)),
                       static_cast<std::uint32_t>(std::max(parent[next], next)));
    for (std::size_t j = 0; j < count; ++j) {
      const double distance = (centres[j] - centres[next]).squaredNorm();
      if (!in_tree[j] && distance < best[j]) {
        best[j] = distance;
        parent[j] = next;
      }
    }
  }
  return pairs;
}

std::vector<DoubletMorphology> measure_pairs(const std::vector<Eigen::Vector3d>& positions,
                                             const std::vector<std::uint32_t>& spheroid,
                                             const std::vector<double>& initial_radii,
                                             const std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs,
                                             const MorphologyOptions& options) {
  if (positions.size() != spheroid.size())
    throw fabcore::InputError("measure_pairs: positions and spheroid ids differ in length");
  std::vector<std::vector<Eigen::Vector3d>> groups(initial_radii.size());
  for (std::size_t i = 0; i < positions.size(); ++i) {
    if (spheroid[i] >= groups.size())
      throw fabcore::InputError("measure_pairs: particle " + std::to_string(i) + " has spheroid id " +
                                std::to_string(spheroid[i]) + " but only " + std::to_string(groups.size()) +
                                " initial radii are given");
    groups[spheroid[i]].push_back(positions[i]);
  }
  std::vector<DoubletMorphology> results;
  results.reserve(pairs.size());
  for (const auto& [a, b] : pairs) {
    if (a >= groups.size() || b >= groups.size())
      throw fabcore::InputError("measure_pairs: pair (" + std::to_string(a) + ", " + std::to_string(b) +
                                ") names a spheroid that does not exist");
    DoubletMorphology m =
        measure_doublet(groups[a], groups[b], 0.5 * (initial_radii[a] + initial_radii[b]), options);
    m.first = a;
    m.second = b;
    results.push_back(m);
  }
  return results;
}

}  // namespace biofab
