// The interactions between particles of different spheroids (thesis 4.1): Lennard-Jones
// (eq. 4.1), adhesion links, the pull toward the other spheroids' centres and elastic
// collisions (eq. 4.4). Per-particle gathers.
#pragma once

#include "biofab/forces.h"
#include "biofab/particles.h"
#include "forces/terms_internal.h"
#include "particles/neighbours_internal.h"

#include <cstddef>
#include <vector>

namespace biofab::detail {

// Lennard-Jones between particles of different spheroids (capped, shifted, cut off).
double lennard_jones_potential(const LennardJones& parameters, double r);
double lennard_jones_derivative(const LennardJones& parameters, double r);  // dV/dr
// Adds forces (when not null); returns the energy (each pair once) with Energy::Sum, else 0.
double add_lennard_jones(const LennardJones& parameters, const ParticleSystem& particles,
                         const Vectors& positions, const NeighbourTable& pairs, int threads,
                         Vectors* forces, Energy energy);

// Persistent adhesion links between particles of different spheroids.
class AdhesionLinks {
public:
  struct Link {
    Index first;
    Index second;
    double rest_length;
  };
  // Creates links for new contacts, creeps rest lengths, breaks over-stretched links.
  void update(const Adhesion& parameters, const ParticleSystem& particles, const NeighbourTable& pairs);
  double add_forces(const Adhesion& parameters, const Vectors& positions, int threads, Vectors* forces,
                    Energy energy) const;
  std::size_t size() const { return links_.size(); }

private:
  void rebuild_table(std::size_t particle_count);
  std::vector<Link> links_;  // sorted by (first, second), first < second
  NeighbourTable by_particle_;  // link ids per particle, ascending
};

// Pull toward the other spheroids' centres of mass.
void add_attraction(const Attraction& parameters, const ParticleSystem& particles, Vectors& forces);

// Velocity changes of eq. 4.4 from the velocities before the collisions.
void apply_collisions(const ElasticCollisions& parameters, ParticleSystem& particles,
                      const NeighbourTable& pairs, int threads);

}  // namespace biofab::detail
