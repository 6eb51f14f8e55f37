// Scene files of biofab: JSON describing the spheroids, their material, the model, the
// interactions, the time stepping and the outputs (schema and defaults: biofab/README.md).
// Loading validates every field and reports the first bad one by its JSON path.
#pragma once

#include "biofab/particles.h"
#include "biofab/simulation.h"

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace biofab {

struct SpheroidSpec {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();    // "center", required
  double radius = 1.0;                                 // "radius" > 0, required
  std::size_t particles = 100;                         // "particles" >= 1 (thesis 4.1: about 100)
  Material material;                                   // scene "material" with this spheroid's overrides
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // "velocity", initial velocity of every particle
};

struct TimeSettings {
  // "dt": "auto": each frame spans frame_time and is sub-stepped at the engine's stable
  // time step (sub-steps no longer than frame_time / steps_per_frame either).
  bool automatic = false;
  double dt = 0.01;         // "dt" > 0 (thesis 4.1: 0.01); a frame is steps_per_frame steps of dt
  int frames = 500;         // "frames" >= 1 (thesis 5.1: 500)
  int steps_per_frame = 1;  // "steps_per_frame" >= 1
  double frame_time = 0.0;  // "frame_time" > 0, with "auto" only; 0 = steps_per_frame x 0.01 (the thesis' step)
  double automatic_frame_time() const { return frame_time > 0.0 ? frame_time : 0.01 * steps_per_frame; }
};

enum class SurfaceMode { Advect, Particles };

struct SurfaceSettings {  // "output.surface": false, true or an object (surfaces.h)
  bool enabled = false;
  SurfaceMode mode = SurfaceMode::Advect;  // "mode": "advect" (thesis 4.1.1) or "particles"
  double voxel_size = 0.0;  // "voxel_size" > 0; 0 = the smallest spheroid diameter / voxels_per_diameter
  double voxels_per_diameter = 40.0;  // "voxels_per_diameter" >= 4 (not with voxel_size)
  double half_width = 3.0;  // "half_width" >= 2 voxels
  double adaptivity = 0.0;  // "adaptivity" in [0, 1]
  int every = 1;            // "every" >= 1: a surface every that many frames (frame 0 always)
};

struct OutputSettings {
  bool particles = true;                            // "particles": DIR/particles/frame_%05d.ply
  bool metrics = true;                              // "metrics": DIR/metrics.csv (and pairs.csv)
  // "accuracy": the accuracy indicators in metrics.csv and report.json (output.h); they
  // cost one energy evaluation and one neighbour search per frame.
  bool accuracy = true;
  SurfaceSettings surface;                          // "surface"
  Eigen::Vector3d view = Eigen::Vector3d::UnitZ();  // "view": microscope direction for morphology
};

struct Scene {
  std::string source;       // the file the scene came from, for messages
  std::string text;         // the scene's JSON as read (kept in checkpoints)
  std::string description;  // "description": free text, e.g. the thesis figure it reproduces
  std::vector<SpheroidSpec> spheroids;  // "spheroids", at least one
  Material material;                    // "material": defaults of every spheroid
  EngineSettings engine;  // "model", "interactions", "medium", "neighbours", "gravity"
  double jitter = 0.25;   // "sampling.jitter" in [0, 0.5], fraction of the lattice spacing
  TimeSettings time;      // "time"
  OutputSettings output;  // "output"
  std::string length_unit = "simulation";  // "units.length": simulation, nm, um, mm or m
  std::uint64_t seed = 1;                  // "seed" >= 0
};

// Reads and validates a scene file. fabcore::InputError names the file and, for a JSON
// syntax error, file:line:column; for a bad value, its JSON path (`spheroids[1].radius`),
// the value and what is allowed.
Scene load_scene(const std::string& path);
// The same from text; `source` names it in messages.
Scene parse_scene(const std::string& text, const std::string& source);

// The scene of thesis figure 5.4 (solid model, YM=1, PR=0.45, VolC=1.4, PL=0.1, 500
// frames), which `biofab run` runs when no scene is given.
std::string builtin_scene_text();
inline constexpr const char* builtin_scene_name = "built-in scene (thesis figure 5.4)";

// Smallest particle spacing (4/3 pi r^3 / n)^(1/3) over the spheroids.
double particle_spacing(const Scene& scene);
// Mean spheroid radius: the length scale of the interaction defaults (forces.h).
double mean_radius(const Scene& scene);
std::size_t total_particles(const Scene& scene);

// Samples every spheroid (particles.h) with its own seed derived from the scene seed; masses
// are material density * sphere volume / particle count.
ParticleSystem build_particles(const Scene& scene);

const char* model_name(Model model);
const char* surface_mode_name(SurfaceMode mode);  // "advect" or "particles", as the scene spells it

}  // namespace biofab
