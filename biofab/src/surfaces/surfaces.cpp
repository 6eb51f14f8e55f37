// The surface stage's parts that need no OpenVDB (surfaces.h).
#include "biofab/surfaces.h"

#include "fabcore/error.h"
#include "output/text_format.h"
#include "surfaces/surfaces_internal.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

namespace biofab {

double surface_voxel_size(const SurfaceSettings& settings, const Scene& scene) {
  if (settings.voxel_size > 0.0) return settings.voxel_size;
  double smallest = std::numeric_limits<double>::infinity();
  for (const SpheroidSpec& spec : scene.spheroids) smallest = std::min(smallest, spec.radius);
  return 2.0 * smallest / settings.voxels_per_diameter;
}

void validate_surfaces(const Scene& scene) {
  if (!scene.output.surface.enabled) return;
  if (!surfaces_available()) throw fabcore::InputError(scene.source + ": output.surface: " + surfaces_unavailable_hint);
  const double voxel = surface_voxel_size(scene.output.surface, scene);
  for (std::size_t k = 0; k < scene.spheroids.size(); ++k) {
    const SpheroidSpec& spec = scene.spheroids[k];
    const double across = 2.0 * spec.radius / voxel;
    const double spacing = std::cbrt(4.0 / 3.0 * M_PI * std::pow(spec.radius, 3) / static_cast<double>(spec.particles));
    const std::string where = scene.source + ": output.surface.voxel_size: " + detail::format("%g", voxel) + " gives ";
    if (across > 2000.0)
      throw fabcore::InputError(where + detail::format("%.0f", across) + " voxels across spheroid " + std::to_string(k) +
                                ", more than 2000 (the grids would not fit in memory); use a larger voxel_size or fewer "
                                "voxels_per_diameter");
    if (voxel > spacing)
      throw fabcore::InputError(where + "voxels larger than the particle spacing " + detail::format("%g", spacing) +
                                " of spheroid " + std::to_string(k) +
                                " (its particles would not show); use a voxel_size at most the spacing");
  }
}

namespace detail {

SoupMeasures group_measures(const fabcore::MeshData& mesh, const std::string& group) {
  SoupMeasures measures;
  const auto found = std::find(mesh.group_names.begin(), mesh.group_names.end(), group);
  if (found == mesh.group_names.end()) return measures;
  const fabcore::Index wanted = static_cast<fabcore::Index>(found - mesh.group_names.begin());
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    if (mesh.face_groups[f] != wanted) continue;
    const Eigen::Vector3d& a = mesh.positions[mesh.face_vertices[mesh.face_offsets[f]]];
    for (fabcore::Index c = mesh.face_offsets[f] + 1; c + 1 < mesh.face_offsets[f + 1]; ++c) {
      const Eigen::Vector3d& b = mesh.positions[mesh.face_vertices[c]];
      const Eigen::Vector3d& d = mesh.positions[mesh.face_vertices[c + 1]];
      measures.area += 0.5 * (b - a).cross(d - a).norm();
      measures.volume += a.dot(b.cross(d)) / 6.0;
    }
  }
  return measures;
}

}  // namespace detail
}  // namespace biofab
