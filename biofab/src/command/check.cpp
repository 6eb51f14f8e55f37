// `biofab check`: a scene's particles, interactions and stable time step, without a step;
// and the scene checks `run` shares (command_internal.h).
#include "biofab/command.h"

#include "biofab/surfaces.h"
#include "command/command_internal.h"
#include "output/text_format.h"
#include "particles/neighbours_internal.h"

#include "fabcore/constants.h"
#include "fabcore/memory.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace biofab {

namespace detail {

std::string time_step_excess(const Scene& scene, double stable) {
  if (scene.time.automatic || scene.time.dt <= stable) return {};
  return "time.dt = " + format("%g", scene.time.dt) + " exceeds the stable time step " + format("%.4g", stable) +
         " (the smallest of the P-wave, viscous and force limits, stable_time_step() in simulation.h) estimated "
         "at the start: the explicit run may diverge; use \"dt\": \"auto\" (sub-steps within each frame) or at "
         "most " + format("%.3g", stable);
}

std::vector<std::string> ignored_fields(const Scene& scene) {
  std::vector<std::string> ignored;
  if (scene.engine.model == Model::Fluid) return ignored;
  for (std::size_t i = 0; i < scene.spheroids.size(); ++i) {
    if (scene.spheroids[i].material.surface_tension > 0.0) {
      ignored.push_back("spheroids[" + std::to_string(i) +
                        "].material.surface_tension: acts in the fluid model only; the solid model leaves it out "
                        "(set \"model\": \"fluid\" or remove it)");
    }
  }
  return ignored;
}

MemoryEstimate expected_memory(const Scene& scene) {
  using fabcore::pi;
  MemoryEstimate estimate;
  const double k = scene.engine.neighbours;
  const bool fluid = scene.engine.model == Model::Fluid;
  const Interactions& terms = scene.engine.interactions;
  const bool several = scene.spheroids.size() > 1;
  double largest = 0.0;
  for (const SpheroidSpec& spec : scene.spheroids) {
    const double count = static_cast<double>(spec.particles);
    const double density = count / (4.0 / 3.0 * pi * spec.radius * spec.radius * spec.radius);
    // The support radius holds about k particles.
    const double support = std::cbrt(3.0 * k / (4.0 * pi * density));
    // The pairs between spheroids within the largest interaction range: at the start only
    // the particles within that range of the surface can have any, and (convex spheroids
    // that do not overlap) at most the half of their ball beyond the tangent plane.
    double range = 0.0;
    if (several && (fluid || terms.contact)) range = support;
    if (several && terms.lennard_jones) range = std::max(range, terms.lennard_jones->cutoff);
    if (several && (terms.adhesion || terms.elastic_collisions)) range = std::max(range, 2.0 * std::cbrt(1.0 / density));
    const auto ball = [&](double r) { return density * 4.0 / 3.0 * pi * r * r * r; };
    const double inner = 1.0 - std::min(range, spec.radius) / spec.radius;
    double pairs = range > 0.0 ? std::max(1.0, (1.0 - inner * inner * inner) * 0.5 * ball(range)) : 0.0;
    // The fluid's pairs within its spheroid: a ball of the support radius.
    if (fluid) pairs += ball(support);
    estimate.particles += count;
    estimate.engine += count * (1000.0 + 96.0 * k);
    // The step's table (4 bytes a pair, with the one it replaces and some slack 9) and the
    // list with the skin it is taken from ((1 + skin)^3 as many pairs, 4 bytes each, twice
    // while it is searched or filtered).
    const double listed = std::pow(1.0 + detail::pair_skin_fraction, 3);
    estimate.pair_count += count * pairs;
    estimate.pairs += count * pairs * (9.0 + 8.0 * listed);
    if (count > largest) {
      largest = count;
      estimate.pairs_per_particle = pairs;
    }
  }
  if (scene.output.metrics && scene.output.accuracy && several)
    estimate.companion = 0.5 * estimate.engine;  // its pair table fits where the run's was built
  return estimate;
}

void require_memory_for(const Scene& scene) {
  const MemoryEstimate estimate = expected_memory(scene);
  std::string advice = "use fewer particles per spheroid";
  if (estimate.pairs > estimate.engine)
    advice += " or shorter interaction ranges (each particle is paired every step with the " +
              format("%.0f", estimate.pairs_per_particle) + " particles within the largest, e.g. " +
              "interactions.lennard_jones.cutoff)";
  if (estimate.companion > 0.0) advice += ", or \"output\": {\"accuracy\": false} to leave out the half-resolution companion run";
  fabcore::require_memory(estimate.total(), scene.source + ": a run of " + format("%.4g", estimate.particles) + " particles",
                          advice);
}

}  // namespace detail

using detail::format;

std::string check_scene(const Scene& scene, std::string* refusal) {
  std::ostringstream text;
  detail::require_memory_for(scene);
  ParticleSystem particles = build_particles(scene);
  const std::size_t count = particles.size();
  Simulation simulation(std::move(particles), scene.engine);
  text << "scene: " << scene.source << "\n";
  if (!scene.description.empty()) text << "description: " << scene.description << "\n";
  text << "model: " << model_name(scene.engine.model) << ", " << scene.spheroids.size() << " spheroid"
       << (scene.spheroids.size() == 1 ? "" : "s") << ", " << count << " particles (";
  for (std::size_t i = 0; i < scene.spheroids.size(); ++i) text << (i ? ", " : "") << scene.spheroids[i].particles;
  text << ")\n";
  const Interactions& terms = scene.engine.interactions;
  text << "interactions:";
  if (terms.lennard_jones) text << " lennard_jones";
  if (terms.attraction) text << " attraction";
  if (terms.adhesion) text << " adhesion";
  if (terms.elastic_collisions) text << " elastic_collisions";
  if (!terms.lennard_jones && !terms.attraction && !terms.adhesion && !terms.elastic_collisions) text << " none";
  text << "\n";
  for (const std::string& ignored : detail::ignored_fields(scene)) text << "warning: " << ignored << "\n";
  if (scene.engine.model == Model::Fluid && count > 0) {
    // p = k (rho - rho0): a rest density far from the sampling's own SPH density starts the
    // fluid under pressure (or tension) everywhere.
    const std::vector<double> densities = simulation.particle_densities();
    double mean = 0.0;
    for (double density : densities) mean += density / static_cast<double>(densities.size());
    double low = std::numeric_limits<double>::infinity(), high = -low;
    for (const SpheroidSpec& spec : scene.spheroids) {
      low = std::min(low, spec.material.rest_density);
      high = std::max(high, spec.material.rest_density);
    }
    text << "fluid density at the start: mean " << format("%.4g", mean) << " (rest_density "
         << (low == high ? format("%g", low) : format("%g", low) + " to " + format("%g", high)) << ")\n";
  }
  const double stable = simulation.stable_time_step();
  text << "frames: " << scene.time.frames << " x " << scene.time.steps_per_frame << " step"
       << (scene.time.steps_per_frame == 1 ? "" : "s") << "\n";
  text << "stable time step: " << format("%.6g", stable) << "\n";
  if (scene.time.automatic) {
    text << "dt: auto (frames of " << format("%g", scene.time.automatic_frame_time())
         << ", sub-stepped at the stable time step)\n";
  } else if (scene.time.dt <= stable) {
    text << "dt: " << format("%g", scene.time.dt) << " (within the stable time step)\n";
  } else {
    text << "dt: " << format("%g", scene.time.dt) << " REFUSED\n";
  }
  if (scene.output.surface.enabled) {
    // Refused here as `run` refuses it (InputError, status 2), before anything is reported as fine.
    validate_surfaces(scene);
    text << "surfaces: " << surface_mode_name(scene.output.surface.mode)
         << ", voxel " << format("%g", surface_voxel_size(scene.output.surface, scene)) << ", every "
         << scene.output.surface.every << " frame" << (scene.output.surface.every == 1 ? "" : "s") << "\n";
  }
  const detail::MemoryEstimate memory = detail::expected_memory(scene);
  text << "memory: about " << fabcore::memory_text(memory.total()) << " at the peak (engine "
       << fabcore::memory_text(memory.engine) << ", " << format("%.0f", memory.engine / std::max(1.0, memory.particles))
       << " bytes a particle; pairs " << fabcore::memory_text(memory.pairs);
  if (memory.companion > 0.0) text << "; resolution check " << fabcore::memory_text(memory.companion);
  const std::uint64_t available = fabcore::available_memory_bytes();
  text << "); " << (available > 0 ? fabcore::memory_text(static_cast<double>(available)) : std::string("unknown"))
       << " free\n";
  if (refusal != nullptr) *refusal = detail::time_step_excess(scene, stable);
  return text.str();
}

}  // namespace biofab
