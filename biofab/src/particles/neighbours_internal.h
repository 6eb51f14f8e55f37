// Particle neighbourhoods as compact tables, and the per-step pair search over the current
// positions (fluid terms and interactions) from one KD-tree radius search.
#pragma once

#include "fabcore/mesh_data.h"

#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace biofab::detail {

using fabcore::Index;
using Vectors = std::vector<Eigen::Vector3d>;

// Neighbours of particle i are indices[offsets[i] .. offsets[i+1]).
struct NeighbourTable {
  std::vector<Index> offsets;
  std::vector<Index> indices;
  std::size_t count(std::size_t i) const { return offsets[i + 1] - offsets[i]; }
};

// All particles within `radius` of each particle (itself excluded), nearest first.
NeighbourTable find_pairs(const Vectors& positions, double radius, int threads);

}  // namespace biofab::detail
