// The `biofab` command (see command.h and biofab/README.md).
#include "biofab/command.h"

#include "biofab/output.h"
#include "biofab/morphology.h"
#include "biofab/particles.h"
#include "biofab/verify.h"
#include "biofab/version.h"

#include "fabcore/error.h"
#include "fabcore/stage_timer.h"
#include "output/text_format.h"
#include "fabcore/mesh_io.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>
#include <ostream>
#include <sstream>

namespace biofab {

namespace {

using fabcore::Clock;
using detail::format;
using fabcore::seconds_since;

std::string clock_text(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0.0) return "--:--";
  const long total = static_cast<long>(seconds + 0.5);
  char buffer[32];
  if (total >= 3600) std::snprintf(buffer, sizeof buffer, "%ld:%02ld:%02ld", total / 3600, total / 60 % 60, total % 60);
  else std::snprintf(buffer, sizeof buffer, "%ld:%02ld", total / 60, total % 60);
  return buffer;
}

// Progress of the frame loop: a redrawn bar on a terminal, a line every tenth of the run
// otherwise, nothing when quiet.
class Progress {
public:
  Progress(std::ostream& stream, const RunOptions& options, int frames)
      : stream_(stream), quiet_(options.quiet), terminal_(options.terminal), frames_(frames), start_(Clock::now()) {}

  void update(int frame, double time) {
    if (quiet_) return;
    const double elapsed = seconds_since(start_);
    const double eta = frame > 0 ? elapsed / frame * (frames_ - frame) : std::numeric_limits<double>::quiet_NaN();
    if (terminal_) {
      if (frame < frames_ && elapsed - last_draw_ < 0.1) return;
      last_draw_ = elapsed;
      constexpr int bar = 30;
      const int filled = frames_ > 0 ? bar * frame / frames_ : bar;
      stream_ << "\r[" << std::string(static_cast<std::size_t>(filled), '#')
              << std::string(static_cast<std::size_t>(bar - filled), ' ') << "] frame " << frame << "/" << frames_
              << "  t " << format("%.4g", time) << "  ETA " << clock_text(eta) << "   " << std::flush;
      if (frame == frames_) stream_ << "\n" << std::flush;
    } else {
      const int tenth = std::max(1, frames_ / 10);
      if (frame != frames_ && frame % tenth != 0) return;
      stream_ << "frame " << frame << "/" << frames_ << "  t " << format("%.4g", time) << "  elapsed "
              << format("%.1f", elapsed) << " s";
      if (frame > 0) stream_ << "  ETA " << format("%.1f", eta) << " s";
      stream_ << "\n" << std::flush;
    }
  }

  void abandon() {
    if (!quiet_ && terminal_) stream_ << "\n" << std::flush;
  }

private:
  std::ostream& stream_;
  bool quiet_, terminal_;
  int frames_;
  Clock::time_point start_;
  double last_draw_ = -1.0;
};

std::string join_path(const std::string& folder, const std::string& name) {
  return (std::filesystem::path(folder) / name).string();
}

void add_stage(std::vector<std::pair<std::string, double>>& stages, const std::string& name, double seconds) {
  for (auto& stage : stages)
    if (stage.first == name) {
      stage.second += seconds;
      return;
    }
  stages.emplace_back(name, seconds);
}

void make_folder(const std::string& path) {
  std::error_code error;
  if (std::filesystem::exists(path, error) && !std::filesystem::is_directory(path, error))
    throw fabcore::InputError("--out " + path + ": exists and is not a folder; choose another output folder");
  std::filesystem::create_directories(path, error);
  if (error) throw fabcore::InputError("--out " + path + ": cannot create the folder (" + error.message() + ")");
}

int parse_count(const std::string& option, const std::string& text, int minimum) {
  std::size_t used = 0;
  long value = 0;
  try {
    value = std::stol(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty() || value < minimum || value > 100000000)
    throw fabcore::InputError(option + " " + text + ": must be an integer >= " + std::to_string(minimum));
  return static_cast<int>(value);
}

// Four levels keep the finest default level of every problem within about two minutes on two cores.
constexpr int default_verify_levels = 4;

// `biofab verify PROBLEM --out DIR [--levels N] [--threads N]`.
int verify_command(const std::vector<std::string>& arguments, std::ostream& out) {
  std::string problems;
  for (const std::string& name : verification_problems()) problems += (problems.empty() ? "" : ", ") + name;
  std::string problem, out_dir;
  int levels = 0, threads = 0;
  try {
    for (std::size_t i = 1; i < arguments.size(); ++i) {
      const std::string& argument = arguments[i];
      auto value = [&]() -> const std::string& {
        if (i + 1 >= arguments.size()) throw fabcore::InputError(argument + " needs a value (see biofab --help)");
        return arguments[++i];
      };
      if (argument == "--out") {
        out_dir = value();
        if (out_dir.empty()) throw fabcore::InputError("--out needs a folder name");
      } else if (argument == "--levels") {
        levels = parse_count("--levels", value(), 1);
        if (levels > 5) throw fabcore::InputError("--levels " + std::to_string(levels) + ": must lie in 1..5");
      } else if (argument == "--threads") {
        threads = parse_count("--threads", value(), 1);
      } else if (!argument.empty() && argument[0] == '-') {
        throw fabcore::InputError("unknown option '" + argument + "' for biofab verify (see biofab --help)");
      } else if (problem.empty()) {
        problem = argument;
      } else {
        throw fabcore::InputError("biofab verify takes one problem; got '" + problem + "' and '" + argument +
                                  "' (problems: " + problems + ")");
      }
    }
    if (problem.empty()) throw fabcore::InputError("biofab verify needs a problem: one of " + problems);
    const std::vector<std::string> known = verification_problems();
    if (std::find(known.begin(), known.end(), problem) == known.end())
      throw fabcore::InputError("unknown verification problem '" + problem + "'; choose one of " + problems);
  } catch (const fabcore::InputError& error) {
    const std::string message = error.what();
    if (message.find(problems) != std::string::npos) throw;
    throw fabcore::InputError(message + " (biofab verify PROBLEM --out DIR [--levels N] [--threads N]; problems: " +
                              problems + ")");
  }
  if (out_dir.empty()) out_dir = "biofab-verify-" + problem;
  if (levels == 0) levels = default_verify_levels;
  std::error_code error;
  if (std::filesystem::exists(out_dir, error) && !std::filesystem::is_directory(out_dir, error))
    throw fabcore::InputError("--out " + out_dir + ": exists and is not a folder; choose another output folder");
  const VerifyResult result = run_verification(problem, levels, threads);
  make_folder(out_dir);
  fabcore::write_file_atomic(join_path(out_dir, "convergence.csv"), convergence_csv(result));
  fabcore::write_file_atomic(join_path(out_dir, "convergence.svg"), convergence_svg(result));
  out << convergence_table(result);
  out << "wrote " << join_path(out_dir, "convergence.csv") << " and " << join_path(out_dir, "convergence.svg") << "\n";
  return 0;
}

double total_seconds(const std::vector<std::pair<std::string, double>>& stages) {
  double total = 0.0;
  for (const auto& stage : stages) total += stage.second;
  return total;
}

// The refusal of a fixed time step above the explicit limit, naming both; empty when the
// step is within it or automatic.
std::string time_step_excess(const Scene& scene, double stable) {
  if (scene.time.automatic || scene.time.dt <= stable) return {};
  return "time.dt = " + format("%g", scene.time.dt) + " exceeds the stable time step " + format("%.4g", stable) +
         " (the smallest of the P-wave, viscous and force limits, stable_time_step() in simulation.h) estimated "
         "at the start: the explicit run may diverge; use \"dt\": \"auto\" (sub-steps within each frame) or at "
         "most " + format("%.3g", stable);
}

// Fields a scene sets that its model leaves out: they cost nothing, but the user should know.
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

}  // namespace

RunReport run_scene(const Scene& scene, const RunOptions& options, std::ostream& progress_stream) {
  const Clock::time_point run_start = Clock::now();
  RunReport report;
  report.scene = scene.source;
  report.description = scene.description;
  report.model = model_name(scene.engine.model);
  report.length_unit = scene.length_unit;
  report.spheroids = scene.spheroids.size();
  report.automatic_dt = scene.time.automatic;
  std::vector<std::pair<std::string, double>> stages;

  // Everything that can refuse the scene happens before the output folder exists.
  if (options.threads < 0) throw fabcore::InputError("--threads must be >= 0");
  Clock::time_point start = Clock::now();
  ParticleSystem particles = build_particles(scene);
  add_stage(stages, "sampling", seconds_since(start));
  report.particles = particles.size();

  start = Clock::now();
  EngineSettings settings = scene.engine;
  settings.threads = options.threads;
  Simulation simulation(std::move(particles), settings);
  add_stage(stages, "setup", seconds_since(start));
  report.threads = options.threads > 0 ? options.threads : std::max(1, omp_get_max_threads());
  report.stable_dt = simulation.stable_time_step();
  report.fluid = scene.engine.model == Model::Fluid;
  if (const std::string excess = time_step_excess(scene, report.stable_dt); !excess.empty()) {
    if (!options.force)
      throw fabcore::InputError(scene.source + ": " + excess + "; or run with --force to take the fixed step anyway");
    report.warnings.push_back(excess + " (run with --force)");
  }
  for (const std::string& ignored : ignored_fields(scene)) report.warnings.push_back(ignored);
  if (scene.output.surface.enabled)
    report.warnings.push_back("output.surface: surface extraction is not available in this build; no surfaces were written");

  const int frames = options.frames > 0 ? options.frames : scene.time.frames;
  const std::string& out = options.out_dir;
  make_folder(out);
  const std::string particle_folder = join_path(out, "particles");
  if (scene.output.particles) make_folder(particle_folder);

  // Morphology: pairs fixed by the initial centres; slabs two particle radii thick and
  // extents enlarged by a particle radius on each side.
  std::vector<Eigen::Vector3d> centres;
  std::vector<double> radii;
  for (const SpheroidSpec& spec : scene.spheroids) {
    centres.push_back(spec.center);
    radii.push_back(spec.radius);
  }
  const auto pairs = adjacent_pairs(centres);
  MorphologyOptions morphology;
  morphology.tolerance = 0.5 * particle_spacing(scene);
  morphology.padding = morphology.tolerance;
  morphology.view = scene.output.view;

  std::vector<MetricsRow> rows;
  // Measured only with metrics.csv and output.accuracy (a run without them pays nothing).
  std::optional<AccuracyIndicators> indicators;
  if (scene.output.metrics && scene.output.accuracy) indicators.emplace(simulation);
  double total_mass = 0.0;
  for (double mass : simulation.particles().masses) total_mass += mass;
  std::size_t frame_steps = 0;
  double frame_dt = 0.0, frame_dt_over_stable = 0.0;
  auto record = [&](int frame) {
    // A state beyond single precision has diverged even if it is still finite: the frame
    // files store floats, and such a frame would not be readable.
    const ParticleSystem& state = simulation.particles();
    for (std::size_t i = 0; i < state.size(); ++i)
      for (const auto* field : {&state.positions, &state.velocities}) {
        const Eigen::Vector3d& value = (*field)[i];
        if (!(value.cwiseAbs().maxCoeff() <= 1e30))
          throw fabcore::NumericalError(std::string(field == &state.positions ? "position" : "velocity") +
                                        " of particle " + std::to_string(i) + " (spheroid " +
                                        std::to_string(state.spheroid[i]) + ") diverged to " +
                                        format("%g", value.cwiseAbs().maxCoeff()) + " at time " +
                                        format("%g", simulation.time()) + " (step " +
                                        std::to_string(simulation.steps()) + "); reduce time.dt or use \"auto\"");
      }
    if (scene.output.particles) {
      const Clock::time_point t0 = Clock::now();
      write_particle_frame(join_path(particle_folder, frame_file_name(frame)), simulation.particles());
      add_stage(stages, "output", seconds_since(t0));
    }
    if (scene.output.metrics) {
      const Clock::time_point t0 = Clock::now();
      const double engine_before = total_seconds(simulation.stage_seconds());
      MetricsRow row;
      row.frame = frame;
      row.time = simulation.time();
      const ParticleSystem& p = simulation.particles();
      row.pairs = measure_pairs(p.positions, p.spheroid, radii, pairs, morphology);
      // One volume for both columns and the indicators (for the fluid it takes a neighbour search).
      const StateMeasures measured = measure_state(simulation);
      row.total_volume = measured.total_volume;
      row.mean_density = total_mass / row.total_volume;
      row.kinetic_energy = measured.kinetic_energy;
      row.momentum = measured.momentum;
      row.fluid = report.fluid;
      if (indicators) {
        row.indicators = indicators->measure(simulation, measured, frame_steps, frame_dt, frame_dt_over_stable);
      }
      rows.push_back(std::move(row));
      // The diagnostics' force evaluations and pair searches show in the engine's stages;
      // the metrics stage keeps the rest, so no second is counted twice.
      add_stage(stages, "metrics", seconds_since(t0) - (total_seconds(simulation.stage_seconds()) - engine_before));
    }
  };
  auto finish = [&]() {
    const Clock::time_point t0 = Clock::now();
    if (scene.output.metrics) {
      fabcore::write_file_atomic(join_path(out, "metrics.csv"), metrics_csv(rows));
      report.outputs.push_back("metrics.csv");
      if (scene.spheroids.size() > 2) {
        fabcore::write_file_atomic(join_path(out, "pairs.csv"), pairs_csv(rows));
        report.outputs.push_back("pairs.csv");
      }
    }
    if (scene.output.particles) report.outputs.push_back("particles/frame_%05d.ply");
    add_stage(stages, "output", seconds_since(t0));
    report.steps = simulation.steps();
    report.simulated_time = simulation.time();
    if (report.steps > 0 && scene.time.automatic) report.dt = report.simulated_time / static_cast<double>(report.steps);
    if (!scene.time.automatic) report.dt = scene.time.dt;
    std::vector<std::pair<std::string, double>> all = stages;
    for (const auto& [name, seconds] : simulation.stage_seconds()) add_stage(all, name, seconds);
    report.stages = all;
    if (indicators) {
      report.has_indicators = true;
      report.indicators = indicators->summary();
    }
    report.wall_seconds = seconds_since(run_start);
    report.outputs.push_back("report.json");
    fabcore::write_file_atomic(join_path(out, "report.json"), report_json(report));
  };

  Progress progress(progress_stream, options, frames);
  report.dt_min = std::numeric_limits<double>::infinity();
  report.dt_max = 0.0;
  int frame = 0;
  try {
    record(0);
    progress.update(0, simulation.time());
    for (frame = 1; frame <= frames; ++frame) {
      const std::size_t steps_before = simulation.steps();
      const double time_before = simulation.time();
      frame_dt_over_stable = 0.0;
      if (scene.time.automatic) {
        // Sub-steps at the stable limit (re-estimated before each), so frames keep their time.
        const double frame_time = scene.time.automatic_frame_time();
        Simulation::StepRange range;
        simulation.advance(frame_time, frame_time / scene.time.steps_per_frame, 1.0, &range);
        frame_dt_over_stable = range.largest_over_stable;
        report.dt_min = std::min(report.dt_min, range.smallest);
        report.dt_max = std::max(report.dt_max, range.largest);
      } else {
        for (int s = 0; s < scene.time.steps_per_frame; ++s) {
          const double stable = indicators ? simulation.stable_time_step() : 0.0;
          if (stable > 0.0) frame_dt_over_stable = std::max(frame_dt_over_stable, scene.time.dt / stable);
          simulation.step(scene.time.dt);
        }
        report.dt_min = report.dt_max = scene.time.dt;
      }
      frame_steps = simulation.steps() - steps_before;
      // The frame's mean sub-step (the fixed dt itself without sub-stepping).
      frame_dt = !scene.time.automatic ? scene.time.dt
                 : frame_steps > 0     ? (simulation.time() - time_before) / static_cast<double>(frame_steps)
                                       : 0.0;
      record(frame);
      report.frames = frame;
      progress.update(frame, simulation.time());
    }
  } catch (const fabcore::NumericalError& error) {
    progress.abandon();
    report.status = "numerical failure";
    report.error = error.what();
    if (!(report.dt_min <= report.dt_max)) report.dt_min = report.dt_max = 0.0;
    finish();
    throw fabcore::NumericalError(std::string(error.what()) + " (in frame " + std::to_string(frame) + "; frames 0-" +
                                  std::to_string(frame - 1) + ", metrics.csv and report.json are in " + out + ")");
  }
  if (!(report.dt_min <= report.dt_max)) report.dt_min = report.dt_max = 0.0;
  finish();
  return report;
}

std::string check_scene(const Scene& scene, std::string* refusal) {
  std::ostringstream text;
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
  for (const std::string& ignored : ignored_fields(scene)) text << "warning: " << ignored << "\n";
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
  if (refusal != nullptr) *refusal = time_step_excess(scene, stable);
  return text.str();
}

std::string usage() {
  return "biofab " + version() +
         ": SPH simulation of the fusion of bioprinted cell spheroids\n"
         "\n"
         "usage:\n"
         "  biofab run [SCENE.json] [--out DIR] [--threads N] [--frames N] [--force] [--quiet]\n"
         "      run the scene (without SCENE: the built-in scene of thesis figure 5.4) and write\n"
         "      DIR/particles/frame_%05d.ply, DIR/metrics.csv and DIR/report.json\n"
         "      (DIR defaults to biofab-output)\n"
         "  biofab check SCENE.json\n"
         "      validate the scene and print its particles and stable time step, without running;\n"
         "      refuses (exit status 2) a fixed time.dt above the stable time step\n"
         "  biofab verify PROBLEM [--out DIR] [--levels N] [--threads N]\n"
         "      run a verification problem at N increasing resolutions (default 4, at most 5) and\n"
         "      write DIR/convergence.csv and DIR/convergence.svg (DIR defaults to\n"
         "      biofab-verify-PROBLEM); prints the errors and the observed order. Problems:\n" +
         verification_problem_help() +
         "  biofab --help | --version\n"
         "\n"
         "options:\n"
         "  --out DIR      output folder (created; existing files of the same names are replaced)\n"
         "  --threads N    OpenMP threads (results do not depend on N)\n"
         "  --levels N     verify: number of resolutions, coarsest first\n"
         "  --frames N     run N frames instead of the scene's time.frames\n"
         "  --force        run a fixed time.dt above the stable time step (refused otherwise)\n"
         "  --quiet        no progress output\n"
         "\n"
         "exit status: 0 done, 2 bad input (scene, arguments), 3 numerical failure\n";
}

int biofab_main(const std::vector<std::string>& arguments, std::ostream& out, std::ostream& err, bool terminal) {
  try {
    if (arguments.empty()) {
      err << usage();
      return 2;
    }
    const std::string& command = arguments.front();
    if (command == "--help" || command == "-h" || command == "help") {
      out << usage();
      return 0;
    }
    if (command == "--version") {
      out << "biofab " << version() << "\n";
      return 0;
    }
    if (command == "verify") {
      for (const std::string& argument : arguments)
        if (argument == "--help" || argument == "-h") {
          out << usage();
          return 0;
        }
      return verify_command(arguments, out);
    }
    if (command != "run" && command != "check")
      throw fabcore::InputError("unknown command '" + command + "'; use run, check or verify (see biofab --help)");

    RunOptions options;
    options.terminal = terminal;
    std::string scene_path;
    for (std::size_t i = 1; i < arguments.size(); ++i) {
      const std::string& argument = arguments[i];
      auto value = [&]() -> const std::string& {
        if (i + 1 >= arguments.size()) throw fabcore::InputError(argument + " needs a value (see biofab --help)");
        return arguments[++i];
      };
      if (argument == "--help" || argument == "-h") {
        out << usage();
        return 0;
      }
      if (command == "run" && argument == "--out") {
        options.out_dir = value();
        if (options.out_dir.empty()) throw fabcore::InputError("--out needs a folder name");
      } else if (command == "run" && argument == "--threads") {
        options.threads = parse_count("--threads", value(), 1);
      } else if (command == "run" && argument == "--frames") {
        options.frames = parse_count("--frames", value(), 1);
      } else if (command == "run" && argument == "--force") {
        options.force = true;
      } else if (command == "run" && argument == "--quiet") {
        options.quiet = true;
      } else if (!argument.empty() && argument[0] == '-') {
        throw fabcore::InputError("unknown option '" + argument + "' for biofab " + command + " (see biofab --help)");
      } else if (scene_path.empty()) {
        scene_path = argument;
      } else {
        throw fabcore::InputError("biofab " + command + " takes one scene file; got '" + scene_path + "' and '" +
                                  argument + "'");
      }
    }
    if (command == "check") {
      if (scene_path.empty()) throw fabcore::InputError("biofab check needs a scene file: biofab check SCENE.json");
      const Scene scene = load_scene(scene_path);
      std::string refusal;
      out << check_scene(scene, &refusal);
      if (!refusal.empty()) throw fabcore::InputError(scene.source + ": " + refusal);
      return 0;
    }
    const Scene scene =
        scene_path.empty() ? parse_scene(builtin_scene_text(), builtin_scene_name) : load_scene(scene_path);
    const RunReport report = run_scene(scene, options, err);
    if (!options.quiet) {
      out << "wrote " << report.frames + 1 << " frames of " << report.particles << " particles to " << options.out_dir
          << " (" << report.steps << " steps, " << format("%.2f", report.wall_seconds) << " s)\n";
      if (report.has_indicators) {
        const RunIndicators& a = report.indicators;
        out << "accuracy: largest " << (report.fluid ? "density" : "volume") << " drift "
            << format("%.3g", 100.0 * (report.fluid ? a.largest_density_drift : a.largest_volume_drift))
            << " %, momentum drift " << format("%.3g", a.momentum_scale > 0.0 ? a.largest_momentum_drift / a.momentum_scale : 0.0)
            << " of sum m|v|, largest energy increase per step " << format("%.3g", a.largest_energy_increase_per_step)
            << ", neighbour change " << a.largest_neighbour_change << ", dt / stable step "
            << format("%.3g", a.largest_dt_over_stable) << " (report.json: accuracy)\n";
      }
      for (const std::string& warning : report.warnings) err << "biofab: warning: " << warning << "\n";
    }
    return 0;
  } catch (const fabcore::Error& error) {
    err << "biofab: " << (fabcore::exit_status(error) == 3 ? "numerical failure: " : "error: ") << error.what() << "\n";
    return fabcore::exit_status(error);
  } catch (const std::exception& error) {
    err << "biofab: internal error: " << error.what() << "\n";
    return 1;
  }
}

}  // namespace biofab
