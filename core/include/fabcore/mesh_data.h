// Plain mesh data as files hold it: positions, polygons (as a compressed list), optional
// texture coordinates, groups and extra per-vertex properties. The readers and writers in
// mesh_io.h produce and consume it; HalfedgeMesh is built from it.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

namespace fabcore {

using Index = std::uint32_t;
inline constexpr Index invalid_index = 0xffffffffu;

// An extra per-vertex (per-point) scalar property, e.g. a velocity component or a
// spheroid id. Values are held as double; `type` is the type written to PLY files.
struct VertexProperty {
  enum class Type { Float32, Float64, Int32, UInt8 };
  std::string name;
  Type type = Type::Float64;
  std::vector<double> values;  // one per vertex
};

struct MeshData {
  std::vector<Eigen::Vector3d> positions;

  // Polygon f has the vertices face_vertices[face_offsets[f] .. face_offsets[f+1]).
  // face_offsets has num_faces() + 1 entries (or is empty for a point cloud).
  std::vector<Index> face_offsets;
  std::vector<Index> face_vertices;

  // Optional texture coordinates (OBJ `vt`): when non-empty, face_texcoords is parallel
  // to face_vertices and indexes texcoords (invalid_index for a corner without one).
  std::vector<Eigen::Vector2d> texcoords;
  std::vector<Index> face_texcoords;

  // Optional groups (OBJ `o` / `g`): when non-empty, face_groups has one entry per face
  // indexing group_names.
  std::vector<std::string> group_names;
  std::vector<Index> face_groups;

  std::vector<VertexProperty> vertex_properties;

  std::size_t num_vertices() const { return positions.size(); }
  std::size_t num_faces() const { return face_offsets.empty() ? 0 : face_offsets.size() - 1; }
  std::size_t face_size(std::size_t f) const { return face_offsets[f + 1] - face_offsets[f]; }

  // Appends a polygon; starts face_offsets if needed.
  void add_face(std::initializer_list<Index> vertices);
  void add_face(const std::vector<Index>& vertices);

  // The property called `name`, or nullptr.
  const VertexProperty* find_property(const std::string& name) const;
};

}  // namespace fabcore
