// Outputs of a biofab run: particle frames as binary PLY point clouds, the per-frame
// metrics table (CSV) and the run report (JSON), each written atomically; and the accuracy
// indicators they carry: how far the conserved or nearly conserved quantities drifted, how
// the energy behaved per step, how much the particle neighbourhoods changed and how the
// time step compared with the stable limit, so that a user can judge each run's accuracy
// against its run time without a reference.
#pragma once

#include "biofab/morphology.h"
#include "biofab/simulation.h"
#include "biofab/surfaces.h"
#include "fabcore/mesh_data.h"

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace biofab {

// The conserved quantities of the current state, measured once per frame for the metrics
// row and the indicators (for the fluid, one density pass gives both the volume and the
// mean density).
struct StateMeasures {
  double total_volume = 0.0;      // Simulation::total_volume()
  double weighted_density = 0.0;  // fluid: sum m_i rho_i / sum m_i; solid: 0 (not measured)
  double kinetic_energy = 0.0;
  Eigen::Vector3d momentum = Eigen::Vector3d::Zero();
};
StateMeasures measure_state(const Simulation& simulation);

struct FrameIndicators {
  // Simulation::potential_energy() plus that of gravity, -sum m_i g . x_i
  double potential_energy = 0.0;
  double total_energy = 0.0;      // kinetic + potential
  // (total energy - that of the previous frame) / steps of the frame; 0 for frame 0. The
  // model is dissipative (damping, plasticity) except for the attraction, so a large
  // positive value without attraction is a warning sign.
  double energy_change_per_step = 0.0;
  double volume_drift = 0.0;     // solid: total volume / that of frame 0 - 1
  double density_drift = 0.0;    // fluid: mass-weighted mean density / that of frame 0 - 1
  double momentum_drift = 0.0;   // |P - P(frame 0)|, mass x length / time
  // Largest |n_i - n_i(rest)| over the particles, n_i the particles of i's spheroid within
  // (1 - 1e-6) times its support radius h_i (i itself excluded): how far the neighbourhood of the fixed rest
  // neighbours has changed.
  std::size_t neighbour_change = 0;
  double dt = 0.0;             // the mean step of the frame
  double stable_dt = 0.0;      // Simulation::stable_time_step() at the end of the frame
  double dt_over_stable = 0.0;  // largest step / stable step estimated before it, over the frame
};

// The run's worst values, for report.json.
struct RunIndicators {
  double largest_volume_drift = 0.0;   // largest |volume_drift| (solid)
  double largest_density_drift = 0.0;  // largest |density_drift| (fluid)
  double final_drift = 0.0;            // volume_drift (solid) or density_drift (fluid) of the last frame
  double largest_momentum_drift = 0.0;
  // Largest sum_i m_i |v_i| over the frames: the scale momentum_drift is measured against.
  double momentum_scale = 0.0;
  double largest_energy_increase_per_step = 0.0;  // largest positive energy_change_per_step, else 0
  std::size_t largest_neighbour_change = 0;
  double largest_dt_over_stable = 0.0;  // largest FrameIndicators::dt_over_stable
  double smallest_stable_dt = 0.0;
};

// n_i of FrameIndicators::neighbour_change at `positions` (the same for every thread count).
std::vector<std::size_t> neighbour_counts(const std::vector<Eigen::Vector3d>& positions,
                                          const std::vector<std::uint32_t>& spheroid,
                                          const std::vector<double>& support_radii, int threads = 1);

class AccuracyIndicators {
public:
  // Records the rest neighbourhoods of `simulation`.
  explicit AccuracyIndicators(const Simulation& simulation);
  // Indicators of the current state, whose measure_state() is `state`, after `steps` steps
  // (of mean length `dt`, largest ratio to the stable step `dt_over_stable`) since the last
  // call; the first call's state is the reference of the drifts. Updates the run's summary.
  FrameIndicators measure(const Simulation& simulation, const StateMeasures& state, std::size_t steps, double dt,
                          double dt_over_stable);
  const RunIndicators& summary() const { return summary_; }
  // The references and the summary so far, for a checkpoint (biofab run --resume); restore
  // throws fabcore::InputError naming `source` for bytes that are not such a state.
  std::string save_state() const;
  void restore_state(const std::string& bytes, const std::string& source);

private:
  bool fluid_ = false;
  double volume0_ = 0.0, density0_ = 0.0, energy_ = 0.0;
  Eigen::Vector3d momentum0_ = Eigen::Vector3d::Zero();
  std::vector<std::size_t> rest_counts_;
  RunIndicators summary_;
  bool first_ = true;
};

// ---------------------------------------------------------------------------------------
// Frames, metrics and report.

// Point cloud of the particles with per-vertex properties vx, vy, vz (float) and
// spheroid (int), as ParaView and MeshLab read it.
fabcore::MeshData particle_cloud(const ParticleSystem& particles);
// DIR/particles/frame_00012.ply for frame 12.
std::string frame_file_name(int frame);
void write_particle_frame(const std::string& path, const ParticleSystem& particles);

struct MetricsRow {
  int frame = 0;
  double time = 0.0;
  std::vector<DoubletMorphology> pairs;  // the adjacent pairs; the first is the doublet
  double mean_density = 0.0;
  double kinetic_energy = 0.0;
  double total_volume = 0.0;
  Eigen::Vector3d momentum = Eigen::Vector3d::Zero();
  bool fluid = false;  // volume_drift is left empty for the fluid model, density_drift for the solid
  std::optional<FrameIndicators> indicators;  // absent (empty columns) with output.accuracy off
  std::optional<SurfaceMeasures> surface;     // frames with a surface (output.surface, every)
};

// Columns of metrics.csv. The doublet columns are empty for a single spheroid.
inline constexpr const char* metrics_header =
    "frame,time,doublet_length,doublet_width,contact_length,sin2theta,mean_density,kinetic_energy,"
    "total_volume,momentum_x,momentum_y,momentum_z,potential_energy,total_energy,energy_change_per_step,"
    "volume_drift,density_drift,momentum_drift,neighbour_change,dt,stable_dt,dt_over_stable";
// Columns metrics.csv adds with output.surface (surfaces.h, SurfaceMeasures): empty in frames
// without a surface; the two drift columns are empty in mode "particles", the four doublet
// columns (the morphology of the union's silhouette) for a single spheroid.
inline constexpr const char* surface_metrics_header =
    ",surface_area,surface_volume,surface_volume_difference,surface_distance_voxels,particles_inside,"
    "surface_doublet_length,surface_doublet_width,surface_contact_length,surface_sin2theta";
// Columns of pairs.csv (scenes with more than two spheroids): one row per frame and pair.
inline constexpr const char* pairs_header = "frame,time,first,second,length,width,contact_length,sin2theta";

// With `surfaces`, the columns of surface_metrics_header follow.
std::string metrics_csv(const std::vector<MetricsRow>& rows, bool surfaces = false);
// DIR/plots/metrics.svg: doublet length, width, contact length and sin^2 theta, the volume
// and (with surfaces) the surface's area against time; the surface's measures dashed beside
// the particles'. `title` heads the picture.
std::string metrics_svg(const std::vector<MetricsRow>& rows, const std::string& title);
// DIR/plots/silhouettes.svg: up to `count` doublet silhouettes of the frames with a surface,
// evenly spaced over the run, side by side at one scale, with a scale bar in `length_unit`.
std::string silhouettes_svg(const std::vector<MetricsRow>& rows, std::size_t count, const std::string& length_unit);
// DIR/surface/frame_00012.obj for frame 12.
std::string surface_file_name(int frame);
std::string pairs_csv(const std::vector<MetricsRow>& rows);

// How far a run is from converged in its resolution: the same scene run beside it with half
// the particles per spheroid, the morphology of the first pair compared frame by frame. The
// difference D of the two runs estimates the error of the coarser; with first-order
// convergence the run's own error is about D / (r - 1), r the ratio of the spacings
// (2^(1/3)), an estimate on the safe side (`biofab verify fusion` observes a higher order).
struct ResolutionCheck {
  bool done = false;
  std::string skipped;  // why not, when not done
  std::vector<std::size_t> companion_particles;  // per spheroid
  double length_difference = 0.0;   // largest |L - L_companion| over the frames, over the mean radius
  double contact_difference = 0.0;  // the same for the contact length
  double spacing_ratio = 0.0;       // companion spacing / run spacing
  double estimated_error = 0.0;     // max(differences) / (spacing_ratio - 1), over the mean radius
};

// The surfaces of a run (output.surface), for report.json.
struct SurfaceSummary {
  bool enabled = false;
  std::string mode;           // "advect" or "particles"
  double voxel_size = 0.0;
  int every = 1;
  int frames = 0;             // surfaces written
  double first_volume = 0.0;  // of the union at frame 0
  double largest_volume_change = 0.0;  // largest |volume / first_volume - 1|
  double final_volume_change = 0.0;
  bool has_drift = false;     // advect mode: the drift from the particles' own surface
  double largest_volume_difference = 0.0;  // largest |SurfaceMeasures::volume_difference|
  double largest_distance_voxels = 0.0;
  double smallest_inside_share = 1.0;
  void add(const SurfaceMeasures& measures);
};

struct RunReport {
  std::string scene;        // the scene file (or the built-in scene's name)
  std::string description;  // the scene's description
  std::string model;
  std::string length_unit;
  std::size_t particles = 0;
  std::size_t spheroids = 0;
  int frames = 0;             // frames written after frame 0
  std::size_t steps = 0;
  bool automatic_dt = false;
  double dt = 0.0;            // the fixed step, or the mean step with "dt": "auto"
  double dt_min = 0.0, dt_max = 0.0;
  double stable_dt = 0.0;     // the engine's estimate at the start
  double simulated_time = 0.0;
  double wall_seconds = 0.0;
  std::vector<std::pair<std::string, double>> stages;  // wall seconds per stage
  int threads = 0;
  std::vector<std::string> warnings;
  std::vector<std::string> outputs;  // files written, relative to DIR
  std::string status = "completed";  // or "numerical failure"
  std::string error;                 // the failure, when status is not "completed"
  int resumed_from = -1;  // biofab run --resume: the checkpoint's frame (wall_seconds count from there)
  int checkpoint_every = 0;  // --checkpoint-every K (0: none)
  bool fluid = false;
  bool has_indicators = false;       // the indicators were measured (output.metrics on)
  RunIndicators indicators;
  ResolutionCheck resolution;        // with output.accuracy and a doublet to measure
  SurfaceSummary surface;            // with output.surface
};

std::string report_json(const RunReport& report);

}  // namespace biofab
