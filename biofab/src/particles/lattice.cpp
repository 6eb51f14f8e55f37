// Lattices that particle sets are cut from (see particles.h).
#include "biofab/particles.h"

#include <cmath>

namespace biofab {

Eigen::Vector3d Lattice::basis(std::size_t b) const {
  static const Eigen::Vector3d face_centred[4] = {
      {0.0, 0.0, 0.0}, {0.5, 0.5, 0.0}, {0.5, 0.0, 0.5}, {0.0, 0.5, 0.5}};
  return kind == LatticeKind::SimpleCubic ? Eigen::Vector3d::Zero() : face_centred[b];
}

double Lattice::mean_spacing() const { return cell / std::cbrt(static_cast<double>(basis_size())); }

std::vector<Eigen::Vector3d> lattice_points(const Lattice& lattice, const Eigen::Vector3i& low,
                                            const Eigen::Vector3i& high) {
  std::vector<Eigen::Vector3d> points;
  for_each_lattice_point(lattice, low, high,
                         [&](const Eigen::Vector3i&, const Eigen::Vector3d& point) { points.push_back(point); });
  return points;
}

std::vector<Eigen::Vector3d> lattice_ball(const Lattice& lattice, const Eigen::Vector3d& centre, double radius) {
  const int reach = static_cast<int>(std::ceil(radius / lattice.cell)) + 1;
  std::vector<Eigen::Vector3d> points;
  for_each_lattice_point(lattice, Eigen::Vector3i::Constant(-reach), Eigen::Vector3i::Constant(reach),
                         [&](const Eigen::Vector3i&, const Eigen::Vector3d& offset) {
                           if (offset.norm() < radius) points.push_back(centre + offset);
                         });
  return points;
}

}  // namespace biofab
