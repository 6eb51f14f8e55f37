// Doublet morphology on the microscope silhouette (see morphology.h and biofab/README.md).
#include "biofab/morphology.h"

#include "morphology/morphology_internal.h"

#include "fabcore/constants.h"
#include "fabcore/error.h"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

namespace biofab {

namespace {

using detail::FramePoint;
using detail::Silhouette;
using fabcore::pi;

void check_spheroid(const std::vector<Eigen::Vector3d>& positions, const std::vector<double>& volumes,
                    const char* which) {
  if (positions.empty())
    throw fabcore::InputError(std::string("measure_doublet: the ") + which +
                              " spheroid of the doublet needs at least one particle");
  if (volumes.size() != positions.size())
    throw fabcore::InputError(std::string("measure_doublet: the ") + which + " spheroid has " +
                              std::to_string(positions.size()) + " positions but " + std::to_string(volumes.size()) +
                              " particle volumes");
  for (std::size_t i = 0; i < volumes.size(); ++i) {
    if (!(volumes[i] > 0.0) || !std::isfinite(volumes[i]))
      throw fabcore::InputError(std::string("measure_doublet: particle ") + std::to_string(i) + " of the " + which +
                                " spheroid has volume " + std::to_string(volumes[i]) +
                                "; give each particle its mass over the material density");
    if (!positions[i].allFinite())
      throw fabcore::InputError(std::string("measure_doublet: particle ") + std::to_string(i) + " of the " + which +
                                " spheroid has a position that is not finite");
  }
}

Eigen::Vector3d centre_of(const std::vector<Eigen::Vector3d>& positions, const std::vector<double>& volumes) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double volume = 0.0;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    sum += volumes[i] * positions[i];
    volume += volumes[i];
  }
  return sum / volume;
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

// A circle in the image plane (along, across).
struct Circle {
  double along = 0.0, across = 0.0, radius = 0.0;
};

// An outline point of a lobe and how much it counts in the lobe's circle.
struct OutlinePoint {
  Eigen::Vector2d position;
  double weight = 1.0;
};

// Weighted least-squares circle through outline points (Kasa 1976: the algebraic fit,
// linear in the centre and radius), on coordinates centred on the points for conditioning.
std::optional<Circle> fit_circle(const std::vector<OutlinePoint>& points) {
  double total = 0.0;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const OutlinePoint& p : points) {
    mean += p.weight * p.position;
    total += p.weight;
  }
  if (!(total > 0.0)) return std::nullopt;
  mean /= total;
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  Eigen::Vector3d right = Eigen::Vector3d::Zero();
  for (const OutlinePoint& p : points) {
    const Eigen::Vector2d q = p.position - mean;
    const Eigen::Vector3d row(q.x(), q.y(), 1.0);
    normal += p.weight * row * row.transpose();
    right -= p.weight * row * q.squaredNorm();
  }
  const Eigen::FullPivLU<Eigen::Matrix3d> solver(normal);
  if (solver.rank() < 3) return std::nullopt;
  const Eigen::Vector3d solution = solver.solve(right);
  const Eigen::Vector2d centre(-0.5 * solution.x(), -0.5 * solution.y());
  const double squared_radius = centre.squaredNorm() - solution.z();
  if (!(squared_radius > 0.0) || !std::isfinite(squared_radius)) return std::nullopt;
  return Circle{mean.x() + centre.x(), mean.y() + centre.y(), std::sqrt(squared_radius)};
}

// The neck where two lobes' circles cross: the chord between their crossings. nullopt when
// the chord is no neck: one circle holds the other, or the line of the crossings does not
// pass between the two centres (one lobe has swallowed the other's centre).
std::optional<double> crossing_chord(const Circle& first, const Circle& second) {
  const double distance = std::hypot(second.along - first.along, second.across - first.across);
  if (distance >= first.radius + second.radius) return 0.0;
  if (distance <= std::abs(first.radius - second.radius)) return std::nullopt;
  const double from_first =
      (distance * distance + first.radius * first.radius - second.radius * second.radius) / (2.0 * distance);
  if (!(from_first > 0.0 && from_first < distance)) return std::nullopt;
  return 2.0 * std::sqrt(first.radius * first.radius - from_first * from_first);
}

// The column nearest `along` within [0, columns - 1].
std::size_t column_at(const Silhouette& silhouette, double along) {
  const double index = std::round((along - silhouette.start) / silhouette.step);
  return static_cast<std::size_t>(std::clamp(index, 0.0, static_cast<double>(silhouette.columns() - 1)));
}

// Where along the axis the two spheroids meet: the plane between the centres where their
// volumes per unit length (each smoothed by the kernel's marginal along the axis, the 1D
// B-spline of its particles) are equal. For two overlapping spheres that is the plane of
// their intersection circle; for lobes pressed against each other it is their interface.
// Of several crossings the one nearest the midpoint; without one, where the two differ least.
double interface_position(const std::vector<FramePoint>& points, const Silhouette& silhouette, std::size_t from,
                          std::size_t to) {
  std::vector<double> difference(to - from + 1, 0.0);
  for (const FramePoint& p : points) {
    const double position = (p.along - silhouette.start) / silhouette.step, reach = 2.0 * p.spacing / silhouette.step;
    const double first = std::max(std::ceil(position - reach), static_cast<double>(from));
    const double last = std::min(std::floor(position + reach), static_cast<double>(to));
    for (double c = first; c <= last; ++c)
      difference[static_cast<std::size_t>(c) - from] +=
          (p.first ? 1.0 : -1.0) * p.volume * detail::bspline((c - position) * silhouette.step / p.spacing) / p.spacing;
  }
  double best = std::numeric_limits<double>::infinity(), position = 0.0;
  for (std::size_t c = from; c < to; ++c) {
    const double here = difference[c - from], next = difference[c + 1 - from];
    if (here > 0.0 && next <= 0.0) {
      const double crossing = silhouette.along(c) + silhouette.step * here / (here - next);
      if (std::abs(crossing) < best) {
        best = std::abs(crossing);
        position = crossing;
      }
    }
  }
  if (best < std::numeric_limits<double>::infinity()) return position;
  std::size_t least = from;
  for (std::size_t c = from; c <= to; ++c)
    if (std::abs(difference[c - from]) < std::abs(difference[least - from])) least = c;
  return silhouette.along(least);
}

// The outline points of each lobe: the silhouette's top and bottom in every column and its
// ends in every row, on the lobe's side of the interface. A point counts fully when the
// other spheroid's particles are more than one and a half kernel reaches from it in the
// image (and then in depth too), and not at all within one reach, where the smoothing's
// fill of the neck's corners or the bulge of overlapping particles shapes it; in between
// its weight rises linearly, so that the circles change smoothly as the particles move.
std::array<std::vector<OutlinePoint>, 2> lobe_outlines(const std::vector<FramePoint>& points,
                                                       const Silhouette& silhouette, double interface_along) {
  std::array<std::vector<const FramePoint*>, 2> by_along;
  double largest_spacing = 0.0;
  for (const FramePoint& p : points) {
    by_along[p.first ? 0 : 1].push_back(&p);
    largest_spacing = std::max(largest_spacing, p.spacing);
  }
  for (auto& group : by_along)
    std::sort(group.begin(), group.end(), [](const FramePoint* a, const FramePoint* b) { return a->along < b->along; });
  // The weight from the nearest particle of the other spheroid, in units of its reach
  // (the larger of the distances along and across: the kernel's reach is a square).
  auto weight = [&by_along, largest_spacing](std::size_t lobe, double along, double across) {
    const std::vector<const FramePoint*>& other = by_along[1 - lobe];
    const double window = 3.0 * largest_spacing;
    auto p = std::lower_bound(other.begin(), other.end(), along - window,
                              [](const FramePoint* q, double value) { return q->along < value; });
    double nearest = std::numeric_limits<double>::infinity();
    for (; p != other.end() && (*p)->along < along + window; ++p)
      nearest = std::min(
          nearest, std::max(std::abs((*p)->along - along), std::abs((*p)->across - across)) / (2.0 * (*p)->spacing));
    return std::clamp(2.0 * (nearest - 1.0), 0.0, 1.0);
  };
  std::array<std::vector<OutlinePoint>, 2> outlines;
  auto add = [&](std::size_t lobe, double along, double across) {
    const double w = weight(lobe, along, across);
    if (w > 0.0) outlines[lobe].push_back({Eigen::Vector2d(along, across), w});
  };
  for (std::size_t c = 0; c < silhouette.columns(); ++c) {
    if (!silhouette.covered(c)) continue;
    const double along = silhouette.along(c);
    const std::size_t lobe = along < interface_along ? 0 : 1;
    add(lobe, along, silhouette.top[c]);
    add(lobe, along, silhouette.bottom[c]);
  }
  for (std::size_t k = 0; k < silhouette.row_front.size(); ++k) {
    const double across = silhouette.row_start + static_cast<double>(k) * silhouette.step;
    const double front = silhouette.row_front[k], back = silhouette.row_back[k];
    if (!(front <= back)) continue;
    if (front < interface_along) add(0, front, across);
    if (back > interface_along) add(1, back, across);
  }
  return outlines;
}

// The width of the silhouette at `along`, by cubic interpolation between the columns (so
// that widths over moving intervals change continuously from frame to frame).
double width_at(const Silhouette& silhouette, double along) {
  const double position = (along - silhouette.start) / silhouette.step;
  const double column = std::clamp(std::floor(position), 0.0, static_cast<double>(silhouette.columns() - 1));
  const auto at = [&silhouette](double c) {
    const double clamped = std::clamp(c, 0.0, static_cast<double>(silhouette.columns() - 1));
    return silhouette.width(static_cast<std::size_t>(clamped));
  };
  const double u = std::clamp(position - column, 0.0, 1.0);
  const double f0 = at(column - 1.0), f1 = at(column), f2 = at(column + 1.0), f3 = at(column + 2.0);
  return f1 + 0.5 * u * (f2 - f0 + u * (2.0 * f0 - 5.0 * f1 + 4.0 * f2 - f3 + u * (3.0 * (f1 - f2) + f3 - f0)));
}

// The largest width over [low, high]: at both ends and at eight points a column.
double widest_between(const Silhouette& silhouette, double low, double high) {
  const int points = 1 + static_cast<int>(std::ceil(8.0 * std::max(0.0, high - low) / silhouette.step));
  double widest = 0.0;
  for (int n = 0; n <= points; ++n) widest = std::max(widest, width_at(silhouette, low + (high - low) * n / points));
  return widest;
}

// The contact length: the width of the silhouette where the two spheroids meet, the
// corners of its neck restored from the lobes' circles (see biofab/README.md, "Morphology").
double contact_length(const std::vector<FramePoint>& points, const Silhouette& silhouette, double first_centre,
                      double second_centre) {
  const double step = silhouette.step;
  const double first_column = std::ceil((first_centre - silhouette.start) / step);
  const double last_column = std::floor((second_centre - silhouette.start) / step);
  double interface_along = 0.5 * (first_centre + second_centre);
  if (first_column <= last_column) {
    const std::size_t from = column_at(silhouette, silhouette.start + first_column * step);
    const std::size_t to = column_at(silhouette, silhouette.start + last_column * step);
    for (std::size_t c = from; c <= to; ++c)
      if (!silhouette.covered(c)) return 0.0;  // the silhouette is split between the centres
    interface_along = interface_position(points, silhouette, from, to);
  }
  // The neck is where the spheroids meet: the width at the interface. That is the waist of
  // two lobes, and a body without a waist (fused into one) reads its width there, not the
  // smaller widths towards its ends.
  const double neck = width_at(silhouette, interface_along);
  // The lobes' widest between their centres and the interface, on average: the waist's
  // depth below them bounds the correction.
  const double lobe_width = 0.5 * (widest_between(silhouette, first_centre, interface_along) +
                                   widest_between(silhouette, interface_along, second_centre));

  // The smoothing fills the concave corners where the two lobes' outlines meet, over about
  // a kernel reach: two touching spheres read a neck of about half their radius at 400
  // particles each. The corners lie where the lobes' outlines, fitted by circles where the
  // other spheroid does not reach them, cross (the truncated spheres of Pokluda et al.
  // 1997). The correction is at most the waist's depth below the lobes' mean width, so that
  // it fades with the waist and a body without one keeps its width; and it fades out as the
  // lobes merge and keep fewer than 18 outline points' worth of their own.
  const std::array<std::vector<OutlinePoint>, 2> outlines = lobe_outlines(points, silhouette, interface_along);
  const std::optional<Circle> first_lobe = fit_circle(outlines[0]);
  const std::optional<Circle> second_lobe = fit_circle(outlines[1]);
  if (!first_lobe || !second_lobe || !(first_lobe->along < second_lobe->along)) return neck;
  const std::optional<double> chord = crossing_chord(*first_lobe, *second_lobe);
  if (!chord) return neck;
  const double corrected = std::min(neck, std::max(*chord, neck - (lobe_width - neck)));
  double points_each = std::numeric_limits<double>::infinity();
  for (const std::vector<OutlinePoint>& outline : outlines) {
    double total = 0.0;
    for (const OutlinePoint& p : outline) total += p.weight;
    points_each = std::min(points_each, total);
  }
  const double trust = std::clamp((points_each - 6.0) / 12.0, 0.0, 1.0);
  return neck - trust * (neck - corrected);
}

}  // namespace

double truncated_sphere_radius(double volume, double neck_radius) {
  if (!(volume > 0.0) || !std::isfinite(volume))
    throw fabcore::InputError("truncated_sphere_radius: the volume " + std::to_string(volume) + " must be positive");
  if (!(neck_radius >= 0.0) || !std::isfinite(neck_radius))
    throw fabcore::InputError("truncated_sphere_radius: the neck radius " + std::to_string(neck_radius) +
                              " must be non-negative");
  // The doublet's volume grows with a at a fixed neck, from one sphere of radius x (a = x)
  // to two whole spheres (a much larger than x): bisection between the radii of two whole
  // spheres and of one sphere of that volume.
  const double one_sphere = std::cbrt(3.0 * volume / (4.0 * pi));
  if (neck_radius >= one_sphere) return neck_radius;
  const auto doublet_volume = [neck_radius](double a) {
    const double h = std::sqrt(std::max(0.0, a * a - neck_radius * neck_radius));
    return 2.0 * pi / 3.0 * (a + h) * (a + h) * (2.0 * a - h);
  };
  double low = std::max(neck_radius, std::cbrt(3.0 * volume / (8.0 * pi))), high = one_sphere;
  for (int iteration = 0; iteration < 64 && low < high; ++iteration) {
    const double middle = 0.5 * (low + high);
    if (doublet_volume(middle) < volume) low = middle;
    else high = middle;
  }
  return 0.5 * (low + high);
}

DoubletMorphology measure_doublet(const std::vector<Eigen::Vector3d>& first, const std::vector<double>& first_volumes,
                                  const std::vector<Eigen::Vector3d>& second,
                                  const std::vector<double>& second_volumes, const MorphologyOptions& options) {
  check_spheroid(first, first_volumes, "first");
  check_spheroid(second, second_volumes, "second");
  if (!options.view.allFinite() || options.view.norm() == 0.0)
    throw fabcore::InputError("measure_doublet: the viewing direction must be a finite non-zero vector");

  std::vector<Eigen::Vector3d> points(first);
  points.insert(points.end(), second.begin(), second.end());
  std::vector<double> volumes(first_volumes);
  volumes.insert(volumes.end(), second_volumes.begin(), second_volumes.end());
  const Eigen::Vector3d centre_first = centre_of(first, first_volumes);
  const Eigen::Vector3d centre_second = centre_of(second, second_volumes);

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

  const detail::ImagePlane plane = detail::image_plane(axis, options.view);
  const Eigen::Vector3d& view = plane.view;
  const Eigen::Vector3d& across = plane.across;

  std::vector<FramePoint> frame(points.size());
  double volume = 0.0;
  for (std::size_t j = 0; j < points.size(); ++j) {
    const Eigen::Vector3d offset = points[j] - middle;
    frame[j] = FramePoint{offset.dot(axis), offset.dot(across), offset.dot(view), volumes[j], std::cbrt(volumes[j]),
                          j < first.size()};
    volume += volumes[j];
  }
  const Silhouette silhouette = detail::project_silhouette(frame);

  DoubletMorphology result;
  result.length = silhouette.back - silhouette.front;
  std::size_t widest = 0;
  for (std::size_t c = 0; c < silhouette.columns(); ++c)
    if (silhouette.width(c) > silhouette.width(widest)) widest = c;
  result.width = silhouette.width(widest);
  if (widest > 0 && widest + 1 < silhouette.columns()) {
    // The vertex of the parabola through the widest column and its neighbours.
    const double before = silhouette.width(widest - 1), after = silhouette.width(widest + 1);
    const double curvature = before - 2.0 * result.width + after;
    if (curvature < 0.0) result.width -= 0.125 * (after - before) * (after - before) / curvature;
  }
  const double half_separation = 0.5 * separation.dot(axis);
  result.contact_length = std::max(0.0, contact_length(frame, silhouette, -half_separation, half_separation));
  detail::set_contact_angle(result, volume);
  return result;
}

namespace detail {

ImagePlane image_plane(const Eigen::Vector3d& axis, const Eigen::Vector3d& view_direction) {
  Eigen::Vector3d view = view_direction - view_direction.dot(axis) * axis;
  if (view.norm() < 1e-6 * view_direction.norm()) view = Eigen::Vector3d::UnitY() - axis.y() * axis;
  if (view.norm() < 1e-6) view = Eigen::Vector3d::UnitX() - axis.x() * axis;
  view.normalize();
  return ImagePlane{view, view.cross(axis).normalized()};
}

void set_contact_angle(DoubletMorphology& result, double volume) {
  // sin^2 theta with the lobes' current radius (Pokluda et al. 1997; Ongenae et al. 2021):
  // 1 at complete fusion into one sphere, whatever the initial radius was.
  const double neck_radius = 0.5 * result.contact_length;
  result.lobe_radius = truncated_sphere_radius(volume, neck_radius);
  result.sin2theta = std::min(1.0, (neck_radius / result.lobe_radius) * (neck_radius / result.lobe_radius));
}

}  // namespace detail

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
                                             const std::vector<double>& volumes,
                                             const std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs,
                                             const MorphologyOptions& options) {
  if (positions.size() != spheroid.size() || positions.size() != volumes.size())
    throw fabcore::InputError("measure_pairs: " + std::to_string(positions.size()) + " positions, " +
                              std::to_string(spheroid.size()) + " spheroid ids and " + std::to_string(volumes.size()) +
                              " particle volumes: one of each per particle");
  std::uint32_t count = 0;
  for (std::uint32_t id : spheroid) count = std::max(count, id + 1);
  std::vector<std::vector<Eigen::Vector3d>> groups(count);
  std::vector<std::vector<double>> group_volumes(count);
  for (std::size_t i = 0; i < positions.size(); ++i) {
    groups[spheroid[i]].push_back(positions[i]);
    group_volumes[spheroid[i]].push_back(volumes[i]);
  }
  std::vector<DoubletMorphology> results;
  results.reserve(pairs.size());
  for (const auto& [a, b] : pairs) {
    if (a >= count || b >= count || groups[a].empty() || groups[b].empty())
      throw fabcore::InputError("measure_pairs: pair (" + std::to_string(a) + ", " + std::to_string(b) +
                                ") names a spheroid without particles");
    DoubletMorphology m = measure_doublet(groups[a], group_volumes[a], groups[b], group_volumes[b], options);
    m.first = a;
    m.second = b;
    results.push_back(m);
  }
  return results;
}

}  // namespace biofab
