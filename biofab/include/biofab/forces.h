// The force terms of the engine as a scene chooses them (thesis 4.1): the SPH smoothing
// kernels of Müller et al. 2003 (thesis eqs. 4.2, 4.7, 4.9), all with support radius h
// (zero for r >= h): poly6 for density and the MLS weights, the spiky gradient for
// pressure and the Laplacian of the viscosity kernel; and the parameters of the
// interactions between spheroids and of the medium around them, with their defaults.
#pragma once

#include "fabcore/constants.h"

#include <Eigen/Core>
#include <optional>
#include <string>

namespace biofab {

using fabcore::pi;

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

// Lennard-Jones potential between particles of different spheroids (eq. 4.1),
// V(r) = 4 epsilon ((sigma / r)^12 - (sigma / r)^6), shifted to zero at `cutoff` and zero
// beyond. The minimum is at 2^(1/6) sigma (the thesis calls sigma the minimum; eq. 4.1
// puts it at 2^(1/6) sigma). Below lennard_jones_cap_ratio * sigma the potential is
// continued linearly, so the repulsion of overlapping particles is bounded by
// |V'(lennard_jones_cap_ratio * sigma)| instead of growing to infinity.
struct LennardJones {
  double epsilon = 0.0;
  double sigma = 0.0;
  double cutoff = 0.0;
};
inline constexpr double lennard_jones_cap_ratio = 0.8;

// Pull of each spheroid toward the centre of mass of each other spheroid (the
// "gravitational" force of thesis 5.1.2). For a pair of spheroids s, t with masses M_s, M_t
// and gap g = |c_s - c_t| - R_s - R_t (R: largest particle distance from the centre of
// mass), the pair force has magnitude strength * M_s M_t / (M_s + M_t) (strength is an
// acceleration) along the line of centres while g <= range, and is zero beyond: spheroids
// that are not close do not fuse (thesis 6.1). It is spread over the particles of each
// spheroid in proportion to their masses, equal and opposite, so linear and angular
// momentum are conserved.
struct Attraction {
  double strength = 0.0;
  double range = 0.0;
};

// Adhesion links (thesis 4.1): when particles of different spheroids come closer than
// contact_distance they are linked by a spring of energy 1/2 stiffness (r - L)^2 with rest
// length L = the distance at contact. The spring is elastic-plastic: when |r - L| / L
// exceeds yield_strain, L creeps to keep the strain at yield_strain. A link breaks when its
// strain exceeds break_strain; otherwise it persists for the rest of the run.
struct Adhesion {
  double stiffness = 0.0;
  double contact_distance = 0.0;
  double break_strain = 1.0;
  double yield_strain = 0.1;
};

// Elastic collisions between particles of different spheroids (eq. 4.4, with the contact
// normal the text omits): approaching pairs closer than contact_distance exchange the
// impulse of a collision with coefficient of restitution `restitution` (1 = elastic),
// computed from the velocities before any collision of the step, so the result does not
// depend on the order of the pairs.
struct ElasticCollisions {
  double restitution = 1.0;
  double contact_distance = 0.0;
};

struct Interactions {  // an absent term is not built and costs nothing
  std::optional<LennardJones> lennard_jones;
  std::optional<Attraction> attraction;
  std::optional<Adhesion> adhesion;
  std::optional<ElasticCollisions> elastic_collisions;
};

// The hydrogel around the spheroids. Damping removes the fraction `damping` of every
// velocity per 0.01 time units (the thesis step): v *= (1 - damping)^(dt / 0.01).
// Resistance is a drag force -resistance * v_i on every particle (integrated implicitly).
struct Medium {
  double damping = 0.01;
  double resistance = 0.0;
};

// Defaults for a scene that says `true` for a term, given the particle spacing s:
// Lennard-Jones: sigma = s / 2^(1/6) (minimum at s), epsilon = 0.05 s^3, cutoff 2.5 sigma.
LennardJones default_lennard_jones(double particle_spacing);
// Attraction: strength 0.1, range 2 s.
Attraction default_attraction(double particle_spacing);
// Adhesion: stiffness 1.0 s, contact distance s, yield strain 0.1, break strain 1.
Adhesion default_adhesion(double particle_spacing);
// Elastic collisions: restitution 1, contact distance 0.5 s (a particle radius).
ElasticCollisions default_elastic_collisions(double particle_spacing);
// Medium: damping 0.01 (thesis 4.1), resistance 0.
Medium default_medium();

// Throws fabcore::InputError naming the field ("interactions.lennard_jones.cutoff") and the
// rule when a parameter is out of range or not finite: the one check of these parameters,
// for scenes and for programs that set them directly.
void validate(const Interactions& interactions);
void validate(const Medium& medium);

}  // namespace biofab
