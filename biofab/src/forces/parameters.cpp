// The interaction and medium parameters of a scene: their defaults, lengths a fraction of
// the spheroids' radius, and the one check of their ranges.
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

Contact default_contact() { return Contact{}; }

LennardJones default_lennard_jones(double radius) {
  LennardJones result;
  result.sigma = 0.2 * radius;
  result.cutoff = 2.5 * result.sigma;
  const double sigma4 = result.sigma * result.sigma * result.sigma * result.sigma;
  result.epsilon = 0.02 * radius / (lennard_jones_adhesion_factor * sigma4);
  return result;
}

Attraction default_attraction(double radius) { return Attraction{0.1, 0.7 * radius}; }

Adhesion default_adhesion() { return Adhesion{}; }

ElasticCollisions default_elastic_collisions() { return ElasticCollisions{}; }

Medium default_medium() { return Medium{}; }

void validate(const Medium& medium) {
  require(std::isfinite(medium.damping) && medium.damping >= 0.0 &&
              medium.damping < 1.0,
          "medium.damping", "must lie in [0, 1) (the thesis uses 0.01)");
  require(finite_nonnegative(medium.resistance), "medium.resistance", "must be a finite number >= 0");
}

void validate(const Interactions& terms) {
  if (terms.contact) {
    require(finite_positive(terms.contact->modulus_scale), "interactions.contact.modulus_scale",
            "must be a finite number > 0 (1: the materials' own P-wave moduli)");
  }
  if (terms.lennard_jones) {
    const LennardJones& lj = *terms.lennard_jones;
    require(finite_nonnegative(lj.epsilon), "interactions.lennard_jones.epsilon",
            "must be a finite number >= 0 (an energy per volume squared)");
    require(finite_positive(lj.sigma), "interactions.lennard_jones.sigma", "must be a finite number > 0 (a length)");
    require(std::isfinite(lj.cutoff) && lj.cutoff > std::pow(2.0, 1.0 / 6.0) * lj.sigma,
            "interactions.lennard_jones.cutoff",
            "must be finite and beyond the minimum 2^(1/6) sigma (2.5 sigma is usual): inside it the potential is flat");
  }
  if (terms.attraction) {
    require(finite_nonnegative(terms.attraction->strength), "interactions.attraction.strength",
            "must be a finite number >= 0 (an acceleration)");
    require(!std::isnan(terms.attraction->range) && terms.attraction->range >= 0.0,
            "interactions.attraction.range", "must be >= 0 (a length; infinity: always)");
  }
  if (terms.adhesion) {
    const Adhesion& adhesion = *terms.adhesion;
    require(finite_nonnegative(adhesion.modulus), "interactions.adhesion.modulus",
            "must be a finite number >= 0 (a traction per unit strain)");
    require(finite_positive(adhesion.break_strain), "interactions.adhesion.break_strain", "must be a finite number > 0");
    require(finite_nonnegative(adhesion.yield_strain) && adhesion.yield_strain < 1.0,
            "interactions.adhesion.yield_strain", "must lie in [0, 1)");
  }
  if (terms.elastic_collisions) {
    const ElasticCollisions& collisions = *terms.elastic_collisions;
    require(std::isfinite(collisions.restitution) && collisions.restitution >= 0.0 && collisions.restitution <= 1.0,
            "interactions.elastic_collisions.restitution", "must lie in [0, 1] (1 = elastic)");
  }
}

}  // namespace biofab
