// Elastic constants and validation of a spheroid material.
#include "biofab/particles.h"

#include "fabcore/error.h"

#include <cmath>

namespace biofab {

double lame_lambda(const Material& material) {
  const double e = material.young_modulus;
  const double nu = material.poisson_ratio;
  return e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
}

double lame_mu(const Material& material) {
  return material.young_modulus / (2.0 * (1.0 + material.poisson_ratio));
}

double pressure_wave_speed(const Material& material) {
  const double modulus = lame_lambda(material) + 2.0 * lame_mu(material) + material.volume_constant;
  return std::sqrt(modulus / material.density);
}

namespace {

void require(bool condition, const std::string& where, const char* field, const char* rule) {
  if (!condition) {
    throw fabcore::InputError(where + "." + field + ": " + rule);
  }
}

}  // namespace

void validate(const Material& m, const std::string& where) {
  require(std::isfinite(m.young_modulus) && m.young_modulus > 0.0, where, "young_modulus",
          "must be a finite number > 0");
  require(std::isfinite(m.poisson_ratio) && m.poisson_ratio > -1.0 && m.poisson_ratio < 0.5, where,
          "poisson_ratio", "must lie strictly between -1 and 0.5 (0.5 is incompressible)");
  require(std::isfinite(m.volume_constant) && m.volume_constant >= 0.0, where, "volume_constant",
          "must be a finite number >= 0");
  require(std::isfinite(m.elastic_limit) && m.elastic_limit >= 0.0, where, "elastic_limit",
          "must be a finite number >= 0 (the yield strain)");
  require(std::isfinite(m.plastic_limit) && m.plastic_limit >= 0.0, where, "plastic_limit",
          "must be a finite number >= 0 (the largest plastic strain, thesis PL; 0 = no plasticity)");
  require(std::isfinite(m.plastic_creep) && m.plastic_creep >= 0.0 && m.plastic_creep <= 1.0, where,
          "plastic_creep", "must lie between 0 and 1");
  require(std::isfinite(m.stiffness) && m.stiffness >= 0.0, where, "stiffness",
          "must be a finite number >= 0");
  require(std::isfinite(m.rest_density) && m.rest_density > 0.0, where, "rest_density",
          "must be a finite number > 0");
  require(std::isfinite(m.viscosity) && m.viscosity >= 0.0, where, "viscosity",
          "must be a finite number >= 0");
  require(std::isfinite(m.surface_tension) && m.surface_tension >= 0.0, where, "surface_tension",
          "must be a finite number >= 0");
  require(std::isfinite(m.density) && m.density > 0.0, where, "density", "must be a finite number > 0");
}

}  // namespace biofab
