// Particle neighbourhoods as compact tables, and the per-step pair search over the current
// positions (fluid terms and interactions) on a uniform cell grid per spheroid.
#pragma once

#include "fabcore/mesh_data.h"

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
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

// The pairs of a step: for each particle the others of its own spheroid within
// `same_radius` (0: none; the fluid's terms act within a spheroid) and those of the other
// spheroids within `cross_radius` (0: none; the interactions act between spheroids only, so
// the solid, whose elasticity keeps its rest neighbours, searches these alone). Each list
// holds its own spheroid's particles first, then the others' by spheroid, each in the order
// of its cell grid; the table is the same for every thread count. With `supports` (a
// radius h_i per particle) a pair i, j within a spheroid is kept only when closer than
// (h_i + h_j) / 2 (SameRule::MeanSupport, where the fluid's kernels end) or than h_i
// (SameRule::OwnSupport); same_radius must be at least the largest h_i.
// A `skin` widens every one of these ranges by that length (a Verlet list: it holds every
// pair within the ranges as long as no particle has moved more than skin / 2).
enum class SameRule { Radius, MeanSupport, OwnSupport };
NeighbourTable find_pairs(const Vectors& positions, const std::vector<std::uint32_t>& spheroid,
                          std::size_t spheroids, double same_radius, double cross_radius, int threads,
                          const std::vector<double>* supports = nullptr, SameRule rule = SameRule::Radius,
                          double skin = 0.0);

// The pairs of `list` (found by find_pairs with a skin) that lie within the ranges of the
// same search without it at `positions`: while no particle has moved more than half the
// skin since the list was searched, the very pairs that search would find now, in the
// list's order. The table is the same for every thread count.
NeighbourTable within_ranges(const NeighbourTable& list, const Vectors& positions,
                             const std::vector<std::uint32_t>& spheroid, double same_radius, double cross_radius,
                             int threads, const std::vector<double>* supports = nullptr,
                             SameRule rule = SameRule::Radius);

// The skin of the step's pairs as a fraction of their shortest search range: the list then
// holds about (1 + 0.1)^3, a third, more pairs than the ranges need, and lasts while the
// fastest particle moves 0.05 of the range.
constexpr double pair_skin_fraction = 0.1;

}  // namespace biofab::detail
