#include "fabcore/mesh_data.h"

namespace fabcore {

void MeshData::add_face(std::initializer_list<Index> vertices) {
  add_face(std::vector<Index>(vertices));
}

void MeshData::add_face(const std::vector<Index>& vertices) {
  if (face_offsets.empty()) face_offsets.push_back(0);
  face_vertices.insert(face_vertices.end(), vertices.begin(), vertices.end());
  face_offsets.push_back(static_cast<Index>(face_vertices.size()));
}

const VertexProperty* MeshData::find_property(const std::string& name) const {
  for (const auto& property : vertex_properties)
    if (property.name == name) return &property;
  return nullptr;
}

}  // namespace fabcore
