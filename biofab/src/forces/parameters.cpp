// The interaction and medium parameters of a scene: their defaults, which scale with the
// particle spacing, and the one check of their ranges.
#include "biofab/forces.h"

#include "fabcore/error.h"

#include <cmath>
#include <string>

namespace biofab {

namespace {

void require(bool condition, const std::string& field, const std::string& rule) {
  if (!condition) throw fabcore::InputError(field + ": " + rule);
}

bool finite_nonnegative(double value) { return std::isfinite(value) && value >= 0.0; }
bool finite_positive(double value) { return std::isfinite(value) && value > 0.0; }

}  // namespace

LennardJones default_lennard_jones(double particle_spacing) {
  LennardJones result;
  result.sigma = particle_spacing / std::pow(2.0, 1.0 / 6.0);
  result.epsilon = 0.05 * particle_spacing * particle_spacing * particle_spacing;
  result.cutoff = 2.5 * result.sigma;
  return result;
}

Attraction default_attraction(double particle_spacing) {
  return Attraction{0.1, 2.0 * particle_spacing};
}

Adhesion default_adhesion(double particle_spacing) {
  Adhesion result;
  result.stiffness = 1.0 * particle_spacing;
  result.contact_distance = particle_spacing;
  result.yield_strain = 0.1;
  result.break_strain = 1.0;
  return result;
}

ElasticCollisions default_elastic_collisions(double particle_spacing) {
  return ElasticCollisions{1.0, 0.5 * particle_spacing};
}

Medium default_medium() { return Medium{}; }

void validate(const Medium& medium) {
  require(std::isfinite(medium.damping) && medium.damping >= 0.0 &&
              medium.damping < 1.0,
          "medium.damping", "must lie in [0, 1) (the thesis uses 0.01)");
  require(finite_nonnegative(medium.resistance), "medium.resistance", "must be a finite number >= 0");
}

void validate(const Interactions& terms) {
  if (terms.lennard_jones) {
    const LennardJones& lj = *terms.lennard_jones;
    require(finite_nonnegative(lj.epsilon), "interactions.lennard_jones.epsilon", "must be a finite number >= 0");
    require(finite_positive(lj.sigma), "interactions.lennard_jones.sigma", "must be a finite number > 0");
    require(std::isfinite(lj.cutoff) && lj.cutoff > lennard_jones_cap_ratio * lj.sigma,
            "interactions.lennard_jones.cutoff", "must be finite and larger than 0.8 sigma (2.5 sigma is usual)");
  }
  if (terms.attraction) {
    require(finite_nonnegative(terms.attraction->strength), "interactions.attraction.strength",
            "must be a finite number >= 0");
    require(!std::isnan(terms.attraction->range) && terms.attraction->range >= 0.0,
            "interactions.attraction.range", "must be >= 0");
  }
  if (terms.adhesion) {
    const Adhesion& adhesion = *terms.adhesion;
    require(finite_nonnegative(adhesion.stiffness), "interactions.adhesion.stiffness", "must be a finite number >= 0");
    require(finite_positive(adhesion.contact_distance), "interactions.adhesion.contact_distance",
            "must be a finite number > 0");
    require(finite_positive(adhesion.break_strain), "interactions.adhesion.break_strain", "must be a finite number > 0");
    require(finite_nonnegative(adhesion.yield_strain) && adhesion.yield_strain < 1.0,
            "interactions.adhesion.yield_strain", "must lie in [0, 1)");
  }
  if (terms.elastic_collisions) {
    const ElasticCollisions& collisions = *terms.elastic_collisions;
    require(std::isfinite(collisions.restitution) && collisions.restitution >= 0.0 && collisions.restitution <= 1.0,
            "interactions.elastic_collisions.restitution", "must lie in [0, 1] (1 = elastic)");
    require(finite_positive(collisions.contact_distance), "interactions.elastic_collisions.contact_distance",
            "must be a finite number > 0");
  }
}

}  // namespace biofab
