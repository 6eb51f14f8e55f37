// SPH smoothing kernels of Müller et al. 2003 (thesis eqs. 4.2, 4.7, 4.9), all with support
// radius h (zero for r >= h): poly6 for density and the MLS weights, the spiky gradient for
// pressure, and the Laplacian of the viscosity kernel.
#pragma once

#include <Eigen/Core>

namespace biofab {

inline constexpr double pi = 3.14159265358979323846;

// W_poly6(r, h) = 315 / (64 pi h^9) (h^2 - r^2)^3, from the squared distance.
inline double poly6(double squared_distance, double h) {
  const double h2 = h * h;
  if (squared_distance >= h2) return 0.0;
  const double difference = h2 - squared_distance;
  const double h3 = h2 * h;
  return 315.0 / (64.0 * pi * h3 * h3 * h3) * difference * difference * difference;
}

// Gradient with respect to x_i of W_spiky(|x_i - x_j|, h) = 15 / (pi h^6) (h - r)^3, for
// offset = x_i - x_j: -45 / (pi h^6) (h - r)^2 offset / r (zero at r = 0, where the
// direction is undefined).
inline Eigen::Vector3d spiky_gradient(const Eigen::Vector3d& offset, double h) {
  const double r = offset.norm();
  if (r >= h || r == 0.0) return Eigen::Vector3d::Zero();
  const double h3 = h * h * h;
  const double difference = h - r;
  return (-45.0 / (pi * h3 * h3) * difference * difference / r) * offset;
}

// Laplacian of W_viscosity (eq. 4.9): 45 / (pi h^6) (h - r).
inline double viscosity_laplacian(double r, double h) {
  if (r >= h) return 0.0;
  const double h3 = h * h * h;
  return 45.0 / (pi * h3 * h3) * (h - r);
}

}  // namespace biofab
