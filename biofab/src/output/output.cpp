// Writers of run outputs (see output.h).
#include "biofab/output.h"

#include "fabcore/mesh_io.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace biofab {

namespace {

std::string number(double x) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.12g", x);
  return buffer;
}

}  // namespace

fabcore::MeshData particle_cloud(const ParticleSystem& particles) {
  fabcore::MeshData cloud;
  cloud.positions = particles.positions;
  const std::size_t n = particles.size();
  const char* names[3] = {"vx", "vy", "vz"};
  for (int k = 0; k < 3; ++k) {
    fabcore::VertexProperty property;
    property.name = names[k];
    property.type = fabcore::VertexProperty::Type::Float32;
    property.values.resize(n, 0.0);
    if (particles.velocities.size() == n)
      for (std::size_t i = 0; i < n; ++i) property.values[i] = particles.velocities[i][k];
    cloud.vertex_properties.push_back(std::move(property));
  }
  fabcore::VertexProperty spheroid;
  spheroid.name = "spheroid";
  spheroid.type = fabcore::VertexProperty::Type::Int32;
  spheroid.values.assign(particles.spheroid.begin(), particles.spheroid.end());
  cloud.vertex_properties.push_back(std::move(spheroid));
  return cloud;
}

std::string frame_file_name(int frame) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "frame_%05d.ply", frame);
  return buffer;
}

void write_particle_frame(const std::string& path, const ParticleSystem& particles) {
  fabcore::write_mesh(path, particle_cloud(particles), fabcore::MeshFormat::PlyBinary);
}

std::string surface_file_name(int frame) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "frame_%05d.obj", frame);
  return buffer;
}

void SurfaceSummary::add(const SurfaceMeasures& m) {
  if (frames == 0) first_volume = m.volume;
  ++frames;
  final_volume_change = first_volume > 0.0 ? m.volume / first_volume - 1.0 : 0.0;
  largest_volume_change = std::max(largest_volume_change, std::abs(final_volume_change));
  if (m.has_drift) {
    has_drift = true;
    largest_volume_difference = std::max(largest_volume_difference, std::abs(m.volume_difference));
    largest_distance_voxels = std::max(largest_distance_voxels, m.distance_voxels);
  }
  smallest_inside_share = std::min(smallest_inside_share, m.inside_share);
}

namespace {

std::string surface_columns(const std::optional<SurfaceMeasures>& surface) {
  if (!surface) return ",,,,,,,,,";
  const SurfaceMeasures& m = *surface;
  const DoubletMorphology& d = m.doublet;
  return "," + number(m.area) + "," + number(m.volume) + "," + (m.has_drift ? number(m.volume_difference) : "") + "," +
         (m.has_drift ? number(m.distance_voxels) : "") + "," + number(m.inside_share) +
         (m.has_doublet ? "," + number(d.length) + "," + number(d.width) + "," + number(d.contact_length) + "," +
                              number(d.sin2theta)
                        : std::string(",,,,"));
}

}  // namespace

std::string metrics_csv(const std::vector<MetricsRow>& rows, bool surfaces) {
  std::string text = std::string(metrics_header) + (surfaces ? surface_metrics_header : "") + "\n";
  for (const MetricsRow& row : rows) {
    text += std::to_string(row.frame) + "," + number(row.time);
    if (row.pairs.empty()) {
      text += ",,,,";
    } else {
      const DoubletMorphology& d = row.pairs.front();
      text += "," + number(d.length) + "," + number(d.width) + "," + number(d.contact_length) + "," +
              number(d.sin2theta);
    }
    text += "," + number(row.mean_density) + "," + number(row.kinetic_energy) + "," + number(row.total_volume) +
            "," + number(row.momentum.x()) + "," + number(row.momentum.y()) + "," + number(row.momentum.z());
    const std::string tail = surfaces ? surface_columns(row.surface) + "\n" : std::string("\n");
    if (!row.indicators) {
      text += ",,,,,,,,,," + tail;
      continue;
    }
    const FrameIndicators& a = *row.indicators;
    text += "," + number(a.potential_energy) + "," + number(a.total_energy) + "," + number(a.energy_change_per_step) +
            "," + (row.fluid ? std::string() : number(a.volume_drift)) + "," +
            (row.fluid ? number(a.density_drift) : std::string()) + "," + number(a.momentum_drift) + "," +
            std::to_string(a.neighbour_change) + "," + number(a.dt) + "," + number(a.stable_dt) + "," +
            number(a.dt_over_stable) + tail;
  }
  return text;
}

std::string pairs_csv(const std::vector<MetricsRow>& rows) {
  std::string text = std::string(pairs_header) + "\n";
  for (const MetricsRow& row : rows)
    for (const DoubletMorphology& d : row.pairs)
      text += std::to_string(row.frame) + "," + number(row.time) + "," + std::to_string(d.first) + "," +
              std::to_string(d.second) + "," + number(d.length) + "," + number(d.width) + "," +
              number(d.contact_length) + "," + number(d.sin2theta) + "\n";
  return text;
}

std::string report_json(const RunReport& report) {
  nlohmann::ordered_json json;
  json["status"] = report.status;
  if (!report.error.empty()) json["error"] = report.error;
  json["scene"] = report.scene;
  json["description"] = report.description;
  json["model"] = report.model;
  json["units"] = {{"length", report.length_unit}};
  json["particles"] = report.particles;
  json["spheroids"] = report.spheroids;
  json["frames"] = report.frames;
  json["steps"] = report.steps;
  if (report.automatic_dt) {
    json["dt"] = report.dt;
    json["dt_mode"] = "auto";
    json["dt_min"] = report.dt_min;
    json["dt_max"] = report.dt_max;
  } else {
    json["dt"] = report.dt;
    json["dt_mode"] = "fixed";
  }
  json["stable_dt"] = report.stable_dt;
  json["simulated_time"] = report.simulated_time;
  if (report.has_indicators) {
    // The run's own accuracy: drifts of what the model conserves, energy behaviour, change
    // of the rest neighbourhoods and the step against the stable limit (output.h).
    const RunIndicators& a = report.indicators;
    nlohmann::ordered_json accuracy;
    if (report.fluid) {
      accuracy["largest_density_drift"] = a.largest_density_drift;
      accuracy["final_density_drift"] = a.final_drift;
    } else {
      accuracy["largest_volume_drift"] = a.largest_volume_drift;
      accuracy["final_volume_drift"] = a.final_drift;
    }
    accuracy["largest_momentum_drift"] = a.largest_momentum_drift;
    accuracy["momentum_scale"] = a.momentum_scale;
    accuracy["relative_momentum_drift"] = a.momentum_scale > 0.0 ? a.largest_momentum_drift / a.momentum_scale : 0.0;
    accuracy["largest_energy_increase_per_step"] = a.largest_energy_increase_per_step;
    accuracy["largest_neighbour_change"] = a.largest_neighbour_change;
    accuracy["largest_dt_over_stable"] = a.largest_dt_over_stable;
    accuracy["smallest_stable_dt"] = a.smallest_stable_dt;
    json["accuracy"] = accuracy;
  }
  if (report.resolution.done) {
    const ResolutionCheck& r = report.resolution;
    nlohmann::ordered_json resolution;
    resolution["companion_particles"] = r.companion_particles;
    resolution["spacing_ratio"] = r.spacing_ratio;
    resolution["length_difference"] = r.length_difference;
    resolution["contact_length_difference"] = r.contact_difference;
    resolution["estimated_error"] = r.estimated_error;
    resolution["meaning"] =
        "largest differences of the doublet length and contact length from a run with half the particles, over the "
        "mean radius; estimated_error assumes first-order convergence";
    json["resolution"] = resolution;
  } else if (!report.resolution.skipped.empty()) {
    json["resolution"] = {{"skipped", report.resolution.skipped}};
  }
  if (report.surface.enabled) {
    const SurfaceSummary& s = report.surface;
    nlohmann::ordered_json surface;
    surface["mode"] = s.mode;
    surface["voxel_size"] = s.voxel_size;
    surface["every"] = s.every;
    surface["frames"] = s.frames;
    surface["first_volume"] = s.first_volume;
    surface["largest_volume_change"] = s.largest_volume_change;
    surface["final_volume_change"] = s.final_volume_change;
    if (s.has_drift) {
      surface["largest_volume_difference"] = s.largest_volume_difference;
      surface["largest_distance_voxels"] = s.largest_distance_voxels;
    }
    surface["smallest_particles_inside"] = s.smallest_inside_share;
    surface["meaning"] =
        s.has_drift ? "volume change of the advected union from frame 0; its volume difference and distance (voxels) "
                      "from the surface made directly from the particles; share of particles inside their spheroid's "
                      "surface"
                    : "volume change of the union from frame 0; share of particles inside their spheroid's surface";
    json["surface"] = surface;
  }
  json["wall_seconds"] = report.wall_seconds;
  if (report.checkpoint_every > 0) json["checkpoint_every"] = report.checkpoint_every;
  if (report.resumed_from >= 0) json["resumed_from_frame"] = report.resumed_from;
  nlohmann::ordered_json stages = nlohmann::ordered_json::object();
  for (const auto& [name, seconds] : report.stages) stages[name] = seconds;
  json["stages"] = stages;
  json["threads"] = report.threads;
  json["warnings"] = report.warnings;
  json["outputs"] = report.outputs;
  return json.dump(2) + "\n";
}

}  // namespace biofab
