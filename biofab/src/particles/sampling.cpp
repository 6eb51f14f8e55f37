// Jittered-lattice sampling of spheres (see particles.h).
#include "biofab/particles.h"

#include "fabcore/constants.h"
#include "fabcore/error.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <string>

namespace biofab {

namespace {

struct LatticeNode {
  double squared_distance;
  Eigen::Vector3i cube;
  Eigen::Vector3d point;
};

// The bits of v (below 2^21) spread to every third bit.
std::uint64_t spread_bits(std::uint64_t v) {
  v &= 0x1fffffULL;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

// The position of a lattice cube (coordinates in [-extent, extent]) along the Morton
// (Z-order) curve.
std::uint64_t morton_code(const Eigen::Vector3i& cube, int extent) {
  const auto x = static_cast<std::uint64_t>(cube.x() + extent), y = static_cast<std::uint64_t>(cube.y() + extent),
             z = static_cast<std::uint64_t>(cube.z() + extent);
  return spread_bits(x) | spread_bits(y) << 1 | spread_bits(z) << 2;
}

}  // namespace

double particle_volume(double radius, std::size_t count) {
  return 4.0 / 3.0 * fabcore::pi * radius * radius * radius / static_cast<double>(count);
}

double particle_spacing(double radius, std::size_t count) {
  return std::cbrt(particle_volume(radius, count));
}

double particle_mass(double radius, std::size_t count, double density) {
  return density * particle_volume(radius, count);
}

std::uint64_t spheroid_seed(std::uint64_t scene_seed, std::size_t index) {
  // SplitMix64 finaliser (Steele et al. 2014) over the scene seed and the index.
  std::uint64_t z = scene_seed + 0x9e3779b97f4a7c15ull * (static_cast<std::uint64_t>(index) + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

std::vector<Eigen::Vector3d> sample_sphere(const Eigen::Vector3d& centre, double radius,
                                           std::size_t count, std::uint64_t seed,
                                           const SphereSampling& options) {
  if (!(radius > 0.0) || !std::isfinite(radius))
    throw fabcore::InputError("sample_sphere: radius " + std::to_string(radius) +
                              " must be a positive finite number");
  if (count < 1) throw fabcore::InputError("sample_sphere: the particle count must be at least 1");
  if (!(options.jitter >= 0.0 && options.jitter <= 0.5))
    throw fabcore::InputError("sample_sphere: jitter " + std::to_string(options.jitter) +
                              " must lie in [0, 0.5]");

  const double spacing = particle_spacing(radius, count);
  // Nodes of the lattice i * spacing (centred on the sphere) out to a radius that holds
  // comfortably more than `count` nodes; the count nearest fill a ball of the sphere's
  // volume, so their Voronoi cells tile the sphere.
  const double reach = radius + 2.0 * spacing;
  const int extent = static_cast<int>(std::ceil(reach / spacing));
  Lattice lattice;
  lattice.cell = spacing;
  std::vector<LatticeNode> nodes;
  for_each_lattice_point(lattice, Eigen::Vector3i::Constant(-extent), Eigen::Vector3i::Constant(extent),
                         [&](const Eigen::Vector3i& cube, const Eigen::Vector3d& point) {
                           const double squared = spacing * spacing * static_cast<double>(cube.squaredNorm());
                           if (squared <= reach * reach) nodes.push_back({squared, cube, point});
                         });
  // Ties (equal distances) are broken by the lattice indices, so the order is total.
  std::sort(nodes.begin(), nodes.end(), [](const LatticeNode& a, const LatticeNode& b) {
    if (a.squared_distance != b.squared_distance) return a.squared_distance < b.squared_distance;
    if (a.cube.x() != b.cube.x()) return a.cube.x() < b.cube.x();
    if (a.cube.y() != b.cube.y()) return a.cube.y() < b.cube.y();
    return a.cube.z() < b.cube.z();
  });
  nodes.resize(count);

  std::vector<Eigen::Vector3d> offsets;
  offsets.reserve(count);
  double farthest = 0.0;
  for (const LatticeNode& node : nodes) {
    offsets.push_back(node.point);
    farthest = std::max(farthest, std::sqrt(node.squared_distance));
  }
  // The nodes fill a ball of the sphere's volume, so the outermost lie near the surface;
  // those just beyond it (and the few nodes of very small counts) are pulled inside.
  if (farthest > radius)
    for (Eigen::Vector3d& offset : offsets) offset *= radius / farthest;
  const double bound = radius;

  UniformRandom random(seed);
  const double amplitude = options.jitter * spacing;
  std::vector<Eigen::Vector3d> points;
  points.reserve(count);
  for (const Eigen::Vector3d& offset : offsets) {
    Eigen::Vector3d moved = offset;
    // Up to eight tries for a jitter that keeps the point inside the sampled ball.
    for (int attempt = 0; attempt < 8 && amplitude > 0.0; ++attempt) {
      const Eigen::Vector3d candidate = offset + random.next_offset(amplitude);
      if (candidate.norm() <= bound) {
        moved = candidate;
        break;
      }
    }
    points.push_back(centre + moved);
  }
  // The points in the Morton order of their lattice nodes: neighbours in space are near in
  // memory, so the per-particle gathers of every step stay in cache (in the order of
  // distance from the centre they spread over whole shells; at a million particles a step
  // took a quarter longer per particle than at ten thousand).
  std::vector<std::size_t> order(count);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::vector<std::uint64_t> codes(count);
  for (std::size_t a = 0; a < count; ++a) codes[a] = morton_code(nodes[a].cube, extent);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return codes[a] < codes[b]; });
  std::vector<Eigen::Vector3d> sorted(count);
  for (std::size_t a = 0; a < count; ++a) sorted[a] = points[order[a]];
  return sorted;
}

}  // namespace biofab
