// Building the field graph (see paths.h): node directions, candidate steps, arcs with
// their costs, the distance to the boundary and the boundary nodes' roles. The landmark
// table is built in landmarks.cpp.
#include "devfab/paths.h"

#include "paths/diamonds_internal.h"

#include "fabcore/constants.h"
#include "fabcore/error.h"
#include "fabcore/kd_tree.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace devfab {
namespace {

// Node 4 v + d follows the d-th quarter turn of the cross of vertex v.
std::vector<Eigen::Vector3d> node_directions(const CrossField& field) {
  const std::size_t vertex_count = field.vertex_direction.size();
  std::vector<Eigen::Vector3d> direction(4 * vertex_count);
  for (Index v = 0; v < vertex_count; ++v) {
    const Eigen::Vector3d& d = field.vertex_direction[v];
    const Eigen::Vector3d q = field.vertex_normal[v].cross(d);
    direction[4 * v] = d;
    direction[4 * v + 1] = q;
    direction[4 * v + 2] = -d;
    direction[4 * v + 3] = -q;
  }
  return direction;
}

// Vertices a step from vertex v may go to: entries [offsets[v], offsets[v + 1]) of targets.
struct Steps {
  std::vector<Index> offsets;
  std::vector<Index> targets;
};

// Each vertex's one-ring neighbours, and the far corners of the diamonds across its
// opposite edges. The diamond steps give the graph directions between the edges, so a path
// can run straight where the mesh edges zig-zag.
Steps candidate_steps(const TriangleSurface& surface) {
  const std::size_t vertex_count = surface.num_vertices();
  Steps steps;
  steps.offsets.assign(vertex_count + 1, 0);
  for (Index v = 0; v < vertex_count; ++v) {
    for (Index k = surface.ring_offsets[v]; k < surface.ring_offsets[v + 1]; ++k) {
      steps.targets.push_back(surface.ring_vertices[k]);
      const Index f = surface.ring_faces[k];
      if (f == invalid_index) continue;
      const Index next = k + 1 < surface.ring_offsets[v + 1] ? k + 1 : surface.ring_offsets[v];
      const Index w = surface.ring_vertices[k], x = surface.ring_vertices[next];
      const Index far = internal::diamond_corner(surface, f, w, x);
      if (far != invalid_index && far != v) steps.targets.push_back(far);
    }
    steps.offsets[v + 1] = static_cast<Index>(steps.targets.size());
  }
  return steps;
}

struct Arcs {
  std::vector<Index> offsets;
  std::vector<Index> targets;
  std::vector<double> costs;
  std::vector<float> angles, lengths;
};

// A node's arcs: the steps that lie within the maximum angle of its direction, each to the
// node of the target vertex that turns least from it, at a cost that grows with the angle.
Arcs field_arcs(const TriangleSurface& surface, const CrossField& field, const std::vector<Eigen::Vector3d>& direction,
                const Steps& steps, const GraphOptions& options) {
  const std::size_t vertex_count = surface.num_vertices();
  // A singular vertex has no field direction to follow: no arc enters it.
  std::vector<std::uint8_t> singular(vertex_count, 0);
  for (const Singularity& s : field.singularities) singular[s.vertex] = 1;
  const double maximum_angle = options.maximum_angle_degrees * fabcore::pi / 180.0;
  const double cos_maximum = std::cos(maximum_angle);
  Arcs arcs;
  arcs.offsets.assign(4 * vertex_count + 1, 0);
  for (Index v = 0; v < vertex_count; ++v) {
    const Eigen::Vector3d& n = field.vertex_normal[v];
    for (int d = 0; d < 4; ++d) {
      const Index node = 4 * v + static_cast<Index>(d);
      const Eigen::Vector3d& heading = direction[node];
      for (Index k = steps.offsets[v]; k < steps.offsets[v + 1]; ++k) {
        const Index w = steps.targets[k];
        if (singular[w]) continue;
        const Eigen::Vector3d edge = surface.positions[w] - surface.positions[v];
        Eigen::Vector3d tangent = edge - edge.dot(n) * n;
        const double tangent_length = tangent.norm();
        if (tangent_length <= 0.0) continue;
        tangent /= tangent_length;
        const double cosine = std::clamp(tangent.dot(heading), -1.0, 1.0);
        if (cosine < cos_maximum) continue;
        const double angle = std::acos(cosine);
        int best = 0;
        for (int e = 1; e < 4; ++e)
          if (direction[4 * w + e].dot(heading) > direction[4 * w + best].dot(heading)) best = e;
        const double ratio = angle / maximum_angle;
        arcs.targets.push_back(4 * w + static_cast<Index>(best));
        arcs.costs.push_back(edge.norm() * (1.0 + options.deviation_penalty * ratio * ratio));
        arcs.angles.push_back(static_cast<float>(angle));
        arcs.lengths.push_back(static_cast<float>(edge.norm()));
      }
      arcs.offsets[node + 1] = static_cast<Index>(arcs.targets.size());
    }
  }
  return arcs;
}

// Straight-line distance to the boundary: a lower bound of what a border path still has
// to go, which lets its search aim at the boundary.
std::vector<double> boundary_distances(const TriangleSurface& surface) {
  const std::size_t vertex_count = surface.num_vertices();
  std::vector<double> distance(vertex_count, 0.0);
  std::vector<Eigen::Vector3d> boundary_points;
  for (Index v = 0; v < vertex_count; ++v)
    if (surface.vertex_on_boundary[v]) boundary_points.push_back(surface.positions[v]);
  if (!boundary_points.empty()) {
    const fabcore::KdTree tree(boundary_points);
    const std::vector<Index> nearest = tree.knn_all(surface.positions, 1);
    for (Index v = 0; v < vertex_count; ++v) distance[v] = (surface.positions[v] - boundary_points[nearest[v]]).norm();
  }
  return distance;
}

// 1 for a boundary node whose direction points into the surface (within 45 degrees of the
// tangent direction across the boundary), 2 for one that points out of it, 0 otherwise.
std::vector<std::uint8_t> boundary_roles(const TriangleSurface& surface, const CrossField& field,
                                         const std::vector<Eigen::Vector3d>& direction) {
  const std::size_t vertex_count = surface.num_vertices();
  std::vector<std::uint8_t> role(4 * vertex_count, 0);
  const double cos_role = std::cos(fabcore::pi / 4.0);
  for (Index v = 0; v < vertex_count; ++v) {
    if (!surface.vertex_on_boundary[v]) continue;
    const Index first = surface.ring_vertices[surface.ring_offsets[v]];
    const Index last = surface.ring_vertices[surface.ring_offsets[v + 1] - 1];
    const Eigen::Vector3d inward =
        field.vertex_normal[v].cross(surface.positions[first] - surface.positions[last]).normalized();
    for (int d = 0; d < 4; ++d) {
      const double c = direction[4 * v + d].dot(inward);
      if (c > cos_role) role[4 * v + d] = 1;
      if (c < -cos_role) role[4 * v + d] = 2;
    }
  }
  return role;
}

}  // namespace

FieldGraph::FieldGraph(const TriangleSurface& surface, const CrossField& field, const GraphOptions& options)
    : surface_(&surface) {
  if (field.vertex_direction.size() != surface.num_vertices())
    throw fabcore::InputError("field graph: the cross-field does not belong to this surface");
  direction_ = node_directions(field);
  Arcs arcs = field_arcs(surface, field, direction_, candidate_steps(surface), options);
  arc_offsets_ = std::move(arcs.offsets);
  arc_targets_ = std::move(arcs.targets);
  arc_costs_ = std::move(arcs.costs);
  arc_angles_ = std::move(arcs.angles);
  arc_lengths_ = std::move(arcs.lengths);
  boundary_distance_ = boundary_distances(surface);
  role_ = boundary_roles(surface, field, direction_);
  compute_landmarks(std::min<std::size_t>(options.landmarks, 16));
}

}  // namespace devfab
