// Outputs of a biofab run: particle frames as binary PLY point clouds, the per-frame
// metrics table (CSV) and the run report (JSON), each written atomically.
#pragma once

#include "biofab/indicators.h"
#include "biofab/morphology.h"
#include "biofab/particle_system.h"

#include "fabcore/mesh_data.h"

#include <Eigen/Core>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace biofab {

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
};

// Columns of metrics.csv. The doublet columns are empty for a single spheroid.
inline constexpr const char* metrics_header =
    "frame,time,doublet_length,doublet_width,contact_length,sin2theta,mean_density,kinetic_energy,"
    "total_volume,momentum_x,momentum_y,momentum_z,potential_energy,total_energy,energy_change_per_step,"
    "volume_drift,density_drift,momentum_drift,neighbour_change,dt,stable_dt,dt_over_stable";
// Columns of pairs.csv (scenes with more than two spheroids): one row per frame and pair.
inline constexpr const char* pairs_header = "frame,time,first,second,length,width,contact_length,sin2theta";

std::string metrics_csv(const std::vector<MetricsRow>& rows);
std::string pairs_csv(const std::vector<MetricsRow>& rows);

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
  bool fluid = false;
  bool has_indicators = false;       // the indicators were measured (output.metrics on)
  RunIndicators indicators;
};

std::string report_json(const RunReport& report);

}  // namespace biofab
