// The microscope image of a doublet (see morphology.h): the particles in the image frame and
// the silhouette of the body they sample, column by column along the doublet axis.
#pragma once

#include "biofab/morphology.h"

#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace biofab::detail {

// The microscope's image plane for a doublet `axis` (unit): the viewing direction is the part
// of `view` perpendicular to the axis (the y axis, else the x axis, when `view` runs along it);
// the plane is spanned by the axis and the returned `across` direction, view x axis.
struct ImagePlane {
  Eigen::Vector3d view, across;
};
ImagePlane image_plane(const Eigen::Vector3d& axis, const Eigen::Vector3d& view);

// Completes `result` from its contact length and the doublet's `volume`: the lobe radius of
// the truncated spheres (truncated_sphere_radius) and sin^2 theta with it, at most 1.
void set_contact_angle(DoubletMorphology& result, double volume);

// The cubic B-spline of unit spacing (Schoenberg 1946; the M4 kernel of SPH, Monaghan
// 2005), support [-2, 2], integral 1. On a lattice of unit spacing its translates sum to
// exactly 1, so that a uniform sampling's kernel sum is 1 inside, not nearly 1.
inline double bspline(double u) {
  u = u < 0.0 ? -u : u;
  if (u >= 2.0) return 0.0;
  if (u >= 1.0) return (2.0 - u) * (2.0 - u) * (2.0 - u) / 6.0;
  return 2.0 / 3.0 - u * u + 0.5 * u * u * u;
}

// A particle in the image frame: `along` the doublet axis, `across` it in the image plane,
// `depth` along the viewing direction, all from the midpoint of the two centres.
struct FramePoint {
  double along = 0.0, across = 0.0, depth = 0.0;
  double volume = 0.0;
  double spacing = 0.0;  // volume^(1/3), the lattice spacing of the sampling it came from
  bool first = true;     // of the first spheroid of the pair
};

// The silhouette of the body c(x) >= 1/2, c(x) = sum_j V_j W_j(x - x_j) with W_j the
// tensor product of cubic B-splines of particle j's spacing s_j (reach 2 s_j along each
// frame direction), projected along the view: a pixel is inside when the body crosses its
// line of sight. Column i lies at along = start + i * step; top[i] and bottom[i] are the
// outermost crossings of the threshold across the axis (empty columns have top < bottom).
struct Silhouette {
  double start = 0.0, step = 0.0;
  std::vector<double> top, bottom;
  double front = 0.0, back = 0.0;  // the extent along the axis (front <= back)
  // The outermost crossings of each row (across = row_start + k * step) along the axis: the
  // outline where it runs across the columns, at the ends of the doublet.
  double row_start = 0.0;
  std::vector<double> row_front, row_back;

  std::size_t columns() const { return top.size(); }
  double along(std::size_t column) const { return start + static_cast<double>(column) * step; }
  bool covered(std::size_t column) const { return top[column] >= bottom[column]; }
  double width(std::size_t column) const { return covered(column) ? top[column] - bottom[column] : 0.0; }
};

// The kernel sum on a grid of half the smallest particle spacing, anchored at the frame
// origin so that a rigid motion of the doublet leaves the samples where they were; its
// maximum along each line of sight; the threshold crossings located by cubic interpolation
// between the samples. Points must not be empty.
Silhouette project_silhouette(const std::vector<FramePoint>& points);

}  // namespace biofab::detail
