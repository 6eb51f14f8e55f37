// Sampling of spheroids into particles: a jittered cubic lattice inside each sphere with
// exactly the requested number of points, reproducible from a seed on every platform and
// standard library (own 64-bit generator mapping, no std:: distributions).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

namespace biofab {

// A reproducible uniform generator: std::mt19937_64 with explicit seeding, mapped to
// [0, 1) by taking the top 53 bits, so the same seed gives the same doubles everywhere.
class UniformRandom {
public:
  explicit UniformRandom(std::uint64_t seed) : engine_(seed) {}
  double next() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }  // in [0, 1)
  double next(double low, double high) { return low + (high - low) * next(); }

private:
  std::mt19937_64 engine_;
};

struct SphereSampling {
  // Jitter amplitude as a fraction of the lattice spacing (0 = regular lattice). Each point
  // moves by a uniform offset in [-jitter, jitter]^3 * spacing and stays inside the sphere.
  double jitter = 0.25;
};

// `count` points inside the sphere (centre, radius): the count nearest nodes of a cubic
// lattice with spacing (volume / count)^(1/3) centred on the sphere (so the points fill the
// sphere at the density count / volume), then jittered. Every point satisfies
// |p - centre| <= radius. InputError for radius <= 0, count < 1 or a jitter
// outside [0, 0.5].
std::vector<Eigen::Vector3d> sample_sphere(const Eigen::Vector3d& centre, double radius,
                                           std::size_t count, std::uint64_t seed,
                                           const SphereSampling& options = {});

// Lattice spacing of `count` particles filling a sphere of `radius`: (4/3 pi r^3 / n)^(1/3).
double particle_spacing(double radius, std::size_t count);

// Volume of one particle (sphere volume / count) and its mass for a material density.
double particle_volume(double radius, std::size_t count);
double particle_mass(double radius, std::size_t count, double density);

// The seed of spheroid `index` derived from the scene seed (SplitMix64 of both), so each
// spheroid has its own stream and adding a spheroid does not change the others.
std::uint64_t spheroid_seed(std::uint64_t scene_seed, std::size_t index);

}  // namespace biofab
