// What the surface stage shares between its OpenVDB part (level_sets.cpp) and the rest.
#pragma once

#include "fabcore/mesh_data.h"

#include <string>

namespace biofab::detail {

struct SoupMeasures {
  double area = 0.0;
  double volume = 0.0;  // signed: positive for outward normals
};
// Area and enclosed volume of the faces of group `group` of `mesh` (fanned from their first
// vertex), the measures of core's HalfedgeMesh without building its topology.
SoupMeasures group_measures(const fabcore::MeshData& mesh, const std::string& group);

}  // namespace biofab::detail
