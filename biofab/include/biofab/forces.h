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

// The interactions between spheroids are continuum quantities: strengths per unit volume,
// area or mass, every range a physical length, so that their effect on the morphology does
// not change with the particle count (biofab/README.md, "Interactions", lists their units).

// Contact between the spheroids of the solid model (not in the thesis, whose particles of
// different spheroids pass through each other under the pull): a penalty on the overlap of
// the bodies. Particle i measures how deep it lies inside the other spheroids by their
// smoothed indicator c_i = sum_j V_j W(|x_i - x_j|, (h_i + h_j) / 2) over the particles j
// of other spheroids (W the normalised poly6 kernel, V_j the particle's sampled volume; c is
// about 1 inside a body and 1/2 on its surface, half a spacing beyond its outermost
// particles). The energy 1/2 sum_i K_i V_i max(0, c_i - 1/2)^2 with K_i = modulus_scale times
// the P-wave modulus lambda + 2 mu + k_v of i's material resists the overlap of two bodies as
// their own material resists compression, however hard the pull. The fluid model needs no
// contact: its pressure acts between all particles.
struct Contact {
  double modulus_scale = 1.0;
};

// Lennard-Jones (eq. 4.1) between the volume elements of different spheroids: particles i, j
// of different spheroids share the energy V_i V_j psi(r) with
// psi(r) = 4 epsilon ((sigma / r)^12 - (sigma / r)^6) shifted to zero at `cutoff` and flat
// (no force) inside its minimum r_min = 2^(1/6) sigma (the thesis calls sigma the minimum;
// eq. 4.1 puts it at 2^(1/6) sigma): the attraction of the bodies, whose repulsion is the
// contact's. epsilon is an energy per volume squared, sigma and the cutoff are lengths; the
// sum approximates the double volume integral of psi, so the attraction does not depend on
// the particle count once the spacing is below sigma. Between flat surfaces the work of
// adhesion is 4.105 epsilon sigma^4 and the largest pull 6.871 epsilon sigma^4 (at contact).
struct LennardJones {
  double epsilon = 0.0;
  double sigma = 0.0;
  double cutoff = 0.0;
};
// The work of adhesion of flat surfaces over epsilon sigma^4, for the default epsilon.
inline constexpr double lennard_jones_adhesion_factor = 4.105375;

// Pull of each spheroid toward the centre of mass of each other spheroid (the
// "gravitational" force of thesis 5.1.2). For a pair of spheroids s, t with masses M_s, M_t
// and gap g = |c_s - c_t| - a_s - a_t (a: the radius of the sphere of the spheroid's sampled
// volume), the pair force has magnitude strength * M_s M_t / (M_s + M_t) (strength is an
// acceleration) along the line of centres while g <= range (a length), and is zero beyond:
// spheroids that are not close do not fuse (thesis 6.1). It is spread over the particles of
// each spheroid in proportion to their masses, equal and opposite, so linear and angular
// momentum are conserved.
struct Attraction {
  double strength = 0.0;
  double range = 0.0;
};

// Adhesion links (thesis 4.1): when particles of different spheroids touch (closer than the
// sum of their radii, r_i = (3 V_i / (4 pi))^(1/3) from the particle's sampled volume) they
// are linked by a spring of energy 1/2 k (r - L)^2, rest length L the distance at contact and
// stiffness k = modulus (r_i + r_j) / 2: the links of a contact (about one per particle of
// its area) then hold it with a traction of about modulus times their strain, whatever the
// resolution. The spring is elastic-plastic: when |r - L| / L exceeds yield_strain, L creeps
// to keep the strain at yield_strain. A link breaks when its strain exceeds break_strain;
// otherwise it persists for the rest of the run.
struct Adhesion {
  double modulus = 1.0;
  double break_strain = 1.0;
  double yield_strain = 0.1;
};

// Elastic collisions between particles of different spheroids (eq. 4.4, with the contact
// normal the text omits): approaching pairs closer than the mean of their radii (thesis 4.1:
// "less than the radius of one of the particles") exchange the impulse of a collision with
// coefficient of restitution `restitution` (1 = elastic), computed from the velocities
// before any collision of the step, so the result does not depend on the order of the pairs.
struct ElasticCollisions {
  double restitution = 1.0;
};

struct Interactions {  // an absent term is not built and costs nothing
  std::optional<Contact> contact;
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

// Defaults for a scene that says `true` for a term, given the mean spheroid radius R:
// Contact: the materials' own P-wave moduli (scale 1); a solid scene of several spheroids has
// it unless it says "contact": false.
Contact default_contact();
// Lennard-Jones: sigma = 0.2 R, cutoff 2.5 sigma, epsilon such that the work of adhesion of
// flat surfaces is 0.02 R (0.02 for the thesis' unit spheroids).
LennardJones default_lennard_jones(double radius);
// Attraction: strength 0.1, range 0.7 R (the two particle spacings of the first releases at
// the thesis' 100 particles per unit spheroid, now a fixed length).
Attraction default_attraction(double radius);
// Adhesion: modulus 1, yield strain 0.1, break strain 1.
Adhesion default_adhesion();
// Elastic collisions: restitution 1.
ElasticCollisions default_elastic_collisions();
// Medium: damping 0.01 (thesis 4.1), resistance 0.
Medium default_medium();

// Throws fabcore::InputError naming the field ("interactions.lennard_jones.cutoff") and the
// rule when a parameter is out of range or not finite: the one check of these parameters,
// for scenes and for programs that set them directly.
void validate(const Interactions& interactions);
void validate(const Medium& medium);

}  // namespace biofab
