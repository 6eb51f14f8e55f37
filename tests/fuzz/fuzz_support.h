// What the fuzz targets share: how a finding is reported (a message, then abort(), which
// libFuzzer records as a crash with its input), and the checks of a mesh the readers return.
// A reader either throws fabcore::InputError naming the file or returns a mesh that holds
// every rule of MeshData (mesh_data.h) and of the readers (mesh_io.h).
#pragma once

#include "fabcore/error.h"
#include "fabcore/mesh_data.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

namespace fab_fuzz {

[[noreturn]] inline void finding(const std::string& what) {
  std::fprintf(stderr, "fuzz finding: %s\n", what.c_str());
  std::abort();
}

inline void require(bool holds, const char* what) {
  if (!holds) finding(what);
}

// An InputError must name its source at the start ("<source>:<line>: ..." or "<source>: ...").
inline void check_message(const fabcore::InputError& error, const std::string& source) {
  const std::string message = error.what();
  if (message.rfind(source, 0) != 0) finding("the InputError does not start with '" + source + "': " + message);
}

inline void check_mesh(const fabcore::MeshData& mesh) {
  using fabcore::Index;
  const std::size_t vertices = mesh.num_vertices();
  for (const auto& p : mesh.positions) require(p.allFinite(), "a position is not finite");
  if (mesh.face_offsets.empty()) {
    require(mesh.face_vertices.empty(), "face_vertices without face_offsets");
  } else {
    require(mesh.face_offsets.front() == 0, "face_offsets does not start at 0");
    require(mesh.face_offsets.back() == mesh.face_vertices.size(), "face_offsets does not end at face_vertices.size()");
    for (std::size_t f = 0; f + 1 < mesh.face_offsets.size(); ++f)
      require(mesh.face_offsets[f + 1] >= mesh.face_offsets[f] + 3, "a face with fewer than 3 vertices");
  }
  for (Index v : mesh.face_vertices) require(v < vertices, "a face vertex index out of range");
  if (!mesh.face_texcoords.empty()) {
    require(mesh.face_texcoords.size() == mesh.face_vertices.size(), "face_texcoords not parallel to face_vertices");
    for (Index t : mesh.face_texcoords)
      require(t == fabcore::invalid_index || t < mesh.texcoords.size(), "a texcoord index out of range");
  }
  for (const auto& t : mesh.texcoords) require(t.allFinite(), "a texcoord is not finite");
  if (!mesh.face_groups.empty()) {
    require(mesh.face_groups.size() == mesh.num_faces(), "face_groups not one per face");
    for (Index g : mesh.face_groups) require(g < mesh.group_names.size(), "a face group index out of range");
  }
  for (const auto& property : mesh.vertex_properties)
    require(property.values.size() == vertices, "a vertex property without one value per vertex");
}

// Reads `data` with `reader` (one of mesh_io_internal's read_obj, read_off, read_ply) as the
// file `source`; a returned mesh is checked, an InputError must name the file, anything else
// escapes to libFuzzer as a finding.
template <typename Reader>
void read_and_check(const std::uint8_t* data, std::size_t size, const std::string& source, Reader reader) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    check_mesh(reader(source, bytes));
  } catch (const fabcore::InputError& error) {
    check_message(error, source);
  }
}

}  // namespace fab_fuzz
