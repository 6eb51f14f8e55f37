// Material parameters of one spheroid (thesis table 5.1) and the elastic constants derived
// from them. All values are in simulation units (the thesis gives none); validate() rejects
// what is physically meaningless.
#pragma once

#include <string>

namespace biofab {

// Thesis table 5.1 abbreviations in brackets. The elastic parameters are the physical ones:
// the engine uses Green-Saint-Venant strain with the factor 1/2 and Hooke's law with the
// Lame constants below, so a small uniaxial stretch has Young's modulus young_modulus.
struct Material {
  double young_modulus = 3.0;    // [YM] E > 0
  double poisson_ratio = 0.45;   // [PR] -1 < nu < 0.5
  double volume_constant = 1.4;  // [VolC] k_v >= 0, volume energy v_i 1/2 k_v (det F - 1)^2
  double plastic_limit = 0.1;    // [PL] gamma1 >= 0, yield on the deviatoric elastic strain norm
  double plastic_max = 0.5;      // gamma2 >= 0, maximum plastic strain norm
  double plastic_creep = 1.0;    // 0..1, fraction of the excess strain that flows per step
                                 // (O'Brien et al. 2002 creep); 0 disables plasticity
  double stiffness = 1.0;        // [S] fluid equation of state k >= 0, p = k (rho - rho0)
  double rest_density = 1.0;     // [RD] fluid rest density rho0 > 0
  double viscosity = 1.0;        // [VC] fluid dynamic viscosity mu >= 0
  double surface_tension = 0.0;  // fluid surface tension sigma >= 0 by the cohesion and
                                 // curvature terms of Akinci et al. 2013, calibrated on the
                                 // scene sampling (fluid.cpp); 0 leaves the term out
  double density = 1.0;          // mass density of the material (particle mass = density * volume)
};

// Lame's first parameter lambda = E nu / ((1 + nu)(1 - 2 nu)).
double lame_lambda(const Material& material);
// Shear modulus mu = E / (2 (1 + nu)).
double lame_mu(const Material& material);
// P-wave speed of the solid including the volume term: sqrt((lambda + 2 mu + k_v) / density).
double pressure_wave_speed(const Material& material);

// Throws fabcore::InputError naming `where` (e.g. "spheroids[1].material") and the field
// when a value is out of range or not finite.
void validate(const Material& material, const std::string& where);

}  // namespace biofab
