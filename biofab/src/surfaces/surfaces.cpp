// The surface stage's parts that need no OpenVDB (surfaces.h).
#include "biofab/surfaces.h"

#include "fabcore/error.h"
#include "morphology/morphology_internal.h"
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
  double largest = 0.0;
  for (const SpheroidSpec& spec : scene.spheroids) largest = std::max(largest, spec.radius);
  const double across = 2.0 * largest / voxel;
  if (across > 2000.0)
    throw fabcore::InputError(scene.source + ": output.surface.voxel_size: " + detail::format("%g", voxel) + " gives " +
                              detail::format("%.0f", across) +
                              " voxels across the largest spheroid, more than 2000 (the grids would not fit in "
                              "memory); use a larger voxel_size or fewer voxels_per_diameter");
}

DoubletMorphology surface_doublet(const fabcore::MeshData& mesh, std::uint32_t first, std::uint32_t second,
                                  const Eigen::Vector3d& view_direction, double column,
                                  std::vector<Eigen::Vector3d>* silhouette) {
  DoubletMorphology result;
  result.first = first;
  result.second = second;
  const detail::SoupMeasures a = detail::group_measures(mesh, "spheroid_" + std::to_string(first));
  const detail::SoupMeasures b = detail::group_measures(mesh, "spheroid_" + std::to_string(second));
  const detail::SoupMeasures both = detail::group_measures(mesh, "union");
  const Eigen::Vector3d separation = b.centroid - a.centroid;
  if (!(separation.norm() > 0.0)) return result;
  const Eigen::Vector3d axis = separation.normalized();
  const Eigen::Vector3d across = detail::image_plane(axis, view_direction).across;

  const std::vector<Eigen::Vector3d> vertices = detail::group_vertices(mesh, "union");
  double low = std::numeric_limits<double>::infinity(), high = -low;
  for (const Eigen::Vector3d& p : vertices) {
    low = std::min(low, p.dot(axis));
    high = std::max(high, p.dot(axis));
  }
  if (!(high > low)) return result;
  result.length = high - low;
  const std::size_t columns = static_cast<std::size_t>(std::ceil(result.length / column)) + 1;
  std::vector<double> bottom(columns, std::numeric_limits<double>::infinity()), top(columns, -std::numeric_limits<double>::infinity());
  auto column_of = [&](double along) {
    return std::min(columns - 1, static_cast<std::size_t>(std::max(0.0, std::floor((along - low) / column))));
  };
  for (const Eigen::Vector3d& p : vertices) {
    const std::size_t c = column_of(p.dot(axis));
    const double u = p.dot(across);
    bottom[c] = std::min(bottom[c], u);
    top[c] = std::max(top[c], u);
  }
  auto width = [&](std::size_t c) { return top[c] >= bottom[c] ? top[c] - bottom[c] : 0.0; };
  for (std::size_t c = 0; c < columns; ++c) result.width = std::max(result.width, width(c));
  if (silhouette != nullptr) {
    silhouette->clear();
    const double middle = 0.5 * (a.centroid + b.centroid).dot(axis), middle_across = 0.5 * (a.centroid + b.centroid).dot(across);
    for (std::size_t c = 0; c < columns; ++c)
      if (top[c] >= bottom[c])
        silhouette->emplace_back(low + (static_cast<double>(c) + 0.5) * column - middle, bottom[c] - middle_across,
                                 top[c] - middle_across);
    // The two tips, at the middle of the end columns.
    if (!silhouette->empty()) {
      const Eigen::Vector3d first_column = silhouette->front(), last_column = silhouette->back();
      const double first_mid = 0.5 * (first_column.y() + first_column.z()), last_mid = 0.5 * (last_column.y() + last_column.z());
      silhouette->insert(silhouette->begin(), Eigen::Vector3d(low - middle, first_mid, first_mid));
      silhouette->emplace_back(high - middle, last_mid, last_mid);
    }
  }
  // The neck: the narrowest cross-section between the centroids, the mesh cut exactly by planes
  // across the axis (a column's extent would take the widest point of its slab, too wide at a
  // neck, where the width rises steeply on both sides). Planes every half column, then every
  // twentieth around the narrowest; a plane that cuts nothing splits the silhouette (0).
  // Every edge of the union as (along, across) of its two ends, projected once for all planes.
  struct Edge {
    double t0, u0, t1, u1;
  };
  std::vector<Edge> edges;
  const fabcore::Index whole = detail::group_index(mesh, "union");
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    if (mesh.face_groups[f] != whole) continue;
    for (fabcore::Index c = mesh.face_offsets[f]; c < mesh.face_offsets[f + 1]; ++c) {
      const fabcore::Index next = c + 1 < mesh.face_offsets[f + 1] ? c + 1 : mesh.face_offsets[f];
      const Eigen::Vector3d& p = mesh.positions[mesh.face_vertices[c]];
      const Eigen::Vector3d& q = mesh.positions[mesh.face_vertices[next]];
      edges.push_back(Edge{p.dot(axis), p.dot(across), q.dot(axis), q.dot(across)});
    }
  }
  auto cross_section = [&](double along) {
    double lowest = std::numeric_limits<double>::infinity(), highest = -lowest;
    for (const Edge& e : edges) {
      const double tp = e.t0 - along, tq = e.t1 - along;
      if ((tp < 0.0) == (tq < 0.0)) continue;
      const double u = e.u0 + tp / (tp - tq) * (e.u1 - e.u0);
      lowest = std::min(lowest, u);
      highest = std::max(highest, u);
    }
    return highest >= lowest ? highest - lowest : 0.0;
  };
  const double start = std::min(a.centroid.dot(axis), b.centroid.dot(axis));
  const double end = std::max(a.centroid.dot(axis), b.centroid.dot(axis));
  double neck = std::numeric_limits<double>::infinity(), neck_at = start;
  for (double along = start; along <= end; along += 0.5 * column) {
    const double w = cross_section(along);
    if (w < neck) {
      neck = w;
      neck_at = along;
    }
  }
  for (int k = -10; k <= 10 && neck > 0.0; ++k) {
    const double along = neck_at + 0.05 * column * k;
    if (along >= start && along <= end) neck = std::min(neck, cross_section(along));
  }
  result.contact_length = std::isfinite(neck) ? neck : 0.0;
  detail::set_contact_angle(result, both.volume);
  return result;
}

namespace detail {

fabcore::Index group_index(const fabcore::MeshData& mesh, const std::string& group) {
  const auto found = std::find(mesh.group_names.begin(), mesh.group_names.end(), group);
  if (found == mesh.group_names.end()) throw fabcore::InputError("the surface mesh has no group " + group);
  return static_cast<fabcore::Index>(found - mesh.group_names.begin());
}

std::vector<Eigen::Vector3d> group_vertices(const fabcore::MeshData& mesh, const std::string& group) {
  const fabcore::Index wanted = group_index(mesh, group);
  std::vector<char> used(mesh.positions.size(), 0);
  for (std::size_t f = 0; f < mesh.num_faces(); ++f)
    if (mesh.face_groups[f] == wanted)
      for (fabcore::Index c = mesh.face_offsets[f]; c < mesh.face_offsets[f + 1]; ++c) used[mesh.face_vertices[c]] = 1;
  std::vector<Eigen::Vector3d> vertices;
  for (std::size_t v = 0; v < used.size(); ++v)
    if (used[v]) vertices.push_back(mesh.positions[v]);
  return vertices;
}

SoupMeasures group_measures(const fabcore::MeshData& mesh, const std::string& group) {
  SoupMeasures measures;
  const fabcore::Index wanted = group_index(mesh, group);
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    if (mesh.face_groups[f] != wanted) continue;
    const Eigen::Vector3d& a = mesh.positions[mesh.face_vertices[mesh.face_offsets[f]]];
    for (fabcore::Index c = mesh.face_offsets[f] + 1; c + 1 < mesh.face_offsets[f + 1]; ++c) {
      const Eigen::Vector3d& b = mesh.positions[mesh.face_vertices[c]];
      const Eigen::Vector3d& d = mesh.positions[mesh.face_vertices[c + 1]];
      const double v = a.dot(b.cross(d)) / 6.0;
      measures.area += 0.5 * (b - a).cross(d - a).norm();
      measures.volume += v;
      moment += v * (a + b + d) / 4.0;
    }
  }
  if (measures.volume != 0.0) measures.centroid = moment / measures.volume;
  return measures;
}

}  // namespace detail
}  // namespace biofab
