// `biofab run`: a scene's particles, the engine, then frame after frame a step of the
// engine and a record of the state, and at the end the tables and the report (command.h).
#include "biofab/command.h"

#include "biofab/morphology.h"
#include "biofab/output.h"
#include "biofab/particles.h"
#include "biofab/surfaces.h"

#include "command/command_internal.h"
#include "fabcore/error.h"
#include "fabcore/mesh_io.h"
#include "fabcore/stage_timer.h"
#include "output/state_io.h"
#include "output/text_format.h"
#include "biofab/version.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <limits>
#include <optional>

namespace biofab {

namespace {

using detail::format;
using detail::join_path;
using fabcore::Clock;
using fabcore::StageSeconds;
using fabcore::StageTimer;

// The steps one frame took: how many, their mean length and their largest ratio to the
// stable step estimated before each.
struct FrameSteps {
  std::size_t steps = 0;
  double dt = 0.0;
  double dt_over_stable = 0.0;
};

RunReport report_of(const Scene& scene) {
  RunReport report;
  report.scene = scene.source;
  report.description = scene.description;
  report.model = model_name(scene.engine.model);
  report.length_unit = scene.length_unit;
  report.spheroids = scene.spheroids.size();
  report.automatic_dt = scene.time.automatic;
  report.fluid = scene.engine.model == Model::Fluid;
  report.dt_min = std::numeric_limits<double>::infinity();
  report.dt_max = 0.0;
  return report;
}

// The particles and the engine of the scene.
Simulation set_up(const Scene& scene, int threads, StageSeconds& stages, RunReport& report) {
  StageTimer sampling(stages.slot("sampling"));
  ParticleSystem particles = build_particles(scene);
  sampling.stop();
  report.particles = particles.size();
  StageTimer setup(stages.slot("setup"));
  EngineSettings settings = scene.engine;
  settings.threads = threads;
  Simulation simulation(std::move(particles), settings);
  setup.stop();
  report.threads = threads > 0 ? threads : std::max(1, omp_get_max_threads());
  report.stable_dt = simulation.stable_time_step();
  return simulation;
}

// Refuses a fixed step above the stable one (unless forced) and lists what the scene sets
// but this run leaves out.
void refuse_or_warn(const Scene& scene, const RunOptions& options, RunReport& report) {
  if (const std::string excess = detail::time_step_excess(scene, report.stable_dt); !excess.empty()) {
    if (!options.force)
      throw fabcore::InputError(scene.source + ": " + excess + "; or run with --force to take the fixed step anyway");
    report.warnings.push_back(excess + " (run with --force)");
  }
  for (const std::string& ignored : detail::ignored_fields(scene)) report.warnings.push_back(ignored);
  validate_surfaces(scene);
}

// One frame of simulated time: sub-steps at the stable limit with "dt": "auto", else
// steps_per_frame fixed steps. `step_ratio`: measure each fixed step against the stable one.
FrameSteps advance_frame(Simulation& simulation, const Scene& scene, bool step_ratio, RunReport& report) {
  const std::size_t steps_before = simulation.steps();
  const double time_before = simulation.time();
  FrameSteps frame;
  if (scene.time.automatic) {
    // Sub-steps at the stable limit (re-estimated before each), so frames keep their time.
    const double frame_time = scene.time.automatic_frame_time();
    Simulation::StepRange range;
    simulation.advance(frame_time, frame_time / scene.time.steps_per_frame, 1.0, &range);
    frame.dt_over_stable = range.largest_over_stable;
    report.dt_min = std::min(report.dt_min, range.smallest);
    report.dt_max = std::max(report.dt_max, range.largest);
  } else {
    for (int s = 0; s < scene.time.steps_per_frame; ++s) {
      const double stable = step_ratio ? simulation.stable_time_step() : 0.0;
      if (stable > 0.0) frame.dt_over_stable = std::max(frame.dt_over_stable, scene.time.dt / stable);
      simulation.step(scene.time.dt);
    }
    report.dt_min = report.dt_max = scene.time.dt;
  }
  frame.steps = simulation.steps() - steps_before;
  // The frame's mean sub-step (the fixed dt itself without sub-stepping).
  frame.dt = !scene.time.automatic ? scene.time.dt
             : frame.steps > 0     ? (simulation.time() - time_before) / static_cast<double>(frame.steps)
                                   : 0.0;
  return frame;
}

// A state beyond single precision has diverged even if it is still finite: the frame files
// store floats, and such a frame would not be readable.
void require_storable(const Simulation& simulation) {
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
}

// What a run keeps of each frame: the particle file, the surfaces (output.surface) and the
// metrics row (morphology of the adjacent pairs, the conserved quantities, the accuracy
// indicators, what the surfaces measure); at the end metrics.csv, pairs.csv and report.json.
class FrameRecorder {
public:
  FrameRecorder(const Scene& scene, const Simulation& simulation, const std::string& out, int threads,
                StageSeconds& stages, RunReport& report)
      : scene_(scene), simulation_(simulation), out_(out), particle_folder_(join_path(out, "particles")),
        surface_folder_(join_path(out, "surface")), stages_(stages), report_(report) {
    // Morphology: pairs fixed by the initial centres; each particle stands for its mass over
    // its material's density, the volume the scene sampled it with.
    std::vector<Eigen::Vector3d> centres;
    for (const SpheroidSpec& spec : scene.spheroids) centres.push_back(spec.center);
    pairs_ = adjacent_pairs(centres);
    const ParticleSystem& particles = simulation.particles();
    volumes_ = particles.sampled_volumes();
    morphology_.view = scene.output.view;
    // Measured only with metrics.csv and output.accuracy (a run without them pays nothing).
    if (scene.output.metrics && scene.output.accuracy) indicators_.emplace(simulation);
    for (double mass : simulation.particles().masses) total_mass_ += mass;
    if (scene.output.particles) detail::make_folder(particle_folder_);
    if (scene.output.surface.enabled) {
      // Only a scene that asks for surfaces makes a tracker (and so touches OpenVDB).
      StageTimer timer(stages_.slot("surface"));
      surfaces_.emplace(scene, simulation.particles(), threads);
      surface_time_ = simulation.time();
      detail::make_folder(surface_folder_);
      SurfaceSummary& summary = report_.surface;
      summary.enabled = true;
      summary.mode = surface_mode_name(scene.output.surface.mode);
      summary.voxel_size = surfaces_->voxel_size();
      summary.every = scene.output.surface.every;
    }
  }

  const std::vector<MetricsRow>& rows() const { return rows_; }
  const std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs() const { return pairs_; }
  const MorphologyOptions& morphology() const { return morphology_; }

  // Whether the fixed steps are to be measured against the stable one (for the indicators).
  bool wants_step_ratio() const { return indicators_.has_value(); }

  // The records so far, the accuracy references and the surfaces, for a checkpoint.
  void save(detail::StateWriter& out) const {
    out.put(static_cast<std::uint64_t>(rows_.size()));
    for (const MetricsRow& row : rows_) detail::put_record(out, row);
    out.put(indicators_ ? indicators_->save_state() : std::string());
    out.put(surfaces_ ? surfaces_->save_state() : std::string());
    out.put(surface_time_);
  }
  void restore(detail::StateReader& in, const std::string& source) {
    rows_.resize(in.count(1));
    for (MetricsRow& row : rows_) detail::get_record(in, row);
    std::string indicators, surfaces;
    in.get(indicators);
    in.get(surfaces);
    in.get(surface_time_);
    if (indicators_) indicators_->restore_state(indicators, source);
    else if (!indicators.empty()) in.fail("accuracy indicators the scene does not ask for");
    if (surfaces_) surfaces_->restore_state(surfaces, source);
    else if (!surfaces.empty()) in.fail("surfaces the scene does not ask for");
  }

  void record(int frame, const FrameSteps& steps) {
    require_storable(simulation_);
    if (scene_.output.particles) {
      StageTimer timer(stages_.slot("output"));
      write_particle_frame(join_path(particle_folder_, frame_file_name(frame)), simulation_.particles());
    }
    std::optional<SurfaceMeasures> surface;
    if (surfaces_) surface = record_surface(frame);
    if (scene_.output.metrics) record_metrics(frame, steps, surface);
  }

  // Writes the tables and the report; completes `report` with the run's totals.
  void finish(Clock::time_point run_start) {
    StageTimer timer(stages_.slot("output"));
    if (scene_.output.metrics) {
      fabcore::write_file_atomic(join_path(out_, "metrics.csv"), metrics_csv(rows_, surfaces_.has_value()));
      report_.outputs.push_back("metrics.csv");
      if (scene_.spheroids.size() > 2) {
        fabcore::write_file_atomic(join_path(out_, "pairs.csv"), pairs_csv(rows_));
        report_.outputs.push_back("pairs.csv");
      }
      const std::string plots = join_path(out_, "plots");
      detail::make_folder(plots);
      std::string title = scene_.description.empty() ? scene_.source : scene_.description;
      if (title.size() > 100) {  // cut on a character boundary of the UTF-8 text
        std::size_t cut = 96;
        while (cut > 0 && (static_cast<unsigned char>(title[cut]) & 0xC0) == 0x80) --cut;
        title = title.substr(0, cut) + "...";
      }
      fabcore::write_file_atomic(join_path(plots, "metrics.svg"), metrics_svg(rows_, title));
      report_.outputs.push_back("plots/metrics.svg");
      if (surfaces_) {
        fabcore::write_file_atomic(join_path(plots, "silhouettes.svg"), silhouettes_svg(rows_, 8, scene_.length_unit));
        report_.outputs.push_back("plots/silhouettes.svg");
      }
    }
    if (scene_.output.particles) report_.outputs.push_back("particles/frame_%05d.ply");
    if (surfaces_) report_.outputs.push_back("surface/frame_%05d.obj");
    timer.stop();
    report_.steps = simulation_.steps();
    report_.simulated_time = simulation_.time();
    if (report_.steps > 0 && scene_.time.automatic)
      report_.dt = report_.simulated_time / static_cast<double>(report_.steps);
    if (!scene_.time.automatic) report_.dt = scene_.time.dt;
    if (!(report_.dt_min <= report_.dt_max)) report_.dt_min = report_.dt_max = 0.0;
    StageSeconds all = stages_;
    for (const auto& [name, seconds] : simulation_.stage_seconds()) all.add(name, seconds);
    report_.stages = all.list();
    if (indicators_) {
      report_.has_indicators = true;
      report_.indicators = indicators_->summary();
    }
    report_.wall_seconds = fabcore::seconds_since(run_start);
    report_.outputs.push_back("report.json");
    fabcore::write_file_atomic(join_path(out_, "report.json"), report_json(report_));
  }

private:
  // Advect mode: the level sets follow the particles every frame; a surface is meshed and
  // written every `every` frames.
  std::optional<SurfaceMeasures> record_surface(int frame) {
    StageTimer timer(stages_.slot("surface"));
    const ParticleSystem& particles = simulation_.particles();
    if (frame > 0) surfaces_->advance(particles, simulation_.time() - surface_time_);
    surface_time_ = simulation_.time();
    if (frame % scene_.output.surface.every != 0) return std::nullopt;
    FrameSurface surface = surfaces_->extract(particles);
    fabcore::write_mesh(join_path(surface_folder_, surface_file_name(frame)), surface.mesh, fabcore::MeshFormat::Obj);
    report_.surface.add(surface.measures);
    return surface.measures;
  }

  void record_metrics(int frame, const FrameSteps& steps, const std::optional<SurfaceMeasures>& surface) {
    const Clock::time_point start = Clock::now();
    const double engine_before = engine_seconds();
    MetricsRow row;
    row.frame = frame;
    row.time = simulation_.time();
    const ParticleSystem& p = simulation_.particles();
    row.pairs = measure_pairs(p.positions, p.spheroid, volumes_, pairs_, morphology_);
    // One volume for both columns and the indicators (for the fluid it takes a neighbour search).
    const StateMeasures measured = measure_state(simulation_);
    row.total_volume = measured.total_volume;
    row.mean_density = total_mass_ / row.total_volume;
    row.kinetic_energy = measured.kinetic_energy;
    row.momentum = measured.momentum;
    row.fluid = report_.fluid;
    if (indicators_) row.indicators = indicators_->measure(simulation_, measured, steps.steps, steps.dt, steps.dt_over_stable);
    row.surface = surface;
    rows_.push_back(std::move(row));
    // The diagnostics' force evaluations and pair searches show in the engine's stages;
    // the metrics stage keeps the rest, so no second is counted twice.
    stages_.add("metrics", fabcore::seconds_since(start) - (engine_seconds() - engine_before));
  }

  double engine_seconds() const {
    double total = 0.0;
    for (const auto& stage : simulation_.stage_seconds()) total += stage.second;
    return total;
  }

  const Scene& scene_;
  const Simulation& simulation_;
  std::string out_, particle_folder_, surface_folder_;
  StageSeconds& stages_;
  RunReport& report_;
  std::vector<double> volumes_;  // of each particle, for the morphology
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs_;
  MorphologyOptions morphology_;
  std::optional<AccuracyIndicators> indicators_;
  double total_mass_ = 0.0;
  std::vector<MetricsRow> rows_;
  std::optional<SurfaceTracker> surfaces_;
  double surface_time_ = 0.0;  // the simulated time the level sets stand at
};

// The run's distance from convergence (output.h, ResolutionCheck): the scene again with half
// the particles per spheroid, its first pair's morphology against the run's frame by frame.
ResolutionCheck check_resolution(const Scene& scene, const FrameRecorder& recorder, const RunOptions& options,
                                 int frames, std::ostream& progress_stream) {
  const int threads = options.threads;
  ResolutionCheck check;
  if (!(scene.output.metrics && scene.output.accuracy)) return check;
  if (recorder.pairs().empty()) {
    check.skipped = "a single spheroid: no doublet to compare";
    return check;
  }
  Scene companion = scene;
  for (SpheroidSpec& spheroid : companion.spheroids) {
    spheroid.particles /= 2;
    if (spheroid.particles < static_cast<std::size_t>(scene.engine.neighbours)) {
      check.skipped = "the spheroids have too few particles for a companion run with half of them (each needs at "
                      "least \"neighbours\" = " + std::to_string(scene.engine.neighbours) + ")";
      return check;
    }
    check.companion_particles.push_back(spheroid.particles);
  }
  try {
    ParticleSystem particles = build_particles(companion);
    const std::vector<double> volumes = particles.sampled_volumes();
    EngineSettings settings = companion.engine;
    settings.threads = threads;
    Simulation simulation(std::move(particles), settings);
    RunReport unused;
    unused.dt_min = std::numeric_limits<double>::infinity();
    const std::vector<MetricsRow>& rows = recorder.rows();
    const std::vector<std::pair<std::uint32_t, std::uint32_t>> first = {recorder.pairs().front()};
    auto compare = [&](std::size_t frame) {
      if (frame >= rows.size() || rows[frame].pairs.empty()) return;
      const ParticleSystem& p = simulation.particles();
      const DoubletMorphology coarse = measure_pairs(p.positions, p.spheroid, volumes, first, recorder.morphology()).front();
      const DoubletMorphology& fine = rows[frame].pairs.front();
      check.length_difference = std::max(check.length_difference, std::abs(fine.length - coarse.length));
      check.contact_difference = std::max(check.contact_difference, std::abs(fine.contact_length - coarse.contact_length));
    };
    if (!options.quiet) {
      progress_stream << "resolution check: the scene again with half the particles per spheroid "
                         "(report.json \"resolution\")\n" << std::flush;
    }
    detail::Progress progress(progress_stream, options.quiet, options.terminal, frames);
    compare(0);
    for (int frame = 1; frame <= frames; ++frame) {
      advance_frame(simulation, companion, false, unused);
      compare(static_cast<std::size_t>(frame));
      progress.update(frame, simulation.time());
    }
  } catch (const fabcore::Error& error) {
    if (!options.quiet && options.terminal) progress_stream << "\n" << std::flush;  // ends the bar
    check = ResolutionCheck{};
    check.skipped = std::string("the companion run with half the particles failed: ") + error.what();
    return check;
  }
  const double radius = mean_radius(scene);
  check.length_difference /= radius;
  check.contact_difference /= radius;
  check.spacing_ratio = std::cbrt(2.0);
  check.estimated_error = std::max(check.length_difference, check.contact_difference) / (check.spacing_ratio - 1.0);
  check.done = true;
  return check;
}

}  // namespace

namespace {

// DIR/checkpoint.bin: a header naming the biofab that wrote it, the scene and what the run was
// asked for, then the frame it stands at and the whole state after that frame's record.
constexpr const char* checkpoint_magic = "biofab checkpoint\n";
constexpr std::uint32_t checkpoint_format = 2;  // 2: with the pair search positions
std::string checkpoint_path(const std::string& out) { return join_path(out, "checkpoint.bin"); }

struct RunRequest {
  int frames = 0;
  bool force = false;
  int checkpoint_every = 0;
};

void write_checkpoint(const Scene& scene, const RunRequest& request, int frame, const RunReport& report,
                      const Simulation& simulation, const FrameRecorder& recorder, const std::string& out) {
  detail::StateWriter state;
  state.put(std::string(checkpoint_magic));
  state.put(checkpoint_format);
  state.put(version());
  state.put(scene.source);
  state.put(scene.text);
  state.put(request.frames);
  state.put(request.force);
  state.put(request.checkpoint_every);
  state.put(frame);
  state.put(report.frames);
  state.put(report.dt_min);
  state.put(report.dt_max);
  detail::put_record(state, report.surface);
  state.put(simulation.save_state());
  recorder.save(state);
  fabcore::write_file_atomic(checkpoint_path(out), state.bytes());
}

// The rest of a checkpoint after its header: the report's running values, the engine's state
// and the recorder's.
void restore_checkpoint(detail::StateReader& in, const std::string& source, RunReport& report, Simulation& simulation,
                        FrameRecorder& recorder) {
  in.get(report.frames);
  in.get(report.dt_min);
  in.get(report.dt_max);
  detail::get_record(in, report.surface);
  std::string engine;
  in.get(engine);
  simulation.restore_state(engine, source);
  recorder.restore(in, source);
  if (!in.at_end()) in.fail("bytes after the run's state");
}

// The run from frame `first` (0, or the checkpoint's frame when `resume` reads one).
RunReport run(const Scene& scene, const RunOptions& options, const RunRequest& request, std::ostream& progress_stream,
              detail::StateReader* resume, int first) {
  const Clock::time_point run_start = Clock::now();
  RunReport report = report_of(scene);
  StageSeconds stages;
  // Everything that can refuse the scene happens before the output folder exists.
  if (options.threads < 0) throw fabcore::InputError("--threads must be >= 0");
  detail::require_memory_for(scene);
  Simulation simulation = set_up(scene, options.threads, stages, report);
  RunOptions asked = options;
  asked.force = request.force;
  refuse_or_warn(scene, asked, report);

  const int frames = request.frames;
  if (resume && frames <= first)
    throw fabcore::InputError(checkpoint_path(options.out_dir) + ": the run stands at frame " + std::to_string(first) +
                              (frames == first ? ", its last" : "") + "; give --frames above " +
                              std::to_string(first) + " to run it on");
  detail::make_folder(options.out_dir);
  FrameRecorder recorder(scene, simulation, options.out_dir, options.threads, stages, report);
  report.checkpoint_every = request.checkpoint_every;
  if (resume) {
    StageTimer timer(stages.slot("checkpoint"));
    restore_checkpoint(*resume, checkpoint_path(options.out_dir), report, simulation, recorder);
    report.resumed_from = first;
  }
  detail::Progress progress(progress_stream, options.quiet, options.terminal, frames);
  int frame = first;
  try {
    if (!resume) recorder.record(0, FrameSteps{});
    progress.update(first, simulation.time());
    for (frame = first + 1; frame <= frames; ++frame) {
      recorder.record(frame, advance_frame(simulation, scene, recorder.wants_step_ratio(), report));
      report.frames = frame;
      if (request.checkpoint_every > 0 && (frame % request.checkpoint_every == 0 || frame == frames)) {
        StageTimer timer(stages.slot("checkpoint"));
        write_checkpoint(scene, request, frame, report, simulation, recorder, options.out_dir);
      }
      progress.update(frame, simulation.time());
    }
  } catch (const fabcore::NumericalError& error) {
    progress.abandon();
    report.status = "numerical failure";
    report.error = error.what();
    recorder.finish(run_start);
    throw fabcore::NumericalError(std::string(error.what()) + " (in frame " + std::to_string(frame) + "; frames 0-" +
                                  std::to_string(frame - 1) + ", metrics.csv and report.json are in " +
                                  options.out_dir + ")");
  }
  {
    StageTimer timer(stages.slot("resolution_check"));
    report.resolution = check_resolution(scene, recorder, options, frames, progress_stream);
  }
  recorder.finish(run_start);
  return report;
}

}  // namespace

RunReport run_scene(const Scene& scene, const RunOptions& options, std::ostream& progress_stream) {
  if (options.checkpoint_every < 0) throw fabcore::InputError("--checkpoint-every must be >= 1");
  RunRequest request;
  request.frames = options.frames > 0 ? options.frames : scene.time.frames;
  request.force = options.force;
  request.checkpoint_every = options.checkpoint_every;
  return run(scene, options, request, progress_stream, nullptr, 0);
}

RunReport resume_run(const RunOptions& options, std::ostream& progress_stream) {
  const std::string path = checkpoint_path(options.out_dir);
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error))
    throw fabcore::InputError(path + ": no checkpoint to resume from (a run keeps one with --checkpoint-every K)");
  std::ifstream file(path, std::ios::binary);
  std::ostringstream contents;
  contents << file.rdbuf();
  if (!file || file.bad()) throw fabcore::InputError(path + ": cannot read the checkpoint (check its permissions)");
  const std::string bytes = contents.str();
  detail::StateReader in(bytes, path);
  std::string magic, written_by;
  in.get(magic);
  if (magic != checkpoint_magic) in.fail("it does not start as one");
  if (in.get<std::uint32_t>() != checkpoint_format) in.fail("another checkpoint format");
  in.get(written_by);
  if (written_by != version())
    throw fabcore::InputError(path + ": written by biofab " + written_by + ", this is biofab " + version() +
                              "; resume it with that biofab or start the run again");
  std::string source, text;
  in.get(source);
  in.get(text);
  RunRequest request;
  in.get(request.frames);
  in.get(request.force);
  in.get(request.checkpoint_every);
  const int frame = in.get<int>();
  if (options.frames > 0) request.frames = options.frames;
  if (options.checkpoint_every > 0) request.checkpoint_every = options.checkpoint_every;
  const Scene scene = parse_scene(text, source);
  if (!options.quiet)
    progress_stream << "resuming " << source << " from frame " << frame << " of " << request.frames << " ("
                    << path << ")\n" << std::flush;
  return run(scene, options, request, progress_stream, &in, frame);
}

}  // namespace biofab
