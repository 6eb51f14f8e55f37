// What the biofab tests share: particle sets built in code (jittered blocks and spheres),
// measures of a particle state, and where the source tree is.
#pragma once

#include "biofab/particles.h"

#include "fabcore/constants.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

namespace biofab::testing {

// nx * ny * nz points of the simple cubic lattice with spacing `spacing`, starting at
// `origin`, each moved by a uniform offset of up to `jitter` * spacing per coordinate
// (particles.h: the lattice and jitter every particle set is built with).
inline std::vector<Eigen::Vector3d> jittered_block(int nx, int ny, int nz, double spacing, double jitter,
                                                   unsigned seed,
                                                   const Eigen::Vector3d& origin = Eigen::Vector3d::Zero()) {
  Lattice lattice;
  lattice.cell = spacing;
  lattice.offset = origin / spacing;
  std::vector<Eigen::Vector3d> points = lattice_points(lattice, Eigen::Vector3i::Zero(), Eigen::Vector3i(nx - 1, ny - 1, nz - 1));
  UniformRandom random(seed);
  jitter_points(points, spacing, jitter, random, [](const Eigen::Vector3d&) { return true; });
  return points;
}

// Simple cubic lattice points inside a sphere (its surface included), jittered by up to a tenth of the spacing.
inline std::vector<Eigen::Vector3d> jittered_sphere(const Eigen::Vector3d& centre, double radius, double spacing,
                                                    unsigned seed) {
  Lattice lattice;
  lattice.cell = spacing;
  const int reach = static_cast<int>(std::ceil(radius / spacing));
  std::vector<Eigen::Vector3d> points;
  for_each_lattice_point(lattice, Eigen::Vector3i::Constant(-reach), Eigen::Vector3i::Constant(reach),
                         [&](const Eigen::Vector3i&, const Eigen::Vector3d& offset) {
                           if (offset.norm() <= radius) points.push_back(centre + offset);
                         });
  UniformRandom random(seed);
  jitter_points(points, spacing, 0.1, random, [](const Eigen::Vector3d&) { return true; });
  return points;
}

// One spheroid of jittered_block(nx, ny, nz, 1, 0.2, seed), each particle of volume 1.
inline ParticleSystem block_system(int nx, int ny, int nz, const Material& material, unsigned seed) {
  ParticleSystem particles;
  const std::vector<Eigen::Vector3d> points = jittered_block(nx, ny, nz, 1.0, 0.2, seed);
  particles.add_spheroid(points, material, static_cast<double>(points.size()));
  return particles;
}

inline double sphere_volume(double radius) { return 4.0 / 3.0 * fabcore::pi * radius * radius * radius; }

// The largest Euclidean norm among `vectors` (0 for none).
inline double largest_norm(const std::vector<Eigen::Vector3d>& vectors) {
  double largest = 0.0;
  for (const Eigen::Vector3d& v : vectors) largest = std::max(largest, v.norm());
  return largest;
}

// Distance between the mass centres of spheroids 0 and 1.
inline double centre_distance(const ParticleSystem& p) {
  Eigen::Vector3d centre[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  double mass[2] = {0.0, 0.0};
  for (std::size_t i = 0; i < p.size(); ++i) {
    centre[p.spheroid[i]] += p.masses[i] * p.positions[i];
    mass[p.spheroid[i]] += p.masses[i];
  }
  return (centre[1] / mass[1] - centre[0] / mass[0]).norm();
}

// The source tree: FAB_SOURCE_DIR under ctest, else derived from this file's path.
inline std::string source_dir() {
  if (const char* root = std::getenv("FAB_SOURCE_DIR")) return root;
  const std::string file = __FILE__;
  return file.substr(0, file.rfind("/tests/"));
}

}  // namespace biofab::testing
