// Verification problems of `biofab verify` (see verify.h): the MLS patch test, uniaxial
// tension of a block, the torsional mode of a free elastic sphere, a cantilever under its
// own weight, a settled fluid column, two coalescing drops and the zero-energy modes of the
// nodal MLS integration, each against its analytic or exact reference, driven through the
// public Simulation API only.
#include "biofab/verify.h"

#include "biofab/forces.h"
#include "biofab/particles.h"
#include "biofab/simulation.h"

#include "fabcore/error.h"
#include "fabcore/kd_tree.h"
#include "fabcore/stage_timer.h"
#include "output/text_format.h"

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <memory>
#include <string>
#include <vector>

namespace biofab {

namespace {

using fabcore::Clock;
using Vectors = std::vector<Eigen::Vector3d>;

using detail::format;
using fabcore::seconds_since;

// A purely elastic material: plasticity off (creep 0) so that the response is Hooke's law.
Material elastic_material(double young_modulus, double poisson_ratio, double volume_constant) {
  Material material;
  material.young_modulus = young_modulus;
  material.poisson_ratio = poisson_ratio;
  material.volume_constant = volume_constant;
  material.plastic_creep = 0.0;
  return material;
}

EngineSettings quiet_settings(int threads) {
  EngineSettings settings;
  settings.threads = threads;
  settings.medium.damping = 0.0;
  settings.medium.resistance = 0.0;
  return settings;
}

// A fluid without memory of its shape (Model::Fluid; elastic and volume terms off: E = 1e-4,
// nu = 0, k_v = 0) with the equation of state p = k (rho - rho0) and viscosity mu.
Material fluid_material(double stiffness, double rest_density, double viscosity) {
  Material material = elastic_material(1e-4, 0.0, 0.0);
  material.stiffness = stiffness;
  material.rest_density = rest_density;
  material.viscosity = viscosity;
  return material;
}

EngineSettings fluid_settings(int threads, double damping) {
  EngineSettings settings = quiet_settings(threads);
  settings.model = Model::Fluid;
  settings.medium.damping = damping;
  return settings;
}

// The static solid problems weight each particle's strain energy by its share of the
// sampled volume (RestVolumes::Sampled): the exact quadrature weight of a regular lattice,
// so that an affine deformation has exactly the continuum energy. The kernel volumes of the
// engine default inflate the surface particles and stiffen small blocks and beams.
EngineSettings solid_settings(int threads, RestVolumes volumes = RestVolumes::Sampled) {
  EngineSettings settings = quiet_settings(threads);
  settings.rest_volumes = volumes;
  return settings;
}

// Points on a sphere by the golden-angle spiral: a surface-only particle set whose MLS
// neighbourhoods are thin curved caps.
Vectors fibonacci_sphere(std::size_t count, double radius) {
  Vectors points(count);
  const double golden = pi * (3.0 - std::sqrt(5.0));
  for (std::size_t i = 0; i < count; ++i) {
    const double z = 1.0 - (2.0 * static_cast<double>(i) + 1.0) / static_cast<double>(count);
    const double ring = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double angle = golden * static_cast<double>(i);
    points[i] = radius * Eigen::Vector3d(ring * std::cos(angle), ring * std::sin(angle), z);
  }
  return points;
}

// ---------------------------------------------------------------------------------------
// patch: the MLS displacement gradient of a linear displacement field is exact (Müller et
// al. 2004: the moving-least-squares fit reproduces linear fields), so F - I equals the
// prescribed gradient up to round-off on any particle set with a regular moment matrix.

struct PatchSetError {
  double error = 0.0;  // max |F - I - G| / max |G|
  double largest = 0.0;  // largest |entry| of the measured F - I
  std::size_t ill_conditioned = 0;
};

PatchSetError patch_error(const Vectors& points, double volume, int threads) {
  ParticleSystem particles;
  particles.add_spheroid(points, elastic_material(3.0, 0.45, 1.4), volume);
  Simulation simulation(std::move(particles), quiet_settings(threads));
  Eigen::Matrix3d gradient;
  gradient << 0.12, -0.07, 0.031, 0.045, -0.09, 0.11, -0.06, 0.023, 0.08;
  const Eigen::Vector3d translation(0.3, -0.2, 0.1);
  Vectors moved(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) moved[i] = points[i] + gradient * points[i] + translation;
  simulation.set_positions(moved);
  const std::vector<Eigen::Matrix3d> measured = simulation.deformation_gradients();
  PatchSetError result;
  result.ill_conditioned = simulation.ill_conditioned_particles();
  const double scale = gradient.cwiseAbs().maxCoeff();
  for (const Eigen::Matrix3d& f : measured) {
    const Eigen::Matrix3d displacement_gradient = f - Eigen::Matrix3d::Identity();
    result.error = std::max(result.error, (displacement_gradient - gradient).cwiseAbs().maxCoeff() / scale);
    result.largest = std::max(result.largest, displacement_gradient.cwiseAbs().maxCoeff());
  }
  return result;
}

// A level's row of convergence.csv, with the relative error |measured - reference| / |reference|.
VerifyLevel level_result(int level, std::size_t particles, double spacing, double dt, std::size_t steps,
                         double seconds, double reference, double measured) {
  VerifyLevel result;
  result.level = level;
  result.particles = particles;
  result.spacing = spacing;
  result.dt = dt;
  result.steps = steps;
  result.seconds = seconds;
  result.reference = reference;
  result.measured = measured;
  result.error = std::abs(measured - reference) / std::abs(reference);
  return result;
}

VerifyLevel patch_level(int level, int threads) {
  static const std::size_t counts[] = {250, 1000, 4000, 16000, 64000};
  const std::size_t count = counts[level];
  const double radius = 1.0;
  const double volume = 4.0 / 3.0 * pi * radius * radius * radius;
  const Clock::time_point start = Clock::now();
  SphereSampling regular;
  regular.jitter = 0.0;
  SphereSampling jittered;
  jittered.jitter = 0.45;
  const Eigen::Vector3d centre(0.2, -0.1, 0.05);
  const PatchSetError on_regular = patch_error(sample_sphere(centre, radius, count, 11, regular), volume, threads);
  const PatchSetError on_jittered = patch_error(sample_sphere(centre, radius, count, 12, jittered), volume, threads);
  Vectors shell = fibonacci_sphere(count, radius);
  for (Eigen::Vector3d& point : shell) point += centre;
  const PatchSetError on_surface = patch_error(shell, volume, threads);

  VerifyLevel result;
  result.level = level;
  result.particles = 3 * count;
  result.spacing = particle_spacing(radius, count);
  result.seconds = seconds_since(start);
  result.error = std::max({on_regular.error, on_jittered.error, on_surface.error});
  result.reference = 0.12;  // largest |entry| of the prescribed gradient
  result.measured = std::max({on_regular.largest, on_jittered.largest, on_surface.largest});
  result.details = "regular " + format("%.2e", on_regular.error) + ", jittered " + format("%.2e", on_jittered.error) +
                   ", surface " + format("%.2e", on_surface.error);
  const std::size_t ill = on_regular.ill_conditioned + on_jittered.ill_conditioned + on_surface.ill_conditioned;
  if (ill > 0) result.details += ", " + std::to_string(ill) + " ill-conditioned";
  return result;
}

// ---------------------------------------------------------------------------------------
// Quasi-static equilibrium through the engine's conservative forces: Newton iterations on
// the free coordinates, each solved by conjugate gradients with matrix-free Hessian
// products (central differences of the forces). Prescribed coordinates stay where they are.
class StaticSolver {
public:
  StaticSolver(Simulation& simulation, std::vector<char> fixed, Vectors external, double length_scale)
      : simulation_(simulation), fixed_(std::move(fixed)), external_(std::move(external)), length_(length_scale) {}

  // Returns the positions at equilibrium, starting from `positions`.
  Vectors solve(Vectors positions) {
    const Vectors start_residual = residual(positions);
    const double reference = std::max(norm(start_residual), std::numeric_limits<double>::min());
    for (int newton = 0; newton < 6; ++newton) {
      const Vectors r = residual(positions);
      if (norm(r) <= 1e-8 * reference) break;
      const Vectors step = conjugate_gradients(positions, r);
      for (std::size_t i = 0; i < positions.size(); ++i) positions[i] += step[i];
    }
    simulation_.set_positions(positions);
    return positions;
  }

  std::size_t evaluations() const { return evaluations_; }

private:
  Vectors forces(const Vectors& positions) {
    ++evaluations_;
    simulation_.set_positions(positions);
    return simulation_.conservative_forces();
  }

  void mask(Vectors& values) const {
    for (std::size_t i = 0; i < values.size(); ++i)
      for (int d = 0; d < 3; ++d)
        if (fixed_[3 * i + static_cast<std::size_t>(d)]) values[i](d) = 0.0;
  }

  Vectors residual(const Vectors& positions) {
    Vectors r = forces(positions);
    for (std::size_t i = 0; i < r.size(); ++i) r[i] += external_[i];
    mask(r);
    return r;
  }

  static double dot(const Vectors& a, const Vectors& b) {
    double sum = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) sum += a[i].dot(b[i]);
    return sum;
  }
  static double norm(const Vectors& a) { return std::sqrt(dot(a, a)); }

  // Hessian of the potential times v: -(f(x + d v) - f(x - d v)) / (2 d).
  Vectors hessian_product(const Vectors& positions, const Vectors& v) {
    double largest = 0.0;
    for (const Eigen::Vector3d& value : v) largest = std::max(largest, value.cwiseAbs().maxCoeff());
    Vectors result(v.size(), Eigen::Vector3d::Zero());
    if (largest == 0.0) return result;
    const double delta = 1e-6 * length_ / largest;
    Vectors plus(positions), minus(positions);
    for (std::size_t i = 0; i < v.size(); ++i) {
      plus[i] += delta * v[i];
      minus[i] -= delta * v[i];
    }
    const Vectors forward = forces(plus);
    const Vectors backward = forces(minus);
    for (std::size_t i = 0; i < v.size(); ++i) result[i] = -(forward[i] - backward[i]) / (2.0 * delta);
    mask(result);
    return result;
  }

  Vectors conjugate_gradients(const Vectors& positions, const Vectors& right) {
    Vectors x(right.size(), Eigen::Vector3d::Zero());
    Vectors r = right, p = right;
    double rr = dot(r, r);
    // Relative residual 1e-8 per Newton step: the finite-difference products are accurate to
    // about that, and the measured moduli change by less than 1e-6 below it.
    const double target = 1e-16 * rr;
    for (int iteration = 0; iteration < 20000 && rr > target; ++iteration) {
      const Vectors q = hessian_product(positions, p);
      const double curvature = dot(p, q);
      if (!(curvature > 0.0)) break;
      const double alpha = rr / curvature;
      for (std::size_t i = 0; i < x.size(); ++i) {
        x[i] += alpha * p[i];
        r[i] -= alpha * q[i];
      }
      const double next = dot(r, r);
      const double beta = next / rr;
      rr = next;
      for (std::size_t i = 0; i < p.size(); ++i) p[i] = r[i] + beta * p[i];
    }
    return x;
  }

  Simulation& simulation_;
  std::vector<char> fixed_;
  Vectors external_;
  double length_;
  std::size_t evaluations_ = 0;
};

// Least-squares slope of values against coordinates.
double fitted_slope(const std::vector<double>& coordinates, const std::vector<double>& values) {
  const double count = static_cast<double>(coordinates.size());
  double mean_x = 0.0, mean_y = 0.0;
  for (std::size_t i = 0; i < coordinates.size(); ++i) {
    mean_x += coordinates[i];
    mean_y += values[i];
  }
  mean_x /= count;
  mean_y /= count;
  double sxy = 0.0, sxx = 0.0;
  for (std::size_t i = 0; i < coordinates.size(); ++i) {
    sxy += (coordinates[i] - mean_x) * (values[i] - mean_y);
    sxx += (coordinates[i] - mean_x) * (coordinates[i] - mean_x);
  }
  return sxy / sxx;
}

// ---------------------------------------------------------------------------------------
// tension: a block of n x n x 2n particles on a regular lattice (spacing s = 1 / n, cross
// section 1 x 1) is stretched by prescribing the axial coordinate of its two end layers
// (lateral coordinates free, so the continuum solution is homogeneous uniaxial stress) and
// relaxed to equilibrium. E = (end force / cross section) / axial strain and
// nu = -lateral strain / axial strain, the strains fitted over the middle half.

// Settings for disordered particles (the scene sampling's jitter): more neighbours per
// support and a firm hourglass control. With the thesis' 15 neighbours the nodal MLS
// integration of a jittered set relaxes non-affinely through its soft modes, and the
// block and the sphere come out 40 % to 50 % soft.
constexpr int disorder_neighbours = 30;
constexpr double disorder_hourglass = 1.0;

EngineSettings disordered(EngineSettings settings, bool apply) {
  if (!apply) return settings;
  settings.neighbours = disorder_neighbours;
  settings.hourglass_control = disorder_hourglass;
  return settings;
}

struct TensionMeasure {
  double young_modulus = 0.0;
  double poisson_ratio = 0.0;
  std::size_t evaluations = 0;
};

constexpr double tension_strain = 1e-3;
constexpr double tension_young = 3.0;
constexpr double tension_poisson = 0.45;
constexpr double tension_volume_constant = 1.4;

TensionMeasure tension_measure(int across, double volume_constant, double jitter, int threads,
                               RestVolumes volumes = RestVolumes::Sampled, bool disorder_settings = false) {
  const int along = 2 * across;
  const double spacing = 1.0 / across;
  Vectors points;
  for (int i = 0; i < along; ++i)
    for (int j = 0; j < across; ++j)
      for (int k = 0; k < across; ++k)
        points.emplace_back((i - 0.5 * (along - 1)) * spacing, (j - 0.5 * (across - 1)) * spacing,
                            (k - 0.5 * (across - 1)) * spacing);
  // Jitter moves the interior only, so the end layers stay planes at the prescribed ends.
  UniformRandom random(31);
  const double end = 0.5 * (along - 1) * spacing;
  for (Eigen::Vector3d& point : points) {
    const Eigen::Vector3d offset(random.next(-jitter, jitter), random.next(-jitter, jitter), random.next(-jitter, jitter));
    if (std::abs(std::abs(point.x()) - end) > 0.25 * spacing) point += spacing * offset;
  }
  const double volume = along * spacing * 1.0;
  ParticleSystem particles;
  particles.add_spheroid(points, elastic_material(tension_young, tension_poisson, volume_constant), volume);
  Simulation simulation(std::move(particles), disordered(solid_settings(threads, volumes), disorder_settings));

  const std::size_t n = points.size();
  std::vector<char> fixed(3 * n, 0);
  Vectors start(points);
  for (std::size_t a = 0; a < n; ++a) {
    start[a].x() *= 1.0 + tension_strain;
    if (std::abs(std::abs(points[a].x()) - end) < 0.25 * spacing) fixed[3 * a] = 1;
  }
  StaticSolver solver(simulation, fixed, Vectors(n, Eigen::Vector3d::Zero()), spacing);
  const Vectors solution = solver.solve(start);
  const Vectors forces = simulation.conservative_forces();

  double right = 0.0, left = 0.0;
  std::vector<double> x0, ux, lateral0, lateral;
  for (std::size_t a = 0; a < n; ++a) {
    if (fixed[3 * a]) (points[a].x() > 0.0 ? right : left) += forces[a].x();
    if (std::abs(points[a].x()) <= 0.25 * along * spacing + 1e-12) {
      x0.push_back(points[a].x());
      ux.push_back(solution[a].x() - points[a].x());
      for (int d = 1; d < 3; ++d) {
        lateral0.push_back(points[a](d));
        lateral.push_back(solution[a](d) - points[a](d));
      }
    }
  }
  // One fit over the y and z offsets together: their mean lateral strain.
  const double axial = fitted_slope(x0, ux);
  const double transverse = fitted_slope(lateral0, lateral);
  const double force = 0.5 * (left - right);  // tension pulls the right end back (-x), the left end +x
  TensionMeasure result;
  result.young_modulus = force / 1.0 / axial;
  result.poisson_ratio = -transverse / axial;
  result.evaluations = solver.evaluations();
  return result;
}

VerifyLevel tension_level(int level, int threads) {
  static const int across[] = {4, 6, 8, 12, 16};
  const Clock::time_point start = Clock::now();
  const TensionMeasure off = tension_measure(across[level], 0.0, 0.0, threads);
  const double seconds = seconds_since(start);
  const TensionMeasure on = tension_measure(across[level], tension_volume_constant, 0.0, threads);
  const TensionMeasure jittered = tension_measure(across[level], 0.0, 0.25, threads);
  const TensionMeasure kernel = tension_measure(across[level], 0.0, 0.0, threads, RestVolumes::Kernel);
  const TensionMeasure remedied = tension_measure(across[level], 0.0, 0.25, threads, RestVolumes::Sampled, true);
  VerifyLevel result =
      level_result(level, static_cast<std::size_t>(2 * across[level] * across[level] * across[level]),
                   1.0 / across[level], 0.0, off.evaluations, seconds, tension_young, off.young_modulus);
  result.second_error = std::abs(off.poisson_ratio - tension_poisson) / tension_poisson;
  result.details = "nu " + format("%.4f", off.poisson_ratio) + " (error " + format("%.2f", 100.0 * result.second_error) +
                   " %); with volume term: E " + format("%.4f", on.young_modulus) + ", nu " +
                   format("%.4f", on.poisson_ratio) + "; jitter 0.25 (volume term off): E " +
                   format("%.4f", jittered.young_modulus) + ", nu " + format("%.4f", jittered.poisson_ratio) +
                   "; jitter 0.25 with 30 neighbours and hourglass control 1: E " +
                   format("%.4f", remedied.young_modulus) + ", nu " + format("%.4f", remedied.poisson_ratio) +
                   "; kernel rest volumes: E " + format("%.4f", kernel.young_modulus) + ", nu " +
                   format("%.4f", kernel.poisson_ratio);
  return result;
}

// ---------------------------------------------------------------------------------------
// cantilever: a beam of n x n x 10 n particles on a regular lattice (spacing s = 1 / n,
// cross section 1 x 1, length L = 10) clamped by two layers of particles inside the wall
// (x < 0, every coordinate prescribed) and loaded by its own weight q = rho g A, solved
// for static equilibrium. Reference: Euler-Bernoulli w(x) = q x^2 (6 L^2 - 4 L x + x^2) /
// (24 E I), I = 1 / 12, at the last layer x = L - s / 2; measured: that layer's mean
// deflection. The gravity (2e-5, deflection about 1e-3 L) is applied as the body force of
// the static problem; the engine's gravity setting acts only in time stepping.

constexpr double cantilever_young = 3.0;
constexpr double cantilever_poisson = 0.45;
constexpr double cantilever_gravity = 2e-5;
constexpr double cantilever_length = 10.0;

VerifyLevel cantilever_level(int level, int threads) {
  static const int across[] = {4, 6, 8, 10, 12};
  const int n = across[level];
  const double spacing = 1.0 / n;
  const int free_layers = 10 * n, clamped_layers = 2;
  Vectors points;
  for (int i = -clamped_layers; i < free_layers; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        points.emplace_back((i + 0.5) * spacing, (j - 0.5 * (n - 1)) * spacing, (k - 0.5 * (n - 1)) * spacing);
  const Clock::time_point start = Clock::now();
  const Material material = elastic_material(cantilever_young, cantilever_poisson, 0.0);
  ParticleSystem particles;
  particles.add_spheroid(points, material, (free_layers + clamped_layers) * spacing);
  const std::vector<double> masses = particles.masses;
  Simulation simulation(std::move(particles), solid_settings(threads));
  const std::size_t count = points.size();
  std::vector<char> fixed(3 * count, 0);
  Vectors weight(count, Eigen::Vector3d::Zero());
  for (std::size_t a = 0; a < count; ++a) {
    if (points[a].x() < 0.0) fixed[3 * a] = fixed[3 * a + 1] = fixed[3 * a + 2] = 1;
    weight[a].z() = -masses[a] * cantilever_gravity;
  }
  StaticSolver solver(simulation, fixed, weight, spacing);
  const Vectors solution = solver.solve(points);
  const double tip = cantilever_length - 0.5 * spacing;
  double deflection = 0.0;
  int tip_particles = 0;
  for (std::size_t a = 0; a < count; ++a) {
    if (std::abs(points[a].x() - tip) < 0.25 * spacing) {
      deflection += points[a].z() - solution[a].z();
      ++tip_particles;
    }
  }
  deflection /= tip_particles;
  const double load = material.density * cantilever_gravity * 1.0;  // per unit length
  const double inertia = 1.0 / 12.0;
  const double length = cantilever_length;
  const double reference =
      load * tip * tip * (6.0 * length * length - 4.0 * length * tip + tip * tip) / (24.0 * cantilever_young * inertia);
  VerifyLevel result =
      level_result(level, count, spacing, 0.0, solver.evaluations(), seconds_since(start), reference, deflection);
  result.details = "q L^4 / (8 E I) = " + format("%.6g", load * std::pow(length, 4) / (8.0 * cantilever_young * inertia)) +
                   ", measured / Euler-Bernoulli " + format("%.4f", deflection / reference);
  return result;
}

// ---------------------------------------------------------------------------------------
// torsion: the first torsional mode l = 2 of a free elastic sphere of radius a,
// u = j_2(k r) z (-y, x, 0) / r^2 with k a the first root of x j_2'(x) = j_2(x) (traction
// free surface), omega = k c_s, c_s = sqrt(mu / rho) (Lamb 1882; the mode is isochoric, so
// nu and the volume term do not enter). The sphere starts at rest shape with the mode's
// velocity; the period is read from the zero crossings of the upper hemisphere's angular
// velocity about z.

double spherical_j1(double x) { return std::sin(x) / (x * x) - std::cos(x) / x; }
double spherical_j2(double x) { return (3.0 / (x * x) - 1.0) * std::sin(x) / x - 3.0 * std::cos(x) / (x * x); }

// First root of x j_1(x) - 4 j_2(x) = 0 (x j_2' - j_2 = 0 with j_2' = j_1 - 3 j_2 / x).
double torsion_root() {
  auto f = [](double x) { return x * spherical_j1(x) - 4.0 * spherical_j2(x); };
  double low = 2.0, high = 3.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (low + high);
    if ((f(low) < 0.0) == (f(mid) < 0.0)) low = mid;
    else high = mid;
  }
  return 0.5 * (low + high);
}

constexpr double torsion_young = 3.0;
constexpr double torsion_poisson = 0.3;

struct TorsionMeasure {
  double period = std::numeric_limits<double>::quiet_NaN();
  double dt = 0.0;
  std::size_t steps = 0;
  std::size_t crossings = 0;
  // Largest |angular velocity| of the upper hemisphere over the first and the last period.
  double first_amplitude = 0.0, last_amplitude = 0.0;
  // Mean non-affine fraction of the velocity field over the first and the last period.
  double first_non_affine = 0.0, last_non_affine = 0.0;
  double initial_non_affine = 0.0;  // of the analytic mode's velocity at the start
};

// Fraction of the relative velocities of each particle's `neighbours` nearest rest
// neighbours that no local affine velocity field explains, sqrt(sum |residual|^2 / sum
// |v_j - v_i|^2) over all particles: small for a smooth field (the residual is of order
// (h k)^2), of order one for particle-scale zig-zag (zero-energy) motion.
class NonAffineMeter {
public:
  NonAffineMeter(const Vectors& rest, std::size_t neighbours) : rest_(rest) {
    const fabcore::KdTree tree(rest);
    std::vector<fabcore::Neighbour> found;
    offsets_.push_back(0);
    for (const Eigen::Vector3d& point : rest) {
      tree.knn(point, neighbours + 1, found);
      for (const fabcore::Neighbour& neighbour : found)
        if (rest[neighbour.index] != point) indices_.push_back(neighbour.index);
      offsets_.push_back(indices_.size());
    }
  }

  double operator()(const Vectors& velocities) const {
    double residual = 0.0, total = 0.0;
    for (std::size_t i = 0; i + 1 < offsets_.size(); ++i) {
      Eigen::Matrix3d moment = Eigen::Matrix3d::Zero(), cross = Eigen::Matrix3d::Zero();
      for (std::size_t slot = offsets_[i]; slot < offsets_[i + 1]; ++slot) {
        const Eigen::Vector3d offset = rest_[indices_[slot]] - rest_[i];
        moment += offset * offset.transpose();
        cross += (velocities[indices_[slot]] - velocities[i]) * offset.transpose();
      }
      const Eigen::Matrix3d gradient = cross * moment.inverse();
      for (std::size_t slot = offsets_[i]; slot < offsets_[i + 1]; ++slot) {
        const Eigen::Vector3d relative = velocities[indices_[slot]] - velocities[i];
        residual += (relative - gradient * (rest_[indices_[slot]] - rest_[i])).squaredNorm();
        total += relative.squaredNorm();
      }
    }
    return total > 0.0 ? std::sqrt(residual / total) : 0.0;
  }

private:
  const Vectors& rest_;
  std::vector<std::size_t> offsets_;
  std::vector<fabcore::Index> indices_;
};

// The sphere of `count` particles started with the mode's velocity and run for `periods`
// analytic periods without damping; with `track_modes` the amplitude and non-affine
// fraction of the first and last period are recorded as well.
TorsionMeasure torsion_measure(std::size_t count, double jitter, double hourglass, double reference_period,
                               int threads, double periods = 3.0, bool track_modes = false,
                               RestVolumes volumes = RestVolumes::Kernel, bool disorder_settings = false) {
  const double radius = 1.0;
  const Material material = elastic_material(torsion_young, torsion_poisson, 0.0);
  SphereSampling sampling;
  sampling.jitter = jitter;
  const Vectors points = sample_sphere(Eigen::Vector3d::Zero(), radius, count, 21, sampling);
  ParticleSystem particles;
  particles.add_spheroid(points, material, 4.0 / 3.0 * pi * radius * radius * radius);
  const double shear_speed = std::sqrt(lame_mu(material) / material.density);
  const double wave_number = torsion_root() / radius;
  // Velocity amplitude for a strain of about 1e-3: small strain, linear response.
  const double amplitude = 1e-3 * shear_speed / 0.2;
  Vectors velocities(count);
  for (std::size_t i = 0; i < count; ++i) {
    const Eigen::Vector3d& p = points[i];
    const double r = p.norm();
    velocities[i] = r > 0.0 ? Eigen::Vector3d(amplitude * spherical_j2(wave_number * r) * p.z() / (r * r) *
                                              Eigen::Vector3d(-p.y(), p.x(), 0.0))
                            : Eigen::Vector3d::Zero();
  }
  particles.velocities = velocities;
  EngineSettings settings = solid_settings(threads, volumes);
  settings.hourglass_control = hourglass;
  Simulation simulation(std::move(particles), disordered(settings, disorder_settings));
  TorsionMeasure result;
  result.dt = simulation.stable_time_step();
  // Three analytic periods: at least four zero crossings for a period up to 1.4 times longer.
  result.steps = static_cast<std::size_t>(std::ceil(periods * reference_period / result.dt));

  auto angular_velocity = [&]() {
    const ParticleSystem& state = simulation.particles();
    double momentum = 0.0, inertia = 0.0;
    for (std::size_t i = 0; i < state.size(); ++i) {
      if (!(state.rest_positions[i].z() > 0.0)) continue;
      const Eigen::Vector3d& x = state.positions[i];
      const Eigen::Vector3d& v = state.velocities[i];
      momentum += state.masses[i] * (x.x() * v.y() - x.y() * v.x());
      inertia += state.masses[i] * (x.x() * x.x() + x.y() * x.y());
    }
    return momentum / inertia;
  };
  std::vector<double> crossings;
  double previous = angular_velocity();
  const double end_time = static_cast<double>(result.steps) * result.dt;
  std::unique_ptr<NonAffineMeter> meter;
  if (track_modes) {
    meter = std::make_unique<NonAffineMeter>(points, 15);
    result.initial_non_affine = (*meter)(velocities);
  }
  // 32 samples of the non-affine fraction per period.
  const auto sample_every = std::max<std::size_t>(1, static_cast<std::size_t>(reference_period / (32.0 * result.dt)));
  std::size_t first_samples = 0, last_samples = 0;
  for (std::size_t s = 1; s <= result.steps; ++s) {
    simulation.step(result.dt);
    const double current = angular_velocity();
    if ((previous > 0.0) != (current > 0.0))
      crossings.push_back(simulation.time() - result.dt * current / (current - previous));
    previous = current;
    if (!track_modes) continue;
    const double t = simulation.time();
    const bool first = t <= reference_period, last = t >= end_time - reference_period;
    if (first) result.first_amplitude = std::max(result.first_amplitude, std::abs(current));
    if (last) result.last_amplitude = std::max(result.last_amplitude, std::abs(current));
    if ((first || last) && s % sample_every == 0) {
      const double fraction = (*meter)(simulation.particles().velocities);
      if (first) {
        result.first_non_affine += fraction;
        ++first_samples;
      } else {
        result.last_non_affine += fraction;
        ++last_samples;
      }
    }
  }
  if (first_samples > 0) result.first_non_affine /= static_cast<double>(first_samples);
  if (last_samples > 0) result.last_non_affine /= static_cast<double>(last_samples);
  result.crossings = crossings.size();
  if (crossings.size() >= 2)
    result.period = 2.0 * (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
  return result;
}

constexpr double torsion_hourglass = 0.1;

// c_s = sqrt(mu / rho) of the torsion sphere's material.
double torsion_shear_speed() {
  const Material material = elastic_material(torsion_young, torsion_poisson, 0.0);
  return std::sqrt(lame_mu(material) / material.density);
}

VerifyLevel torsion_level(int level, int threads) {
  static const std::size_t counts[] = {1200, 3600, 10800, 32400, 97200};
  const std::size_t count = counts[level];
  const double radius = 1.0;
  const double shear_speed = torsion_shear_speed();
  const double period = 2.0 * pi * radius / (torsion_root() * shear_speed);
  const Clock::time_point start = Clock::now();
  const TorsionMeasure sampled = torsion_measure(count, 0.0, 0.0, period, threads, 3.0, false, RestVolumes::Sampled);
  const double seconds = seconds_since(start);
  const TorsionMeasure kernel = torsion_measure(count, 0.0, 0.0, period, threads);
  const TorsionMeasure jittered = torsion_measure(count, 0.25, 0.0, period, threads);
  const TorsionMeasure remedied = torsion_measure(count, 0.25, 0.0, period, threads, 3.0, false,
                                                  RestVolumes::Kernel, true);
  VerifyLevel result = level_result(level, count, particle_spacing(radius, count), sampled.dt, sampled.steps, seconds,
                                    period, sampled.period);
  auto relative = [&](double value) { return format("%.2f", 100.0 * std::abs(value - period) / period) + " %"; };
  result.details = std::to_string(sampled.crossings) + " zero crossings, omega a / c_s " +
                   format("%.4f", 2.0 * pi * radius / (sampled.period * shear_speed)) +
                   "; kernel rest volumes: period " + format("%.4f", kernel.period) + " (error " +
                   relative(kernel.period) + "); jitter 0.25, kernel volumes: " + format("%.4f", jittered.period) +
                   " (error " + relative(jittered.period) + "), with 30 neighbours and hourglass control 1: " +
                   format("%.4f", remedied.period) + " (error " + relative(remedied.period) + ")";
  return result;
}


// ---------------------------------------------------------------------------------------
// hydrostatic: a fluid column (Model::Fluid) of height H = 1 and cross section 1/2 x 1/2,
// sampled on a face-centred cubic lattice (n cubes of side 1/n up the height, four points
// per cube: mean spacing s = 1 / (4^(1/3) n)), filling a closed box of fixed boundary
// particles ("dynamic boundary particles", Crespo et al. 2007): the lattice points within
// three mean spacings of the fluid, in the same spheroid, whose positions and velocities are
// reset to rest after every step, so that they enter the density and pressure sums like
// fluid particles. The close-packed lattice keeps its order under the load; a compressed
// simple cubic SPH lattice does not, and the disordered packing it collapses into leaves
// errors of several per cent that change from one resolution to the next. The rest density
// is 0.95 of the mass density, so the fluid is in compression everywhere (p about 5 rho g H):
// at p < 0 the SPH fluid is tensile-unstable (Swegle et al. 1995). Elastic and volume terms
// are off (E = 1e-4, k_v = 0), so the measured pressure is the equation of state
// p_i = k (rho_i - rho0) alone. The pressure force uses the kernel gradient correction
// (EngineSettings::gradient_correction) and 50 neighbours per support. The column settles
// under gravity g = 1 with damping 0.1 for 3 time units (at 8 cubes the fluid speed is
// below 1e-5 by t = 2; with damping 0.5 the slope is still approaching the same value at
// t = 11), and p is fitted linearly in the height over the fluid particles at least one
// support radius from the floor and the lid, the slope averaged over the last time unit
// (every 0.1). Reference: the hydrostatic gradient dp/dy = -rho g of p = p_top + rho g (H - y),
// rho = fluid mass / box volume = 1 (g H / k = 0.01, so the compressibility changes it by
// 0.5 % at most). Without the correction, at equilibrium on the lattice the gradient of the
// equation-of-state pressure is rho g times sum_j W_ij / sum_j |W'_ij| y_ij^2 / r_ij (lattice
// sums of poly6 and the spiky gradient), a bias that depends on the neighbour count, not on
// the resolution; plain_lattice_bias() computes it.

constexpr double hydrostatic_gravity = 1.0;
constexpr double hydrostatic_stiffness = 100.0;
constexpr double hydrostatic_viscosity = 0.01;
constexpr double hydrostatic_damping = 0.1;
constexpr double hydrostatic_wall_reach = 3.0;  // mean spacings
constexpr int hydrostatic_neighbours = 50;
constexpr double hydrostatic_duration = 3.0;
constexpr double hydrostatic_averaged = 1.0;  // the last time units, averaged
constexpr double hydrostatic_sample_interval = 0.1;
constexpr double hydrostatic_rest_density = 0.95;

// The unit cell of the face-centred cubic lattice.
const Eigen::Vector3d fcc_basis[4] = {{0.0, 0.0, 0.0}, {0.5, 0.5, 0.0}, {0.5, 0.0, 0.5}, {0.0, 0.5, 0.5}};

// The plain SPH pressure gradient over rho g on the face-centred cubic lattice of cube side 1
// with support radius h: sum_j W_poly6(r_ij) / sum_j |W'_spiky(r_ij)| y_ij^2 / r_ij.
double plain_lattice_bias(double h) {
  const int reach = static_cast<int>(std::ceil(h)) + 1;
  double density = 0.0, gradient = 0.0;
  for (int i = -reach; i <= reach; ++i)
    for (int j = -reach; j <= reach; ++j)
      for (int k = -reach; k <= reach; ++k)
        for (const Eigen::Vector3d& corner : fcc_basis) {
          const Eigen::Vector3d offset = Eigen::Vector3d(i, j, k) + corner;
          density += poly6(offset.squaredNorm(), h);
          gradient -= spiky_gradient(offset, h).y() * offset.y();
        }
  return density / gradient;
}

// The pressure and height samples of one state: fluid particles at least `margin` from the
// floor and the top fluid particle.
struct ColumnFit {
  double slope = 0.0;
  double lid_pressure = 0.0;
  std::size_t fitted = 0;
  double fastest = 0.0;
};

ColumnFit fit_column(const Simulation& simulation, const std::vector<char>& wall, double margin,
                     double stiffness, double rest_density) {
  const Vectors& positions = simulation.particles().positions;
  const Vectors& velocities = simulation.particles().velocities;
  const std::vector<double> densities = simulation.particle_densities();
  ColumnFit fit;
  double top = -std::numeric_limits<double>::infinity();
  for (std::size_t a = 0; a < positions.size(); ++a) {
    if (wall[a]) continue;
    top = std::max(top, positions[a].y());
    fit.fastest = std::max(fit.fastest, velocities[a].norm());
  }
  std::vector<double> heights, pressures;
  for (std::size_t a = 0; a < positions.size(); ++a) {
    if (wall[a]) continue;
    const double y = positions[a].y();
    if (y < margin || y > top - margin) continue;
    heights.push_back(y);
    pressures.push_back(stiffness * (densities[a] - rest_density));
  }
  fit.slope = fitted_slope(heights, pressures);
  double mean_y = 0.0, mean_p = 0.0;
  for (std::size_t a = 0; a < heights.size(); ++a) {
    mean_y += heights[a] / static_cast<double>(heights.size());
    mean_p += pressures[a] / static_cast<double>(heights.size());
  }
  fit.lid_pressure = mean_p + fit.slope * (1.0 - mean_y);
  fit.fitted = heights.size();
  return fit;
}

// The points of a face-centred cubic lattice of cube side `cell` (four points per cube, the
// mean spacing cell / 4^(1/3)) offset by cell / 4 from the origin, within `reach` of the box
// [0, box]: those inside the box, and those outside (`outside` set) within `reach` of it.
struct BoxLattice {
  Vectors points;
  std::vector<char> outside;
};

// Calls visit(point) for every point of the face-centred cubic lattice of cube side `cell`
// (offset cell / 4 from the origin) in the cubes low..high.
template <typename Visit>
void for_each_fcc_point(const Eigen::Vector3i& low, const Eigen::Vector3i& high, double cell, Visit visit) {
  for (int i = low.x(); i <= high.x(); ++i)
    for (int j = low.y(); j <= high.y(); ++j)
      for (int k = low.z(); k <= high.z(); ++k)
        for (const Eigen::Vector3d& corner : fcc_basis)
          visit(Eigen::Vector3d(cell * (Eigen::Vector3d(i, j, k) + corner + Eigen::Vector3d::Constant(0.25))));
}

BoxLattice fcc_box_lattice(const Eigen::Vector3d& box, double cell, double reach) {
  const Eigen::Vector3i low = (-Eigen::Vector3d::Constant(reach / cell + 1.0)).array().floor().cast<int>();
  const Eigen::Vector3i high = ((box.array() + reach) / cell + 1.0).ceil().cast<int>();
  BoxLattice lattice;
  for_each_fcc_point(low, high, cell, [&](const Eigen::Vector3d& point) {
    const Eigen::Vector3d beyond = (-point).cwiseMax(point - box).cwiseMax(Eigen::Vector3d::Zero());
    const double distance = beyond.norm();
    if (distance > reach) return;
    lattice.points.push_back(point);
    lattice.outside.push_back(distance > 0.0 ? 1 : 0);
  });
  return lattice;
}

VerifyLevel hydrostatic_level(int level, int threads) {
  static const int cells[] = {4, 6, 8, 10, 12};
  const int n = cells[level];
  const double spacing = 1.0 / (n * std::cbrt(4.0));
  // The wall: lattice points within three mean spacings of the fluid box, so that its edges
  // and corners are rounded (their support radii, and with them the pair search radius, stay
  // small).
  const BoxLattice lattice = fcc_box_lattice(Eigen::Vector3d(0.5, 1.0, 0.5), 1.0 / n, hydrostatic_wall_reach * spacing);
  const Vectors& points = lattice.points;
  const std::vector<char>& wall = lattice.outside;
  const Clock::time_point start = Clock::now();
  const Material material = fluid_material(hydrostatic_stiffness, hydrostatic_rest_density, hydrostatic_viscosity);
  ParticleSystem particles;
  particles.add_spheroid(points, material, static_cast<double>(points.size()) * spacing * spacing * spacing);
  EngineSettings settings = fluid_settings(threads, hydrostatic_damping);
  settings.neighbours = hydrostatic_neighbours;
  settings.gravity = Eigen::Vector3d(0.0, -hydrostatic_gravity, 0.0);
  settings.gradient_correction = true;
  Simulation simulation(std::move(particles), settings);
  const double dt = simulation.stable_time_step();
  const auto steps = static_cast<std::size_t>(std::ceil(hydrostatic_duration / dt));
  const auto sample_every = static_cast<std::size_t>(std::max(1.0, std::round(hydrostatic_sample_interval / dt)));
  const auto averaged_from = static_cast<std::size_t>((hydrostatic_duration - hydrostatic_averaged) / dt);
  double largest_support = 0.0;
  for (std::size_t a = 0; a < points.size(); ++a)
    if (!wall[a] && points[a].y() < 0.5) largest_support = std::max(largest_support, simulation.support_radii()[a]);
  Vectors positions, velocities;
  double slope_sum = 0.0, lid_sum = 0.0, fastest = 0.0;
  std::size_t samples = 0, fitted = 0;
  for (std::size_t step = 0; step < steps; ++step) {
    simulation.step(dt);
    positions = simulation.particles().positions;
    velocities = simulation.particles().velocities;
    for (std::size_t a = 0; a < points.size(); ++a) {
      if (!wall[a]) continue;
      positions[a] = points[a];
      velocities[a].setZero();
    }
    simulation.set_positions(positions);
    simulation.set_velocities(velocities);
    if (step + 1 >= averaged_from && (steps - 1 - step) % sample_every == 0) {
      const ColumnFit fit =
          fit_column(simulation, wall, largest_support, material.stiffness, material.rest_density);
      slope_sum += fit.slope;
      lid_sum += fit.lid_pressure;
      fastest = std::max(fastest, fit.fastest);
      fitted = fit.fitted;
      ++samples;
    }
  }
  const double reference = material.density * hydrostatic_gravity;
  const double slope = slope_sum / static_cast<double>(samples);
  VerifyLevel result =
      level_result(level, points.size(), spacing, dt, steps, seconds_since(start), reference, -slope);
  result.details = std::to_string(fitted) + " fluid particles fitted, " + std::to_string(samples) +
                   " states averaged, p at the lid y = 1: " + format("%.4f", lid_sum / static_cast<double>(samples)) +
                   ", largest fluid speed over them " + format("%.2e", fastest);
  return result;
}

// ---------------------------------------------------------------------------------------
// modes: zero-energy (hourglass) modes of the nodal MLS integration. The torsion sphere on
// the scene sampling (jitter 0.25) runs for 30 analytic periods without damping, without
// and with hourglass control 0.1. Measured: the amplitude of the upper hemisphere's
// angular velocity over the last period against the first (1 for a linear undamped mode;
// energy leaking into other, spurious modes lowers it), and the particle disorder as the
// non-affine fraction of the velocity field (NonAffineMeter) averaged over the first and
// the last period. The error is 1 - amplitude ratio without hourglass control.

constexpr double modes_periods = 30.0;

VerifyLevel modes_level(int level, int threads) {
  static const std::size_t counts[] = {250, 500, 1000, 2000, 4000};
  const std::size_t count = counts[level];
  const double radius = 1.0;
  const double shear_speed = torsion_shear_speed();
  const double period = 2.0 * pi * radius / (torsion_root() * shear_speed);
  const Clock::time_point start = Clock::now();
  const TorsionMeasure plain = torsion_measure(count, 0.25, 0.0, period, threads, modes_periods, true);
  const double seconds = seconds_since(start);
  const TorsionMeasure controlled = torsion_measure(count, 0.25, torsion_hourglass, period, threads, modes_periods, true);
  VerifyLevel result = level_result(level, count, particle_spacing(radius, count), plain.dt, plain.steps, seconds,
                                    1.0, plain.last_amplitude / plain.first_amplitude);
  result.details = "non-affine fraction of the mode " + format("%.4f", plain.initial_non_affine) + ", first period " +
                   format("%.4f", plain.first_non_affine) + ", last period " +
                   format("%.4f", plain.last_non_affine) + "; with hourglass control 0.1: amplitude ratio " +
                   format("%.4f", controlled.last_amplitude / controlled.first_amplitude) + ", non-affine " +
                   format("%.4f", controlled.first_non_affine) + " -> " + format("%.4f", controlled.last_non_affine) +
                   "; periods " + format("%.4f", plain.period) + " / " + format("%.4f", controlled.period) +
                   " (analytic " + format("%.4f", period) + ")";
  return result;
}

// ---------------------------------------------------------------------------------------
// coalescence: two equal drops of radius a = 1, cut from a face-centred cubic lattice of n
// cubes across the diameter, touching at the start, in the fluid model with surface
// tension (Akinci et al. 2013, sigma = 0.75) and a stiff equation of state (k = 100, rho0
// the drops' mean initial density within a / 2 of their centres, so that they start at
// rest), viscosity 0.3, damping 0.01, no attraction, for 10 time units. Surface tension
// merges the drops and rounds the merged one. Measured: the radius of the merged drop's
// shape, sqrt(5/3 (<|x - c|^2> + s^2 / 4)) (the radius of a uniform sphere with the same
// second moment averaged over the last 2 time units, each particle a cube of the spacing s),
// against 2^(1/3) a_N, a_N the radius of the sphere of the N lattice cells of one drop
// (a_N -> a with n), and its roundness, the ratio of the smallest to the largest principal
// value of that moment (1 for a sphere). Printed besides: the distance of the two drops'
// centres, the merged volume sum m_i / rho_i and the centre's density over rho0 (the
// Laplace pressure 2 sigma / R over k compresses it).

constexpr double coalescence_duration = 10.0;
constexpr double coalescence_stiffness = 100.0;
constexpr double coalescence_viscosity = 0.3;
constexpr double coalescence_surface_tension = 0.75;
constexpr double coalescence_damping = 0.01;
constexpr double coalescence_averaged = 2.0;  // the last time units, over which the shape is averaged

// Face-centred cubic lattice points (cube side `cell`, offset cell / 4) within `radius` of `centre`.
Vectors fcc_ball(const Eigen::Vector3d& centre, double radius, double cell) {
  const int reach = static_cast<int>(std::ceil(radius / cell)) + 1;
  Vectors points;
  for_each_fcc_point(Eigen::Vector3i::Constant(-reach), Eigen::Vector3i::Constant(reach), cell,
                     [&](const Eigen::Vector3d& offset) {
                       if (offset.norm() < radius) points.push_back(centre + offset);
                     });
  return points;
}

VerifyLevel coalescence_level(int level, int threads) {
  static const int cubes[] = {4, 5, 6, 7, 8};
  const double radius = 1.0;
  const double cell = 2.0 * radius / cubes[level];
  const double spacing = cell / std::cbrt(4.0);
  const Clock::time_point start = Clock::now();
  const Vectors drop[2] = {fcc_ball(Eigen::Vector3d(-radius, 0.0, 0.0), radius, cell),
                           fcc_ball(Eigen::Vector3d(radius, 0.0, 0.0), radius, cell)};
  const double drop_volume = static_cast<double>(drop[0].size()) * spacing * spacing * spacing;
  Material material = fluid_material(coalescence_stiffness, 1.0, coalescence_viscosity);
  material.surface_tension = coalescence_surface_tension;
  EngineSettings settings = fluid_settings(threads, coalescence_damping);
  auto build = [&](const Material& fluid) {
    ParticleSystem particles;
    for (const Vectors& points : drop) particles.add_spheroid(points, fluid, drop_volume);
    return particles;
  };
  // rho0: the mean density of the particles within a / 2 of either centre at the start.
  {
    const Simulation probe(build(material), settings);
    const std::vector<double> densities = probe.particle_densities();
    double sum = 0.0;
    std::size_t inner = 0;
    for (std::size_t i = 0; i < densities.size(); ++i) {
      const Eigen::Vector3d& x = probe.particles().positions[i];
      if ((x - Eigen::Vector3d(x.x() < 0.0 ? -radius : radius, 0.0, 0.0)).norm() >= 0.5 * radius) continue;
      sum += densities[i];
      ++inner;
    }
    material.rest_density = sum / static_cast<double>(inner);
  }
  Simulation simulation(build(material), settings);
  const double dt = simulation.stable_time_step();
  const auto steps = static_cast<std::size_t>(std::ceil(coalescence_duration / dt));
  const ParticleSystem& state = simulation.particles();
  const double mass = std::accumulate(state.masses.begin(), state.masses.end(), 0.0);
  auto centre_of_mass = [&]() {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < state.size(); ++i) sum += state.masses[i] * state.positions[i];
    return Eigen::Vector3d(sum / mass);
  };
  // The mass-weighted second moment about the centre of mass of the current state.
  auto moment_now = [&]() {
    const Eigen::Vector3d centre = centre_of_mass();
    Eigen::Matrix3d moment = Eigen::Matrix3d::Zero();
    for (std::size_t i = 0; i < state.size(); ++i) {
      const Eigen::Vector3d offset = state.positions[i] - centre;
      moment += state.masses[i] / mass * offset * offset.transpose();
    }
    return moment;
  };
  // The merged drop still rings with its surface modes: its shape is the second moment
  // averaged over the last time units.
  const auto averaged_from = static_cast<std::size_t>((coalescence_duration - coalescence_averaged) / dt);
  const auto sample_every = std::max<std::size_t>(1, static_cast<std::size_t>(std::round(0.1 / dt)));
  Eigen::Matrix3d second_moment = Eigen::Matrix3d::Zero();
  std::size_t samples = 0;
  for (std::size_t step = 1; step <= steps; ++step) {
    simulation.step(dt);
    if (step < averaged_from || (step - averaged_from) % sample_every != 0) continue;
    second_moment += moment_now();
    ++samples;
  }
  second_moment /= static_cast<double>(std::max<std::size_t>(samples, 1));
  const Eigen::Vector3d centre = centre_of_mass();
  Eigen::Vector3d first = Eigen::Vector3d::Zero(), second = first;
  double first_mass = 0.0, second_mass = 0.0;
  for (std::size_t i = 0; i < state.size(); ++i) {
    (state.spheroid[i] == 0 ? first : second) += state.masses[i] * state.positions[i];
    (state.spheroid[i] == 0 ? first_mass : second_mass) += state.masses[i];
  }
  const Eigen::Vector3d moments = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(second_moment).eigenvalues();
  // Each particle stands for a cube of the spacing, whose own second moment s^2 / 4 the
  // point cloud lacks: with it a sampled uniform sphere gives its radius.
  const double shape_radius = std::sqrt(5.0 / 3.0 * (second_moment.trace() + 0.25 * spacing * spacing));
  const double reference = std::cbrt(2.0 * 3.0 * drop_volume / (4.0 * pi));
  const std::vector<double> densities = simulation.particle_densities();
  double centre_density = 0.0;
  std::size_t inner = 0;
  for (std::size_t i = 0; i < state.size(); ++i) {
    if ((state.positions[i] - centre).norm() >= 0.5 * reference) continue;
    centre_density += densities[i];
    ++inner;
  }
  centre_density /= static_cast<double>(std::max<std::size_t>(inner, 1)) * material.rest_density;
  VerifyLevel result = level_result(level, state.size(), spacing, dt, steps, seconds_since(start), reference,
                                    shape_radius);
  result.second_error = 1.0 - moments(0) / moments(2);
  result.details = "moment ratio " + format("%.3f", moments(0) / moments(2)) + ", centre distance " +
                   format("%.4f", (first / first_mass - second / second_mass).norm()) + ", volume " +
                   format("%.4f", simulation.total_volume()) + " (2 N s^3 = " + format("%.4f", 2.0 * drop_volume) +
                   "), centre density / rho0 " + format("%.4f", centre_density) + ", rho0 " +
                   format("%.4f", material.rest_density);
  return result;
}

}  // namespace

std::vector<std::string> verification_problems() { return {"patch", "tension", "torsion", "cantilever", "hydrostatic", "coalescence", "modes"}; }

std::string verification_problem_help() {
  return "        patch       MLS gradient of a linear displacement on regular, jittered and\n"
         "                    surface particles against the exact gradient (round-off)\n"
         "        tension     uniaxial tension of a block at strain 1e-3: E and nu against the\n"
         "                    material's (E = 3, nu = 0.45), volume term off and on\n"
         "        torsion     period of the l = 2 torsional mode of a free elastic sphere\n"
         "                    against 2 pi a / (2.5011 c_s)\n"
         "        cantilever  tip deflection of a clamped 1 x 1 x 10 beam under its own weight\n"
         "                    against Euler-Bernoulli q L^4 / (8 E I)\n"
         "        hydrostatic pressure gradient of a fluid column settled in a closed box of\n"
         "                    boundary particles against rho g (gradient correction on)\n"
         "        coalescence two touching fluid drops merged by surface tension: radius of the\n"
         "                    merged drop's second moment against 2^(1/3) a, and its roundness\n"
         "        modes       zero-energy modes: torsion amplitude of a jittered sphere after\n"
         "                    30 periods, without and with hourglass control\n";
}

VerifyResult run_verification(const std::string& problem, int levels, int threads) {
  const std::vector<std::string> known = verification_problems();
  if (std::find(known.begin(), known.end(), problem) == known.end()) {
    std::string list;
    for (const std::string& name : known) list += (list.empty() ? "" : ", ") + name;
    throw fabcore::InputError("unknown verification problem '" + problem + "'; choose one of " + list);
  }
  if (levels < 1 || levels > 5) throw fabcore::InputError("--levels " + std::to_string(levels) + ": must lie in 1..5");
  if (threads < 0) throw fabcore::InputError("--threads must be >= 0");
  VerifyResult result;
  result.problem = problem;
  for (int level = 0; level < levels; ++level) {
    if (problem == "patch") {
      result.quantity = "max |grad u - G| / max |G| over all particles of the three sets";
      result.levels.push_back(patch_level(level, threads));
    } else if (problem == "tension") {
      result.quantity = "Young's modulus E (volume term off)";
      result.levels.push_back(tension_level(level, threads));
    } else if (problem == "torsion") {
      result.quantity = "period of the l = 2 torsional mode";
      result.levels.push_back(torsion_level(level, threads));
    } else if (problem == "modes") {
      result.quantity = "torsion amplitude after 30 periods / first period (jitter 0.25)";
      result.levels.push_back(modes_level(level, threads));
    } else if (problem == "coalescence") {
      result.quantity = "radius of the merged drop's shape (its second moment)";
      result.levels.push_back(coalescence_level(level, threads));
    } else if (problem == "hydrostatic") {
      result.quantity = "pressure gradient -dp/dy of the settled column";
      result.levels.push_back(hydrostatic_level(level, threads));
    } else {
      result.quantity = "tip deflection of the clamped beam";
      result.levels.push_back(cantilever_level(level, threads));
    }
  }
  const VerifyLevel& finest = result.levels.back();
  auto percent = [](double value) { return format("%.2f", 100.0 * value) + " %"; };
  auto verdict = [](bool met) { return std::string(met ? "met" : "MISSED"); };
  if (problem == "patch") {
    result.notes.push_back("the error is round-off: its growth with resolution follows the conditioning of the "
                           "moment matrices of the surface set (thinner caps), not a discretisation order");
    result.notes.push_back("target: error below 1e-10 (round-off): " + verdict(finest.error < 1e-10));
  } else if (problem == "tension") {
    const Material material = elastic_material(tension_young, tension_poisson, tension_volume_constant);
    // With the volume term, 1/2 k_v (det F - 1)^2 ~ 1/2 k_v tr(eps)^2 adds k_v to lambda.
    const double lambda = lame_lambda(material) + tension_volume_constant;
    const double mu = lame_mu(material);
    result.notes.push_back("rest volumes Sampled (v_i = m_i / density, the lattice cell), hourglass control off; the "
                           "engine default kernel volumes inflate the surface particles and stiffen the block");
    result.notes.push_back("a jittered block relaxes non-affinely through the soft modes of the nodal MLS integration "
                           "with the engine's 15 neighbours; 30 neighbours with hourglass control 1 stiffen it back");
    result.notes.push_back("volume term k_v = 1.4 adds k_v to lambda at small strain: expected effective E " +
                           format("%.4f", mu * (3.0 * lambda + 2.0 * mu) / (lambda + mu)) + ", nu " +
                           format("%.4f", lambda / (2.0 * (lambda + mu))));
    const double nu_error = finest.second_error;
    result.notes.push_back("target: E within 3 %, nu within 5 % (finest level: E error " + percent(finest.error) +
                           ", nu error " + percent(nu_error) + "): " + verdict(finest.error < 0.03 && nu_error < 0.05));
  } else if (problem == "cantilever") {
    // Timoshenko's shear deflection q L^2 / (2 kappa G A), kappa = 5/6, relative to Euler-Bernoulli.
    const double shear = 4.0 * cantilever_young * (1.0 / 12.0) /
                         (5.0 / 6.0 * lame_mu(elastic_material(cantilever_young, cantilever_poisson, 0.0)) *
                          cantilever_length * cantilever_length);
    result.notes.push_back("E = 3, nu = 0.45, volume term off, rho = 1, g = 2e-5, rest volumes Sampled, hourglass "
                           "control off; Timoshenko shear adds " + format("%.2f", 100.0 * shear) +
                           " % to the Euler-Bernoulli deflection");
    result.notes.push_back("the particle lattice has the second moment I (1 - 1/n^2) (n particles across) and the "
                           "one-sided MLS gradient of the surface particles sees the strain of their neighbourhood's "
                           "centroid: the beam is soft and converges from above");
    result.notes.push_back("target: tip deflection within 5 % (finest level: error " + percent(finest.error) +
                           "): " + verdict(finest.error < 0.05));
  } else if (problem == "hydrostatic") {
    result.notes.push_back("face-centred cubic lattice, k = 100, rho0 = 0.95, rho = 1, viscosity 0.01, E = 1e-4, "
                           "k_v = 0, g = 1, damping 0.1, neighbours 50, gradient correction on, settled for 3 time "
                           "units, the gradient averaged over the last 1; measured p = k (rho_i - rho0)");
    result.notes.push_back("without the gradient correction, SPH lattice sums give -dp/dy = " +
                           format("%.4f", plain_lattice_bias(std::sqrt(2.0))) +
                           " rho g at h = sqrt(2) a (the 50th neighbour, this problem's) at any resolution");
    result.notes.push_back("target: within 2 % (finest level: error " + percent(finest.error) +
                           "): " + verdict(finest.error < 0.02));
  } else if (problem == "coalescence") {
    result.notes.push_back("fluid model, k = 100, rho0 the drops' initial interior density, viscosity 0.3, "
                           "surface tension 0.75 (Akinci et al. 2013), E = 1e-4, k_v = 0, damping 0.01, no attraction, "
                           "10 time units; the drops start touching");
    result.notes.push_back("without surface tension the thesis' fluid keeps any shape its particles settle in; the "
                           "thesis attraction (a uniform pull of each drop toward the other's centre) flattens the "
                           "merged drop into a disc across the line of centres");
    const double ratio = 1.0 - finest.second_error;
    result.notes.push_back("target: radius within 3 % and round, moment ratio at least 0.9 (finest level: error " +
                           percent(finest.error) + ", moment ratio " + format("%.3f", ratio) +
                           "): " + verdict(finest.error < 0.03 && ratio >= 0.9));
  } else if (problem == "modes") {
    result.notes.push_back("E = 3, nu = 0.3, volume term off, kernel rest volumes, no damping; error = 1 - "
                           "amplitude ratio without hourglass control");
    result.notes.push_back("non-affine fraction: the part of the neighbours' relative velocities (15 nearest) that "
                           "no local affine field explains; zig-zag (zero-energy) motion raises it toward 1");
  } else {
    result.notes.push_back("omega a / c_s analytic " + format("%.4f", torsion_root()) +
                           " (E = 3, nu = 0.3, rho = 1, a = 1, volume term off); error and order: regular lattice "
                           "sphere (jitter 0) with rest volumes Sampled (the lattice cell, as tension and cantilever); "
                           "the engine default kernel volumes and the scene default jitter 0.25 in the details");
    result.notes.push_back("kernel rest volumes v_i = m_i / rho_i (the engine default) inflate the surface particles; "
                           "their period stays about 2 % short from 1 200 to 32 400 particles instead of converging");
    result.notes.push_back("on the jittered sphere the engine's 15 neighbours leave soft non-affine modes (the period "
                           "slows with resolution); 30 neighbours with hourglass control 1 remove them");
    result.notes.push_back("target: period within 5 % (finest level: error " + percent(finest.error) +
                           "): " + verdict(finest.error < 0.05));
  }
  return result;
}

double observed_order(const std::vector<VerifyLevel>& levels) {
  std::vector<double> x, y;
  for (const VerifyLevel& level : levels) {
    if (level.error > 0.0 && std::isfinite(level.error) && level.spacing > 0.0) {
      x.push_back(std::log(level.spacing));
      y.push_back(std::log(level.error));
    }
  }
  if (x.size() < 2) return std::numeric_limits<double>::quiet_NaN();
  return fitted_slope(x, y);
}

}  // namespace biofab
