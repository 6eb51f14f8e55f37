// The interactions between particles of different spheroids (thesis 4.1): contact, the
// Lennard-Jones attraction (eq. 4.1), adhesion links, the pull toward the other spheroids'
// centres and elastic collisions (eq. 4.4), each a continuum quantity (forces.h).
// Per-particle gathers.
#pragma once

#include "biofab/forces.h"
#include "biofab/particles.h"
#include "forces/terms_internal.h"
#include "particles/neighbours_internal.h"

#include <cstddef>
#include <utility>
#include <vector>

namespace biofab::detail {

// What the interactions know of each particle, fixed at the start.
struct InteractionParticles {
  std::vector<double> volumes;   // V_i = m_i / density: the particle's share of its spheroid's volume
  std::vector<double> radii;     // (3 V_i / (4 pi))^(1/3)
  std::vector<double> supports;  // h_i, the support radius of the particle's kernel
  std::vector<double> moduli;    // the P-wave modulus lambda + 2 mu + k_v of its material

  InteractionParticles(const ParticleSystem& particles, const std::vector<double>& support_radii);
  InteractionParticles() = default;
};

// Contact: the overlap penalty of forces.h between particles of different spheroids. Adds
// forces (when not null); returns the energy with Energy::Sum, else 0. `depth` is scratch.
double add_contact(const Contact& parameters, const ParticleSystem& particles, const InteractionParticles& known,
                   const Vectors& positions, const NeighbourTable& pairs, int threads, Vectors* forces,
                   Energy energy, std::vector<double>& depth);

// Lennard-Jones between the volume elements of different spheroids: psi(r) per unit volume
// squared (shifted, flat inside the minimum, cut off) and its derivative.
double lennard_jones_potential(const LennardJones& parameters, double r);
double lennard_jones_derivative(const LennardJones& parameters, double r);  // dpsi/dr
// (dpsi/dr) / r from the squared distance, without a square root (0 at r = 0, inside the
// flat core).
double lennard_jones_derivative_over_r(const LennardJones& parameters, double squared_distance);
// Adds forces (when not null); returns the energy (each pair once) with Energy::Sum, else 0.
double add_lennard_jones(const LennardJones& parameters, const ParticleSystem& particles,
                         const InteractionParticles& known, const Vectors& positions, const NeighbourTable& pairs,
                         int threads, Vectors* forces, Energy energy);

// Persistent adhesion links between particles of different spheroids.
class AdhesionLinks {
public:
  struct Link {
    Index first;
    Index second;
    double rest_length;
    double stiffness;  // modulus (r_first + r_second) / 2
  };
  // Creates links for new contacts, creeps rest lengths, breaks over-stretched links.
  void update(const Adhesion& parameters, const ParticleSystem& particles, const InteractionParticles& known,
              const NeighbourTable& pairs);
  double add_forces(const Vectors& positions, int threads, Vectors* forces, Energy energy) const;
  std::size_t size() const { return links_.size(); }
  const std::vector<Link>& links() const { return links_; }
  // The links of a checkpoint, in the order links() gave them.
  void restore(std::vector<Link> links, std::size_t particle_count) {
    links_ = std::move(links);
    rebuild_table(particle_count);
  }
  double largest_stiffness() const;

private:
  void rebuild_table(std::size_t particle_count);
  std::vector<Link> links_;  // sorted by (first, second), first < second
  NeighbourTable by_particle_;  // link ids per particle, ascending
};

// Pull toward the other spheroids' centres of mass.
void add_attraction(const Attraction& parameters, const ParticleSystem& particles, const InteractionParticles& known,
                    Vectors& forces);

// Velocity changes of eq. 4.4 from the velocities before the collisions.
void apply_collisions(const ElasticCollisions& parameters, ParticleSystem& particles,
                      const InteractionParticles& known, const NeighbourTable& pairs, int threads);

}  // namespace biofab::detail
