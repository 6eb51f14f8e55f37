// What the surface stage shares between its OpenVDB part (level_sets.cpp) and the rest.
#pragma once

#include "fabcore/mesh_data.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace biofab::detail {

struct SoupMeasures {
  double area = 0.0;
  double volume = 0.0;  // signed: positive for outward normals
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // of the enclosed volume
};
// Area, enclosed volume and its centroid of the faces of group `group` of `mesh` (fanned from
// their first vertex), the measures of core's HalfedgeMesh without building its topology.
// fabcore::InputError when `mesh` has no such group.
SoupMeasures group_measures(const fabcore::MeshData& mesh, const std::string& group);
// The index of group `group` of `mesh`; fabcore::InputError when it has none.
fabcore::Index group_index(const fabcore::MeshData& mesh, const std::string& group);
// The positions of the vertices the faces of group `group` use, in index order.
std::vector<Eigen::Vector3d> group_vertices(const fabcore::MeshData& mesh, const std::string& group);

}  // namespace biofab::detail
