// fusion: the doublet of thesis figure 5.4, the built-in scene of `biofab run` (solid model,
// YM = 1, PR = 0.45, VolC = 1.4, PL = 0.1, Lennard-Jones, attraction and adhesion at their
// defaults, contact, damping 0.01, two spheroids of radius 1 whose surfaces start 0.1 apart),
// run with the engine's default settings for the scene's 5 time units at 100, 400, 1 600,
// 6 400 and 25 600 particles per spheroid, sub-stepped at the stable time step in frames of
// the thesis step 0.01. The doublet length L(t) and contact length C(t) are sampled every
// 0.1 time units (morphology.h). There is no analytic reference: a level's error is the
// largest difference of its L(t) and C(t) from the previous level's over the run, over the
// radius; the fusion converges when these differences shrink level after level.
#include "verify/verify_internal.h"

#include "biofab/morphology.h"
#include "biofab/scene.h"

#include "fabcore/stage_timer.h"
#include "output/text_format.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace biofab::detail {

namespace {

using fabcore::Clock;
using fabcore::seconds_since;

constexpr double fusion_duration = 5.0;   // the scene's 500 frames of 0.01
constexpr double fusion_sample = 0.1;     // time between two morphology samples
constexpr double fusion_frame = 0.01;     // the thesis step, the longest sub-step
constexpr double fusion_radius = 1.0;

struct FusionCurves {
  std::size_t particles = 0;
  double spacing = 0.0;
  std::size_t steps = 0;
  double smallest_dt = std::numeric_limits<double>::infinity();
  double seconds = 0.0;
  std::vector<double> length, contact, sin2theta;
};

FusionCurves fusion_curves(std::size_t per_spheroid, int threads) {
  Scene scene = parse_scene(builtin_scene_text(), builtin_scene_name);
  for (SpheroidSpec& spheroid : scene.spheroids) spheroid.particles = per_spheroid;
  EngineSettings settings = scene.engine;
  settings.threads = threads;
  const Clock::time_point start = Clock::now();
  ParticleSystem particles = build_particles(scene);
  const std::vector<double> volumes = particles.sampled_volumes();
  Simulation simulation(std::move(particles), settings);
  FusionCurves curves;
  curves.particles = simulation.particles().size();
  curves.spacing = particle_spacing(scene);
  const std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs = {{0u, 1u}};
  MorphologyOptions options;
  options.view = scene.output.view;
  auto sample = [&]() {
    const ParticleSystem& p = simulation.particles();
    const DoubletMorphology doublet = measure_pairs(p.positions, p.spheroid, volumes, pairs, options).front();
    curves.length.push_back(doublet.length);
    curves.contact.push_back(doublet.contact_length);
    curves.sin2theta.push_back(doublet.sin2theta);
  };
  sample();
  const auto samples = static_cast<int>(std::lround(fusion_duration / fusion_sample));
  for (int k = 0; k < samples; ++k) {
    Simulation::StepRange range;
    curves.steps += simulation.advance(fusion_sample, fusion_frame, 1.0, &range);
    curves.smallest_dt = std::min(curves.smallest_dt, range.smallest);
    sample();
  }
  curves.seconds = seconds_since(start);
  return curves;
}

double largest_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double largest = 0.0;
  for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k) largest = std::max(largest, std::abs(a[k] - b[k]));
  return largest;
}

std::vector<VerifyLevel> fusion_levels(int levels, int threads) {
  static const std::size_t counts[] = {100, 400, 1600, 6400, 25600};
  std::vector<VerifyLevel> result;
  FusionCurves previous;
  bool shrinking = true;
  for (int level = 0; level < levels; ++level) {
    const FusionCurves curves = fusion_curves(counts[level], threads);
    VerifyLevel row;
    row.level = level;
    row.particles = curves.particles;
    row.spacing = curves.spacing;
    row.dt = curves.smallest_dt;
    row.steps = curves.steps;
    row.seconds = curves.seconds;
    row.measured = curves.length.back();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    double length_difference = nan, contact_difference = nan;
    if (level == 0) {
      row.reference = nan;
      row.error = nan;
    } else {
      row.reference = previous.length.back();
      length_difference = largest_difference(curves.length, previous.length) / fusion_radius;
      contact_difference = largest_difference(curves.contact, previous.contact) / fusion_radius;
      row.error = std::max(length_difference, contact_difference);
      if (level >= 2 && !(row.error < result.back().error)) shrinking = false;
    }
    row.quantities = {{"length_difference", length_difference},
                      {"contact_difference", contact_difference},
                      {"final_contact_length", curves.contact.back()},
                      {"final_sin2theta", curves.sin2theta.back()},
                      {"differences_shrink", shrinking ? 1.0 : 0.0}};
    row.details = "final length " + format("%.4f", curves.length.back()) + ", contact length " +
                  format("%.4f", curves.contact.back()) + ", sin^2 theta " + format("%.4f", curves.sin2theta.back());
    if (level > 0) {
      row.details += "; largest difference from the previous level over the run: length " +
                     format("%.4f", length_difference) + " R, contact length " + format("%.4f", contact_difference) +
                     " R";
    }
    result.push_back(row);
    previous = curves;
  }
  return result;
}

}  // namespace

Problem fusion_problem() {
  Problem problem;
  problem.name = "fusion";
  problem.help = {"the thesis doublet (figure 5.4) at 100 to 25 600 particles per",
                  "spheroid: its length and contact length against the coarser level's"};
  problem.quantity = "final doublet length; error: largest difference of L(t), C(t) from the coarser level over R";
  problem.findings = {
      "the built-in scene (thesis figure 5.4) with the engine's defaults, 5 time units sub-stepped at the stable "
      "step (frames of 0.01), the morphology sampled every 0.1; no analytic reference: each level is judged against "
      "the coarser one"};
  problem.target = Target{
      "differences shrink level after level and the two finest levels agree within 3 % of the radius in length and "
      "contact length over the whole run",
      [](const VerifyLevel& finest) {
        return "length " + percent(finest.quantity("length_difference")) + ", contact length " +
               percent(finest.quantity("contact_difference")) +
               (finest.quantity("differences_shrink") > 0.5 ? ", shrinking" : ", not shrinking");
      },
      [](const VerifyLevel& finest) {
        return finest.error < 0.03 && finest.quantity("differences_shrink") > 0.5;
      }};
  problem.run_levels = fusion_levels;
  return problem;
}

}  // namespace biofab::detail
