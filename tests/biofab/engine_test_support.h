// Particle sets built in code for the engine tests: jittered blocks and spheres.
#pragma once

#include "biofab/particles.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace biofab::testing {

// nx * ny * nz lattice points with spacing `spacing`, starting at `origin`, each moved by a
// uniform random offset of up to `jitter` * spacing per coordinate.
inline std::vector<Eigen::Vector3d> jittered_block(int nx, int ny, int nz, double spacing, double jitter,
                                                   unsigned seed,
                                                   const Eigen::Vector3d& origin = Eigen::Vector3d::Zero()) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> offset(-jitter * spacing, jitter * spacing);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      for (int k = 0; k < nz; ++k) {
        points.push_back(origin + spacing * Eigen::Vector3d(i, j, k) +
                         Eigen::Vector3d(offset(random), offset(random), offset(random)));
      }
    }
  }
  return points;
}

// Lattice points inside a sphere, slightly jittered.
inline std::vector<Eigen::Vector3d> jittered_sphere(const Eigen::Vector3d& centre, double radius, double spacing,
                                                    unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> offset(-0.1 * spacing, 0.1 * spacing);
  std::vector<Eigen::Vector3d> points;
  const int steps = static_cast<int>(std::ceil(radius / spacing));
  for (int i = -steps; i <= steps; ++i) {
    for (int j = -steps; j <= steps; ++j) {
      for (int k = -steps; k <= steps; ++k) {
        const Eigen::Vector3d lattice = spacing * Eigen::Vector3d(i, j, k);
        if (lattice.norm() > radius) continue;
        points.push_back(centre + lattice + Eigen::Vector3d(offset(random), offset(random), offset(random)));
      }
    }
  }
  return points;
}

// One spheroid of jittered_block(nx, ny, nz, 1, 0.2, seed), each particle of volume 1.
inline ParticleSystem block_system(int nx, int ny, int nz, const Material& material, unsigned seed) {
  ParticleSystem particles;
  const std::vector<Eigen::Vector3d> points = jittered_block(nx, ny, nz, 1.0, 0.2, seed);
  particles.add_spheroid(points, material, static_cast<double>(points.size()));
  return particles;
}

inline double sphere_volume(double radius) { return 4.0 / 3.0 * 3.14159265358979323846 * radius * radius * radius; }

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

}  // namespace biofab::testing
