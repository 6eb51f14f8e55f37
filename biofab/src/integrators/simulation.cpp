// Simulation: composes the force terms a scene asks for and advances them by symplectic
// Euler (thesis algorithms 1 and 2) or by backward Euler for the solid (implicit_internal.h), with
// NaN/Inf detection, a stable time step estimate and fixed-order diagnostics.
#include "biofab/simulation.h"

#include "biofab/forces.h"
#include "forces/fluid_internal.h"
#include "forces/interactions_internal.h"
#include "forces/solid_internal.h"
#include "integrators/implicit_internal.h"
#include "output/state_io.h"
#include "particles/rest_volumes_internal.h"

#include "fabcore/error.h"
#include "fabcore/stage_timer.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>

namespace biofab {

namespace {

using detail::Index;
using detail::Vectors;

enum Stage { Neighbours, Elasticity, Fluid, InteractionStage, Integrate, ImplicitSolve, StageCount };
constexpr std::array<const char*, StageCount> stage_names = {"neighbours",   "elasticity", "fluid",
                                                             "interactions", "integrate",  "implicit_solve"};
// The thesis' time step, the reference of Medium::damping.
constexpr double damping_reference_step = 0.01;

void require(bool condition, const std::string& field, const std::string& rule) {
  if (!condition) throw fabcore::InputError(field + ": " + rule);
}

bool finite_nonnegative(double value) { return std::isfinite(value) && value >= 0.0; }

void validate(const EngineSettings& settings) {
  require(settings.neighbours >= 4 && settings.neighbours <= 1000, "engine.neighbours",
          "must lie between 4 and 1000 (the thesis uses 15)");
  require(finite_nonnegative(settings.hourglass_control), "engine.hourglass_control",
          "must be a finite number >= 0 (0 = off)");
  require(settings.mls_order == 1 || settings.mls_order == 2, "engine.mls_order",
          "must be 1 (the linear fit of Müller et al. 2004) or 2 (quadratic)");
  require(settings.integrator == Integrator::Explicit || settings.integrator == Integrator::Implicit,
          "engine.integrator", "must be \"explicit\" or \"implicit\"");
  require(settings.newton_iterations >= 1 && settings.newton_iterations <= 100, "engine.newton_iterations",
          "must lie between 1 and 100 (1 = linearised backward Euler)");
  require(settings.threads >= 0, "engine.threads", "must be >= 0 (0 = the OpenMP default)");
  require(settings.gravity.allFinite(), "engine.gravity", "must be finite");
  validate(settings.medium);
  validate(settings.interactions);
}

// "<quantity> of particle <i> is <value> at step <n> (time <t>)<advice>", the message of
// every numerical failure of a step.
[[noreturn]] void fail(const char* quantity, std::size_t particle, double value, std::size_t step, double time,
                       const char* advice) {
  std::ostringstream text;
  text << quantity << " of particle " << particle << " is " << value << " at step " << step << " (time " << time
       << ")" << advice;
  throw fabcore::NumericalError(text.str());
}

// The first coordinate of `value` that is not finite (its first one if all are).
double first_non_finite(const Eigen::Vector3d& value) {
  for (int k = 0; k < 3; ++k) {
    if (!std::isfinite(value(k))) return value(k);
  }
  return value(0);
}

// A particle displaced by more than this many times the scene size (the diagonal of the
// rest positions' bounding box, at least the largest support radius) has diverged.
constexpr double divergence_factor = 1e12;

constexpr const char* lower_the_step = "; lower the time step (stable_time_step(), \"dt\": \"auto\") or the stiffness";

}  // namespace

// Which part of the solid a force evaluation includes: all of it, or (implicit integrator,
// which takes the elastic, volume and hourglass terms itself) none.
enum class SolidTerms { Include, Leave };

struct Simulation::State {
  ParticleSystem particles;
  EngineSettings settings;
  int threads = 1;
  double time = 0.0;
  std::size_t steps = 0;
  detail::SolidElasticity solid;
  double largest_support = 0.0;
  std::vector<double> diagnostic_volumes;  // rest volumes scaled to the sampled volume
  double pair_radius = 0.0;  // search radius of the per-step pairs between spheroids, 0 = none needed
  double pair_skin = 0.0;     // the pairs' Verlet skin (neighbours_internal.h)
  detail::NeighbourTable verlet_list;  // the pairs within the ranges and the skin at search_positions
  Vectors search_positions;           // where verlet_list was searched (empty: not yet)
  detail::NeighbourTable pairs;       // those within the ranges at the current positions
  bool pairs_current = false;         // `pairs` are those at the current positions
  std::vector<double> fluid_density;
  detail::AdhesionLinks links;
  detail::InteractionParticles known;  // volumes, radii and moduli of the interactions between spheroids
  std::vector<double> contact_depth;   // scratch of the contact term
  Vectors forces;
  Vectors saved_positions, saved_velocities;  // at the start of the current step
  double divergence_bound = 0.0;               // largest displacement before a step fails
  double largest_acceleration = 0.0;
  std::array<double, StageCount> seconds{};
  detail::ImplicitSystem implicit;  // built on first use
  std::size_t newton_iterations = 0;
  std::size_t projected_particles = 0;

  bool fluid() const { return settings.model == Model::Fluid; }
  bool implicit_solid() const { return settings.integrator == Integrator::Implicit; }
  // Contact acts in the solid model; the fluid's pressure already acts between spheroids.
  bool contact() const { return settings.interactions.contact.has_value() && !fluid(); }
  // The search radius of the conservative terms between spheroids (0: none).
  double conservative_radius() const {
    double radius = contact() ? largest_support : 0.0;
    if (settings.interactions.lennard_jones) radius = std::max(radius, settings.interactions.lennard_jones->cutoff);
    return radius;
  }
  double& stage(Stage which) { return seconds[which]; }

  // The phases of a step, in order (Simulation::step).
  void find_step_pairs();
  void compute_forces();
  void check_forces();
  void integrate_velocities(double dt);
  void collide();
  void move(double dt);
  void check_motion();

  // The conservative terms: the elastic-plastic solid (unless left out), contact,
  // Lennard-Jones and adhesion, added to *out_forces when not null; returns their energy
  // with Energy::Sum.
  double conservative(const Vectors& positions, const detail::NeighbourTable& pair_table, Vectors* out_forces,
                      detail::Energy energy, detail::Plasticity plasticity, SolidTerms solid_terms_wanted) {
    double total = solid_terms_wanted == SolidTerms::Include ? solid_terms(positions, plasticity, out_forces, energy)
                                                             : 0.0;
    fabcore::StageTimer timer(stage(InteractionStage));
    const Interactions& terms = settings.interactions;
    if (contact()) {
      total += detail::add_contact(*terms.contact, particles, known, positions, pair_table, threads, out_forces, energy,
                                   contact_depth);
    }
    if (terms.lennard_jones) {
      total += detail::add_lennard_jones(*terms.lennard_jones, particles, known, positions, pair_table, threads,
                                         out_forces, energy);
    }
    if (terms.adhesion) total += links.add_forces(positions, threads, out_forces, energy);
    return total;
  }

  // The elastic, volume and hourglass energy (with Energy::Sum) and forces (added to
  // out_forces when not null), in a fixed order.
  double solid_terms(const Vectors& positions, detail::Plasticity plasticity, Vectors* out_forces,
                     detail::Energy energy) {
    std::vector<double> energies;
    {
      fabcore::StageTimer timer(stage(Elasticity));
      solid.compute_stresses(positions, plasticity, threads, energy == detail::Energy::Sum ? &energies : nullptr);
      if (out_forces != nullptr) solid.add_forces(*out_forces, threads);
    }
    double total = 0.0;
    for (double e : energies) total += e;
    return total;
  }

  // Assembles the stiffness at `positions`, failing the step on a non-finite one.
  void assemble_stiffness(const Vectors& positions) {
    if (!implicit.built()) implicit.build(solid);
    const detail::ImplicitSystem::Assembly assembly = implicit.assemble(solid, positions, threads);
    if (assembly.non_finite >= 0) {
      fail("stiffness", static_cast<std::size_t>(assembly.non_finite), std::numeric_limits<double>::quiet_NaN(),
           steps, time, lower_the_step);
    }
    projected_particles = assembly.projected;
  }

  void implicit_velocities(double dt, const Vectors& explicit_forces);

  // The step's pairs at the current positions (neighbours_internal.h), found once: the
  // diagnostics of a frame and the next step share them. They are taken from a list
  // searched with a skin, which lasts until a particle has moved half the skin since. The
  // fluid's terms act within and between spheroids, its pairs within one ending where its
  // kernels do; the interactions act between spheroids only.
  const detail::NeighbourTable& current_pairs() {
    if (pairs_current) return pairs;
    if (pair_radius > 0.0) {
      fabcore::StageTimer timer(stage(Neighbours));
      if (!within_skin()) search_pairs(particles.positions);
      pairs = detail::within_ranges(verlet_list, particles.positions, particles.spheroid, same_radius(), pair_radius,
                                    threads, supports(), detail::SameRule::MeanSupport);
    } else {
      pairs = detail::NeighbourTable{std::vector<Index>(particles.size() + 1, 0), {}};
    }
    pairs_current = true;
    return pairs;
  }

  double same_radius() const { return fluid() ? largest_support : 0.0; }
  const std::vector<double>* supports() const { return fluid() ? &solid.support_radii() : nullptr; }
  void search_pairs(const Vectors& at) {
    verlet_list = detail::find_pairs(at, particles.spheroid, particles.num_spheroids(), same_radius(), pair_radius,
                                     threads, supports(), detail::SameRule::MeanSupport, pair_skin);
    search_positions = at;
  }

  // No particle has moved more than half the skin since the search (false for non-finite
  // positions, which a search leaves out).
  bool within_skin() const {
    if (search_positions.size() != particles.size()) return false;
    const double limit = 0.25 * pair_skin * pair_skin;
    const auto n = static_cast<std::int64_t>(particles.size());
    bool within = true;
#pragma omp parallel for schedule(static) num_threads(threads) reduction(&& : within)
    for (std::int64_t q = 0; q < n; ++q) {
      const auto i = static_cast<std::size_t>(q);
      within = within && (particles.positions[i] - search_positions[i]).squaredNorm() <= limit;
    }
    return within;
  }

  std::vector<double> current_fluid_density() {
    std::vector<double> densities;
    detail::fluid_densities(particles, solid.support_radii(), current_pairs(), threads, densities);
    return densities;
  }
};

// Newton iterations on the incremental potential of backward Euler (simulation.h,
// EngineSettings::integrator), the first from x_n being the linearised step of Baraff &
// Witkin 1998. Positions stay as they are; velocities become (x - x_n) / dt.
void Simulation::State::implicit_velocities(double dt, const Vectors& explicit_forces) {
  ParticleSystem& p = particles;
  const std::size_t n = p.size();
  const Vectors& start_positions = p.positions;
  const double resistance = settings.medium.resistance;
  const double dt2 = dt * dt;
  Vectors external(n);
  for (std::size_t i = 0; i < n; ++i) external[i] = explicit_forces[i] + p.masses[i] * settings.gravity;
  // The incremental potential at y, and into *forces (unless null) the solid's forces there.
  auto potential = [&](const Vectors& y, Vectors* forces) {
    if (forces != nullptr) forces->assign(n, Eigen::Vector3d::Zero());
    const double energy = solid_terms(y, detail::Plasticity::Hold, forces, detail::Energy::Sum);
    double inertia = 0.0, drag = 0.0, work = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d displacement = y[i] - start_positions[i];
      inertia += p.masses[i] * (displacement - dt * p.velocities[i]).squaredNorm();
      drag += displacement.squaredNorm();
      work += external[i].dot(displacement);
    }
    return inertia / (2.0 * dt2) + resistance * drag / (2.0 * dt) - work + energy;
  };
  Vectors x = start_positions, trial(n), forces, trial_forces;
  double value = potential(x, &forces);
  const double tolerance = 1e-9 * largest_support;
  Eigen::VectorXd rhs(3 * static_cast<Eigen::Index>(n));
  for (int iteration = 0; iteration < settings.newton_iterations; ++iteration) {
    fabcore::StageTimer solve_timer(stage(ImplicitSolve));
    assemble_stiffness(x);
    // rhs = -dt^2 grad: the Newton step solves (M + dt r + dt^2 K) dx = rhs.
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d displacement = x[i] - start_positions[i];
      const Eigen::Vector3d gradient = p.masses[i] / dt2 * (displacement - dt * p.velocities[i]) +
                                       resistance / dt * displacement - external[i] - forces[i];
      if (!gradient.allFinite()) {
        const bool velocity = !p.velocities[i].allFinite();
        fail(velocity ? "velocity" : "force", i, first_non_finite(velocity ? p.velocities[i] : gradient), steps,
             time, lower_the_step);
      }
      rhs.segment<3>(3 * static_cast<Eigen::Index>(i)) = -dt2 * gradient;
    }
    try {
      implicit.factorise(p.masses, dt, resistance);
    } catch (const fabcore::NumericalError& error) {
      std::ostringstream text;
      text << "implicit system M + dt^2 K is not positive definite at particle "
           << detail::ImplicitSystem::particle_of_column(implicit.failed_column()) << " at step " << steps
           << " (time " << time << "): " << error.what() << lower_the_step;
      throw fabcore::NumericalError(text.str());
    }
    const Eigen::VectorXd change = implicit.solve(rhs);
    solve_timer.stop();
    ++newton_iterations;
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d delta = change.segment<3>(3 * static_cast<Eigen::Index>(i));
      if (!delta.allFinite()) fail("implicit position change", i, first_non_finite(delta), steps, time, lower_the_step);
    }
    // Backtracking (Armijo) on the incremental potential; the slope grad . dx is negative
    // because the matrix is positive definite.
    const double slope = -rhs.dot(change) / dt2;
    double step_length = 1.0;
    bool accepted = false;
    double trial_value = value;
    // The last iteration's forces are not used: its trials need the energy only.
    Vectors* const trial_forces_wanted = iteration + 1 < settings.newton_iterations ? &trial_forces : nullptr;
    for (int halving = 0; halving < 30 && !accepted; ++halving) {
      if (halving > 0) step_length *= 0.5;
      for (std::size_t i = 0; i < n; ++i) {
        trial[i] = x[i] + step_length * change.segment<3>(3 * static_cast<Eigen::Index>(i));
      }
      trial_value = potential(trial, trial_forces_wanted);
      const double round_off = 1e-12 * (std::abs(value) + std::abs(trial_value));
      accepted = trial_value <= value + 1e-4 * step_length * slope + round_off;
    }
    // Without a decrease x_n (or the last iterate) is a minimum to round-off: the first
    // iteration then takes the full linearised step, later ones stop.
    if (!accepted) {
      if (iteration > 0) break;
      step_length = 1.0;
      for (std::size_t i = 0; i < n; ++i) trial[i] = x[i] + change.segment<3>(3 * static_cast<Eigen::Index>(i));
      trial_value = potential(trial, trial_forces_wanted);
    }
    x.swap(trial);
    forces.swap(trial_forces);
    value = trial_value;
    double largest = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      largest = std::max(largest, step_length * change.segment<3>(3 * static_cast<Eigen::Index>(i)).norm());
    }
    if (largest <= tolerance) break;
  }
  for (std::size_t i = 0; i < n; ++i) p.velocities[i] = (x[i] - start_positions[i]) / dt;
}

Simulation::Simulation(ParticleSystem particles, EngineSettings settings) : state_(std::make_unique<State>()) {
  validate(settings);
  particles.validate_and_complete();
  State& s = *state_;
  s.particles = std::move(particles);
  s.settings = std::move(settings);
  // Small scenes (the thesis uses about 100 particles per spheroid) run faster on one
  // thread than with a fork and join per loop; results are the same either way.
  constexpr std::size_t parallel_from = 2000;
  s.threads = s.settings.threads > 0 ? s.settings.threads
              : s.particles.size() >= parallel_from ? std::max(1, omp_get_max_threads())
                                                    : 1;
  s.solid.build(s.particles, s.settings.neighbours, s.settings.rest_volumes, s.settings.hourglass_control,
                s.settings.mls_order);
  s.particles.rest_volumes = s.solid.rest_volumes();
  s.diagnostic_volumes = detail::scaled_to_sampled_volume(s.particles, s.particles.rest_volumes);
  for (double h : s.solid.support_radii()) s.largest_support = std::max(s.largest_support, h);
  {
    Eigen::Vector3d low = s.particles.rest_positions.front(), high = low;
    for (const Eigen::Vector3d& x : s.particles.rest_positions) {
      low = low.cwiseMin(x);
      high = high.cwiseMax(x);
    }
    s.divergence_bound = divergence_factor * std::max((high - low).norm(), s.largest_support);
  }
  const Interactions& terms = s.settings.interactions;
  s.known = detail::InteractionParticles(s.particles, s.solid.support_radii());
  const double largest_radius =
      s.known.radii.empty() ? 0.0 : *std::max_element(s.known.radii.begin(), s.known.radii.end());
  s.pair_radius = s.conservative_radius();
  if (s.fluid()) s.pair_radius = std::max(s.pair_radius, s.largest_support);
  if (terms.adhesion) s.pair_radius = std::max(s.pair_radius, 2.0 * largest_radius);
  if (terms.elastic_collisions) s.pair_radius = std::max(s.pair_radius, largest_radius);
  {
    // The shortest search range: the smallest support within a fluid spheroid, else the
    // range between spheroids.
    double shortest = s.pair_radius;
    if (s.fluid()) {
      for (double h : s.solid.support_radii()) shortest = std::min(shortest, h);
    }
    s.pair_skin = detail::pair_skin_fraction * shortest;
  }
  s.forces.assign(s.particles.size(), Eigen::Vector3d::Zero());
}

Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

// A step in its phases: the pairs at the current positions, the forces, their check,
// the new velocities (symplectic kick or backward Euler), the collisions, damping and the
// move, and the check of the motion. A failed check leaves the step's start.
void Simulation::step(double dt) {
  if (!(std::isfinite(dt) && dt > 0.0)) throw fabcore::InputError("time step: must be a finite number > 0");
  State& s = *state_;
  s.find_step_pairs();
  s.compute_forces();
  s.check_forces();
  s.integrate_velocities(dt);
  s.collide();
  s.move(dt);
  s.check_motion();
  s.time += dt;
  ++s.steps;
}

void Simulation::State::find_step_pairs() { current_pairs(); }

// The forces at the step's start: implicitly the solid is left out (the Newton step takes
// it), so `forces` holds the explicit terms only.
void Simulation::State::compute_forces() {
  const ParticleSystem& p = particles;
  const std::size_t n = p.size();
  const bool implicit_step = implicit_solid();
  forces.assign(n, Eigen::Vector3d::Zero());
  conservative(p.positions, pairs, &forces, detail::Energy::Skip,
               implicit_step ? detail::Plasticity::Hold : detail::Plasticity::Flow,
               implicit_step ? SolidTerms::Leave : SolidTerms::Include);
  if (fluid()) {
    fabcore::StageTimer timer(stage(Fluid));
    detail::fluid_densities(p, solid.support_radii(), pairs, threads, fluid_density);
    for (std::size_t i = 0; i < n; ++i) {
      const double density = fluid_density[i];
      if (!(std::isfinite(density) && density > 0.0)) fail("density", i, density, steps, time, lower_the_step);
      const Material& material = p.materials[p.spheroid[i]];
      const double pressure = material.stiffness * (density - material.rest_density);
      if (!std::isfinite(pressure / (density * density))) fail("pressure", i, pressure, steps, time, lower_the_step);
    }
    Vectors normals;
    if (detail::has_surface_tension(p)) normals = detail::surface_normals(p, solid.support_radii(), pairs, fluid_density, threads);
    detail::add_fluid_forces(p, solid.support_radii(), pairs, fluid_density, settings.gradient_correction,
                             normals.empty() ? nullptr : &normals, threads, forces);
  }
  fabcore::StageTimer timer(stage(InteractionStage));
  const Interactions& terms = settings.interactions;
  if (terms.attraction) detail::add_attraction(*terms.attraction, p, known, forces);
  if (terms.adhesion) links.update(*terms.adhesion, p, known, pairs);
}

void Simulation::State::check_forces() {
  fabcore::StageTimer timer(stage(Integrate));
  for (std::size_t i = 0; i < forces.size(); ++i) {
    if (!forces[i].allFinite()) fail("force", i, first_non_finite(forces[i]), steps, time, lower_the_step);
  }
  // Kept so that a failed step leaves the (finite) positions and velocities it started from.
  saved_positions = particles.positions;
  saved_velocities = particles.velocities;
}

void Simulation::State::integrate_velocities(double dt) {
  ParticleSystem& p = particles;
  if (implicit_solid()) {
    // Writes the velocities only once it has succeeded, so a failure leaves the step's start.
    implicit_velocities(dt, forces);
    // Plastic flow from the strain at the start of the step, as in the explicit scheme.
    fabcore::StageTimer timer(stage(Elasticity));
    solid.flow_plasticity(p.positions, threads);
  } else {
    fabcore::StageTimer timer(stage(Integrate));
    const Medium& medium = settings.medium;
    const auto count = static_cast<std::int64_t>(p.size());
#pragma omp parallel for schedule(static) num_threads(threads)
    for (std::int64_t q = 0; q < count; ++q) {
      const auto i = static_cast<std::size_t>(q);
      const Eigen::Vector3d acceleration = forces[i] / p.masses[i] + settings.gravity;
      p.velocities[i] += dt * acceleration;
      if (medium.resistance > 0.0) p.velocities[i] /= 1.0 + dt * medium.resistance / p.masses[i];
    }
  }
  fabcore::StageTimer timer(stage(Integrate));
  // Implicitly, the acceleration of the explicit terms alone (stable_time_step()).
  double largest = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    largest = std::max(largest, (forces[i] / p.masses[i] + settings.gravity).norm());
  }
  largest_acceleration = largest;
}

void Simulation::State::collide() {
  fabcore::StageTimer timer(stage(Integrate));
  const Interactions& terms = settings.interactions;
  if (terms.elastic_collisions) detail::apply_collisions(*terms.elastic_collisions, particles, known, pairs, threads);
}

void Simulation::State::move(double dt) {
  fabcore::StageTimer timer(stage(Integrate));
  ParticleSystem& p = particles;
  const Medium& medium = settings.medium;
  const double keep = medium.damping > 0.0 ? std::pow(1.0 - medium.damping, dt / damping_reference_step) : 1.0;
  const auto count = static_cast<std::int64_t>(p.size());
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::int64_t q = 0; q < count; ++q) {
    const auto i = static_cast<std::size_t>(q);
    p.velocities[i] *= keep;
    p.positions[i] += dt * p.velocities[i];
  }
  pairs_current = false;
}

void Simulation::State::check_motion() {
  fabcore::StageTimer timer(stage(Integrate));
  ParticleSystem& p = particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const bool velocity_finite = p.velocities[i].allFinite();
    const bool position_finite = p.positions[i].allFinite();
    // A finite but absurd displacement has diverged as well: the next deformation gradients
    // and densities would overflow, so the run stops while everything derived is finite.
    const double displacement = position_finite ? (p.positions[i] - p.rest_positions[i]).norm() : 0.0;
    if (velocity_finite && position_finite && displacement <= divergence_bound) continue;
    const double value = !velocity_finite ? first_non_finite(p.velocities[i])
                         : !position_finite ? first_non_finite(p.positions[i])
                                            : p.positions[i].cwiseAbs().maxCoeff();
    p.positions.swap(saved_positions);
    p.velocities.swap(saved_velocities);
    if (velocity_finite && position_finite) {
      std::ostringstream advice;
      advice << ", " << displacement << " from its rest position (more than " << divergence_factor
             << " times the scene size): the run diverged" << lower_the_step;
      fail("position", i, value, steps, time, advice.str().c_str());
    }
    fail(velocity_finite ? "position" : "velocity", i, value, steps, time, lower_the_step);
  }
}

std::size_t Simulation::advance(double duration, double max_dt, double safety, StepRange* range) {
  if (!(std::isfinite(duration) && duration >= 0.0)) throw fabcore::InputError("duration: must be a finite number >= 0");
  if (!(std::isfinite(max_dt) && max_dt > 0.0)) throw fabcore::InputError("max_dt: must be a finite number > 0");
  if (!(std::isfinite(safety) && safety > 0.0)) throw fabcore::InputError("safety: must be a finite number > 0");
  std::size_t taken = 0;
  double remaining = duration;
  while (remaining > 1e-12 * duration) {
    const double stable = stable_time_step();
    if (!(stable > 0.0)) {  // 0 or NaN: sub-stepping cannot proceed
      std::ostringstream text;
      text << "stable time step is " << stable << " at step " << state_->steps << " (time " << state_->time
           << "): the state has diverged";
      throw fabcore::NumericalError(text.str());
    }
    const double limit = std::min(max_dt, safety * stable);
    // Equal sub-steps over what is left, so the last one is not a sliver.
    const double pieces = std::ceil(remaining / limit * (1.0 - 1e-12));
    const double dt = remaining / std::max(1.0, pieces);
    step(dt);
    if (range != nullptr) {
      range->smallest = std::min(range->smallest, dt);
      range->largest = std::max(range->largest, dt);
      range->largest_over_stable = std::max(range->largest_over_stable, dt / stable);
    }
    remaining -= dt;
    ++taken;
  }
  return taken;
}

double Simulation::time() const { return state_->time; }
std::size_t Simulation::steps() const { return state_->steps; }
int Simulation::threads() const { return state_->threads; }
const ParticleSystem& Simulation::particles() const { return state_->particles; }
const EngineSettings& Simulation::settings() const { return state_->settings; }

std::string Simulation::save_state() const {
  const State& st = *state_;
  detail::StateWriter out;
  out.put(static_cast<std::uint64_t>(st.particles.size()));
  out.put(st.time);
  out.put(static_cast<std::uint64_t>(st.steps));
  out.put(st.largest_acceleration);
  out.put(st.particles.positions);
  out.put(st.particles.velocities);
  out.put(st.forces);
  out.put(st.fluid_density);
  out.put(st.solid.plastic_strains());
  out.put(st.solid.inverse_stretches());
  const auto& links = st.links.links();
  out.put(static_cast<std::uint64_t>(links.size()));
  for (const detail::AdhesionLinks::Link& link : links) {
    out.put(link.first);
    out.put(link.second);
    out.put(link.rest_length);
    out.put(link.stiffness);
  }
  // Where the pairs were searched: the resumed run rebuilds the same list and reuses it
  // exactly as long as the uninterrupted one does.
  out.put(st.search_positions);
  return out.bytes();
}

void Simulation::restore_state(const std::string& bytes, const std::string& source) {
  State& st = *state_;
  detail::StateReader in(bytes, source);
  const std::size_t n = st.particles.size();
  if (in.get<std::uint64_t>() != n) in.fail("another particle count than the scene's");
  const double time = in.get<double>();
  const auto steps = in.get<std::uint64_t>();
  const double largest_acceleration = in.get<double>();
  Vectors positions, velocities, forces;
  std::vector<double> fluid_density;
  std::vector<Eigen::Matrix3d> plastic, inverse;
  in.get(positions);
  in.get(velocities);
  in.get(forces);
  in.get(fluid_density);
  in.get(plastic);
  in.get(inverse);
  if (positions.size() != n || velocities.size() != n || plastic.size() != st.solid.plastic_strains().size() ||
      inverse.size() != plastic.size() || (forces.size() != n && !forces.empty()) ||
      (fluid_density.size() != n && !fluid_density.empty()))
    in.fail("per-particle fields of another size than the scene's");
  std::vector<detail::AdhesionLinks::Link> links(in.count(2 * sizeof(detail::Index) + 2 * sizeof(double)));
  for (detail::AdhesionLinks::Link& link : links) {
    link.first = in.get<detail::Index>();
    link.second = in.get<detail::Index>();
    link.rest_length = in.get<double>();
    link.stiffness = in.get<double>();
    if (link.first >= n || link.second >= n) in.fail("an adhesion link to a particle the scene does not have");
  }
  Vectors search_positions;
  in.get(search_positions);
  if (search_positions.size() != n && !search_positions.empty()) in.fail("pair search positions of another size");
  if (!in.at_end()) in.fail("bytes after the engine's state");
  st.time = time;
  st.steps = static_cast<std::size_t>(steps);
  st.largest_acceleration = largest_acceleration;
  st.particles.positions = std::move(positions);
  st.pairs_current = false;
  st.particles.velocities = std::move(velocities);
  st.forces = std::move(forces);
  st.fluid_density = std::move(fluid_density);
  st.solid.restore_plastic(std::move(plastic), std::move(inverse));
  st.links.restore(std::move(links), n);
  st.search_positions.clear();
  if (!search_positions.empty() && st.pair_radius > 0.0) {
    fabcore::StageTimer timer(st.stage(Neighbours));
    st.search_pairs(search_positions);
  }
}

void Simulation::set_positions(const std::vector<Eigen::Vector3d>& positions) {
  if (positions.size() != state_->particles.size()) {
    throw fabcore::InputError("set_positions: needs one position per particle");
  }
  state_->particles.positions = positions;
  state_->pairs_current = false;
}

void Simulation::set_velocities(const std::vector<Eigen::Vector3d>& velocities) {
  if (velocities.size() != state_->particles.size()) {
    throw fabcore::InputError("set_velocities: needs one velocity per particle");
  }
  state_->particles.velocities = velocities;
}

double Simulation::stable_time_step() const {
  const State& s = *state_;
  const ParticleSystem& p = s.particles;
  double fastest = 0.0;
  for (const Eigen::Vector3d& v : p.velocities) fastest = std::max(fastest, v.norm());
  double limit = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Material& material = p.materials[p.spheroid[i]];
    const double smoothing = 0.5 * s.solid.support_radii()[i];
    double speed = s.implicit_solid() ? 0.0 : pressure_wave_speed(material);
    if (s.fluid()) {
      speed = std::max(speed, std::sqrt(material.stiffness));
      const double kinematic = material.viscosity / material.rest_density;
      if (kinematic > 0.0) limit = std::min(limit, 0.125 * smoothing * smoothing / kinematic);
      // Capillary waves (Brackbill et al. 1992): dt < sqrt(rho h^3 / (2 pi sigma)).
      if (material.surface_tension > 0.0) {
        limit = std::min(limit, std::sqrt(material.rest_density * smoothing * smoothing * smoothing /
                                          (2.0 * pi * material.surface_tension)));
      }
    }
    if (speed + fastest > 0.0) limit = std::min(limit, 0.25 * smoothing / (speed + fastest));
    if (s.largest_acceleration > 0.0) limit = std::min(limit, 0.25 * std::sqrt(smoothing / s.largest_acceleration));
  }
  // The hourglass penalty's particle-scale modes: symplectic Euler is stable below 2 / omega,
  // taken with a factor 2 to spare (the bound on omega is itself above the true frequency).
  if (!s.implicit_solid() && s.solid.hourglass_frequency() > 0.0) {
    limit = std::min(limit, 1.0 / s.solid.hourglass_frequency());
  }
  if (s.implicit_solid()) {
    // The explicit pair springs: Lennard-Jones at its steepest (its curvature just outside
    // the flat core, 36 2^(2/3) epsilon / sigma^2 per volume squared, between the largest
    // particle volumes) and the stiffest adhesion link, between two particles of the smallest
    // mass (reduced mass m / 2): a quarter of symplectic Euler's 2 / omega.
    const Interactions& terms = s.settings.interactions;
    double spring = 0.0;
    if (terms.lennard_jones && !s.known.volumes.empty()) {
      const LennardJones& lj = *terms.lennard_jones;
      const double volume = *std::max_element(s.known.volumes.begin(), s.known.volumes.end());
      spring = std::max(spring, volume * volume * 36.0 * std::pow(2.0, 2.0 / 3.0) * lj.epsilon / (lj.sigma * lj.sigma));
    }
    if (terms.adhesion) spring = std::max(spring, s.links.largest_stiffness());
    if (spring > 0.0 && !p.masses.empty()) {
      const double lightest = *std::min_element(p.masses.begin(), p.masses.end());
      limit = std::min(limit, 0.5 / std::sqrt(2.0 * spring / lightest));
    }
  }
  return limit;
}

double Simulation::kinetic_energy() const {
  const ParticleSystem& p = state_->particles;
  double energy = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) energy += 0.5 * p.masses[i] * p.velocities[i].squaredNorm();
  return energy;
}

std::vector<double> Simulation::volume_ratios() const {
  const State& s = *state_;
  std::vector<double> ratios(s.particles.size());
  for (std::size_t i = 0; i < ratios.size(); ++i) {
    ratios[i] = s.solid.deformation_gradient(i, s.particles.positions).determinant();
  }
  return ratios;
}

std::vector<Eigen::Matrix3d> Simulation::deformation_gradients() const {
  const State& s = *state_;
  std::vector<Eigen::Matrix3d> gradients(s.particles.size());
  for (std::size_t i = 0; i < gradients.size(); ++i) {
    gradients[i] = s.solid.deformation_gradient(i, s.particles.positions);
  }
  return gradients;
}

std::vector<double> Simulation::particle_densities() const {
  State& s = *state_;
  if (s.fluid()) return s.current_fluid_density();
  std::vector<double> densities = volume_ratios();
  for (std::size_t i = 0; i < densities.size(); ++i) {
    densities[i] = s.particles.masses[i] / (s.diagnostic_volumes[i] * std::abs(densities[i]));
  }
  return densities;
}

double Simulation::total_volume() const {
  State& s = *state_;
  double volume = 0.0;
  if (s.fluid()) {
    const std::vector<double> densities = s.current_fluid_density();
    for (std::size_t i = 0; i < densities.size(); ++i) volume += s.particles.masses[i] / densities[i];
    return volume;
  }
  const std::vector<double> ratios = volume_ratios();
  for (std::size_t i = 0; i < ratios.size(); ++i) volume += s.diagnostic_volumes[i] * std::abs(ratios[i]);
  return volume;
}

double Simulation::mean_density() const {
  const ParticleSystem& p = state_->particles;
  double mass = 0.0;
  for (double m : p.masses) mass += m;
  return mass / total_volume();
}

Eigen::Vector3d Simulation::linear_momentum() const {
  const ParticleSystem& p = state_->particles;
  Eigen::Vector3d momentum = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < p.size(); ++i) momentum += p.masses[i] * p.velocities[i];
  return momentum;
}

Eigen::Vector3d Simulation::angular_momentum() const {
  const ParticleSystem& p = state_->particles;
  Eigen::Vector3d momentum = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < p.size(); ++i) momentum += p.masses[i] * p.positions[i].cross(p.velocities[i]);
  return momentum;
}

std::vector<std::pair<std::string, double>> Simulation::stage_seconds() const {
  std::vector<std::pair<std::string, double>> result;
  for (std::size_t k = 0; k < StageCount; ++k) result.emplace_back(stage_names[k], state_->seconds[k]);
  return result;
}

const std::vector<double>& Simulation::support_radii() const { return state_->solid.support_radii(); }

std::vector<double> Simulation::plastic_strain_norms() const {
  const auto& strains = state_->solid.plastic_strains();
  std::vector<double> norms(strains.size());
  for (std::size_t i = 0; i < norms.size(); ++i) norms[i] = strains[i].norm();
  return norms;
}

std::size_t Simulation::adhesion_links() const { return state_->links.size(); }
std::size_t Simulation::ill_conditioned_particles() const { return state_->solid.ill_conditioned(); }

double Simulation::potential_energy() const {
  State& s = *state_;
  const Vectors& x = s.particles.positions;
  const detail::NeighbourTable& table = s.current_pairs();  // within every conservative term's range
  return s.conservative(x, table, nullptr, detail::Energy::Sum, detail::Plasticity::Hold, SolidTerms::Include);
}

std::vector<Eigen::Vector3d> Simulation::stiffness_product(const std::vector<Eigen::Vector3d>& direction) const {
  State& s = *state_;
  const std::size_t n = s.particles.size();
  if (direction.size() != n) throw fabcore::InputError("stiffness_product: needs one vector per particle");
  s.assemble_stiffness(s.particles.positions);
  Eigen::VectorXd stacked(3 * static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) stacked.segment<3>(3 * static_cast<Eigen::Index>(i)) = direction[i];
  const Eigen::VectorXd product = s.implicit.multiply_stiffness(stacked);
  std::vector<Eigen::Vector3d> result(n);
  for (std::size_t i = 0; i < n; ++i) result[i] = product.segment<3>(3 * static_cast<Eigen::Index>(i));
  return result;
}

Simulation::ImplicitStatistics Simulation::implicit_statistics() const {
  const State& s = *state_;
  ImplicitStatistics result;
  if (!s.implicit.built()) return result;
  result.analyses = static_cast<std::size_t>(s.implicit.analyses());
  result.factorisations = s.implicit.factorisations();
  result.refactorisations = static_cast<std::size_t>(s.implicit.refactorisations());
  result.newton_iterations = s.newton_iterations;
  result.projected_particles = s.projected_particles;
  return result;
}

std::vector<Eigen::Vector3d> Simulation::conservative_forces() const {
  State& s = *state_;
  const Vectors& x = s.particles.positions;
  const detail::NeighbourTable& table = s.current_pairs();  // within every conservative term's range
  Vectors forces(x.size(), Eigen::Vector3d::Zero());
  s.conservative(x, table, &forces, detail::Energy::Skip, detail::Plasticity::Hold, SolidTerms::Include);
  return forces;
}

}  // namespace biofab
