// The particles of a scene: the material of each spheroid (thesis table 5.1) with the
// elastic constants derived from it, the particles as a structure of arrays, and the
// sampling of spheroids into particles, reproducible from a seed on every platform.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace biofab {

// ---------------------------------------------------------------------------------------
// Material parameters of one spheroid (thesis table 5.1) and the elastic constants derived
// from them. All values are in simulation units (the thesis gives none); validate() rejects
// what is physically meaningless.

// Thesis table 5.1 abbreviations in brackets. The elastic parameters are the physical ones:
// the engine uses Green-Saint-Venant strain with the factor 1/2 and Hooke's law with the
// Lame constants below, so a small uniaxial stretch has Young's modulus young_modulus.
struct Material {
  double young_modulus = 3.0;    // [YM] E > 0
  double poisson_ratio = 0.45;   // [PR] -1 < nu < 0.5
  double volume_constant = 1.4;  // [VolC] k_v >= 0, volume energy v_i 1/2 k_v (det F - 1)^2
  // Plasticity (thesis algorithm 2 after O'Brien et al. 2002, in logarithmic strain so that
  // plastic flow keeps the volume): the elastic limit is the yield, the plastic limit the
  // largest plastic strain (thesis 7.1: "the elastic limit will tell us when the spheroids
  // will switch to plastic deformation; a larger plastic limit allows more plastic
  // deformation").
  double elastic_limit = 0.01;   // gamma1 >= 0, yield: norm of the deviatoric elastic log strain
  double plastic_limit = 0.5;    // [PL] gamma2 >= 0, largest norm of the plastic log strain; 0 = elastic
  double plastic_creep = 1.0;    // 0..1, fraction of the excess strain that flows per step
                                 // (O'Brien et al. 2002 creep); 0 disables plasticity
  double stiffness = 1.0;        // [S] fluid equation of state k >= 0, p = k (rho - rho0)
  double rest_density = 1.0;     // [RD] fluid rest density rho0 > 0
  double viscosity = 1.0;        // [VC] fluid dynamic viscosity mu >= 0
  double surface_tension = 0.0;  // fluid surface tension sigma >= 0 by the cohesion and
                                 // curvature terms of Akinci et al. 2013, calibrated on the
                                 // scene sampling (src/forces/surface_tension.cpp); 0 leaves the term out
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

// ---------------------------------------------------------------------------------------
// The particles of a scene as a structure of arrays: current and rest positions,
// velocities, masses, the spheroid each particle belongs to and one material per spheroid.
// A scene builds it with add_spheroid(); Simulation takes it over and evolves it.

struct ParticleSystem {
  std::vector<Eigen::Vector3d> positions;
  std::vector<Eigen::Vector3d> velocities;      // empty means all zero
  std::vector<Eigen::Vector3d> rest_positions;  // empty means equal to positions
  std::vector<double> masses;
  // Rest volume v_i of each particle. Filled by Simulation as EngineSettings::rest_volumes
  // says (by default the kernel density of Müller et al. 2004, v_i = m_i / rho_i);
  // whatever is here before is replaced.
  std::vector<double> rest_volumes;
  std::vector<std::uint32_t> spheroid;  // spheroid id per particle, indexes `materials`
  std::vector<Material> materials;      // one per spheroid

  std::size_t size() const { return positions.size(); }
  std::size_t num_spheroids() const { return materials.size(); }

  // Appends the particles of one spheroid sampled at `points` (rest shape = points, at rest).
  // `volume` is the volume of the whole spheroid (e.g. 4/3 pi r^3): every particle gets the
  // mass material.density * volume / points.size(). Returns the new spheroid id.
  // Throws fabcore::InputError when points is empty or volume is not positive.
  std::uint32_t add_spheroid(const std::vector<Eigen::Vector3d>& points, const Material& material,
                             double volume);

  // Throws fabcore::InputError when the arrays disagree in size, a spheroid id has no
  // material, a mass is not positive or a value is not finite. Fills empty velocities
  // and rest positions.
  void validate_and_complete();

  // The volume of material particle i stands for, m_i / density of its spheroid's material
  // (its share of the sampled volume), for every particle.
  std::vector<double> sampled_volumes() const;
};

// ---------------------------------------------------------------------------------------
// Sampling of spheroids into particles: a jittered cubic lattice inside each sphere with
// exactly the requested number of points, reproducible from a seed on every platform and
// standard library (own 64-bit generator mapping, no std:: distributions).

// A reproducible uniform generator: std::mt19937_64 with explicit seeding, mapped to
// [0, 1) by taking the top 53 bits, so the same seed gives the same doubles everywhere.
class UniformRandom {
public:
  explicit UniformRandom(std::uint64_t seed) : engine_(seed) {}
  double next() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }  // in [0, 1)
  double next(double low, double high) { return low + (high - low) * next(); }
  // A uniform offset in [-amplitude, amplitude]^3. The coordinates are drawn z first, then
  // y, then x (the order of the first releases), explicitly, so that no compiler's order of
  // evaluating arguments changes the stream.
  Eigen::Vector3d next_offset(double amplitude) {
    const double z = next(-amplitude, amplitude);
    const double y = next(-amplitude, amplitude);
    const double x = next(-amplitude, amplitude);
    return {x, y, z};
  }

private:
  std::mt19937_64 engine_;
};

// ---------------------------------------------------------------------------------------
// Lattices that particle sets are cut from (the scene sampling, the verification problems
// and the tests): the points cell (n + b + offset) for integer cubes n and the basis points
// b of the kind, one per cube for the simple cubic lattice and four for the face-centred
// cubic one (mean spacing cell / 4^(1/3), close-packed).

enum class LatticeKind { SimpleCubic, FaceCentredCubic };

struct Lattice {
  LatticeKind kind = LatticeKind::SimpleCubic;
  double cell = 1.0;                                  // cube side
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // of every point, in cells

  std::size_t basis_size() const { return kind == LatticeKind::SimpleCubic ? 1 : 4; }
  Eigen::Vector3d basis(std::size_t b) const;  // in cells
  double mean_spacing() const;                 // cell / basis_size()^(1/3)
  Eigen::Vector3d point(const Eigen::Vector3i& cube, std::size_t b) const {
    return cell * (cube.cast<double>() + basis(b) + offset);
  }
};

// Calls visit(cube, point) for every point of the cubes low..high (inclusive), x slowest,
// z fastest, the basis in order within a cube.
template <typename Visit>
void for_each_lattice_point(const Lattice& lattice, const Eigen::Vector3i& low, const Eigen::Vector3i& high,
                            Visit&& visit) {
  for (int i = low.x(); i <= high.x(); ++i)
    for (int j = low.y(); j <= high.y(); ++j)
      for (int k = low.z(); k <= high.z(); ++k)
        for (std::size_t b = 0; b < lattice.basis_size(); ++b) {
          const Eigen::Vector3i cube(i, j, k);
          visit(cube, lattice.point(cube, b));
        }
}

// The points of the cubes low..high, in the order above.
std::vector<Eigen::Vector3d> lattice_points(const Lattice& lattice, const Eigen::Vector3i& low,
                                            const Eigen::Vector3i& high);
// The points strictly within `radius` of `centre`, with `centre` added (the lattice is
// laid out around the origin), in the order above.
std::vector<Eigen::Vector3d> lattice_ball(const Lattice& lattice, const Eigen::Vector3d& centre, double radius);
// Moves every point for which movable(point) holds by spacing * random.next_offset(fraction);
// an offset is drawn for every point, so which points move does not change the others.
template <typename Movable>
void jitter_points(std::vector<Eigen::Vector3d>& points, double spacing, double fraction, UniformRandom& random,
                   Movable&& movable) {
  for (Eigen::Vector3d& point : points) {
    const Eigen::Vector3d offset = random.next_offset(fraction);
    if (movable(point)) point += spacing * offset;
  }
}

struct SphereSampling {
  // Jitter amplitude as a fraction of the lattice spacing (0 = regular lattice). Each point
  // moves by a uniform offset in [-jitter, jitter]^3 * spacing and stays inside the sphere.
  double jitter = 0.25;
};

// `count` points inside the sphere (centre, radius): the count nearest nodes of a cubic
// lattice with spacing (volume / count)^(1/3) centred on the sphere (so the points fill the
// sphere at the density count / volume), then jittered, in the Morton (Z-order) order of
// their lattice nodes, so that points near in space are near in the list. Every point
// satisfies |p - centre| <= radius. InputError for radius <= 0, count < 1 or a jitter
// outside [0, 0.5].
std::vector<Eigen::Vector3d> sample_sphere(const Eigen::Vector3d& centre, double radius,
                                           std::size_t count, std::uint64_t seed,
                                           const SphereSampling& options = {});

// Lattice spacing of `count` particles filling a sphere of `radius`: (4/3 pi r^3 / n)^(1/3).
double particle_spacing(double radius, std::size_t count);

// Volume of one particle (sphere volume / count) and its mass for a material density.
double particle_volume(double radius, std::size_t count);
double particle_mass(double radius, std::size_t count, double density);

// The seed of spheroid `index` derived from the scene seed (SplitMix64 of both), so each
// spheroid has its own stream and adding a spheroid does not change the others.
std::uint64_t spheroid_seed(std::uint64_t scene_seed, std::size_t index);

}  // namespace biofab
