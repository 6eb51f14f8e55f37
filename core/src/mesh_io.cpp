// Format dispatch, the atomic file writer and the helpers every mesh format shares.
#include "fabcore/mesh_io.h"
#include "fabcore/memory.h"

#include "mesh_io_internal.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace fabcore {
namespace mesh_io_internal {

std::string read_whole_file(const std::string& path) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error))
    fail(path, "is a folder, not a mesh file");
  std::ifstream stream(path, std::ios::binary);
  if (!stream) {
    const int code = errno;
    fail(path, std::string("cannot open the file: ") + std::strerror(code) +
                   " (check the path and the permissions)");
  }
  stream.seekg(0, std::ios::end);
  const std::streamoff size = stream.tellg();
  if (size < 0) fail(path, "cannot determine the file size");
  // The bytes, then the mesh parsed from them (a vertex or face record holds about as many
  // bytes in memory as in the file, twice that for the shortest text records).
  require_memory(3.0 * static_cast<double>(size),
                 path + ": reading a mesh file of " + memory_text(static_cast<double>(size)),
                 "simplify or split the mesh first, or set FAB_MEMORY_LIMIT to the bytes this job may use");
  stream.seekg(0, std::ios::beg);
  std::string bytes(static_cast<std::size_t>(size), '\0');
  if (size > 0) stream.read(bytes.data(), size);
  if (!stream || stream.gcount() != size) fail(path, "cannot read the whole file");
  if (bytes.empty()) fail(path, "the file is empty");
  return bytes;
}

void fail_at_line(const std::string& path, std::size_t line, const std::string& what) {
  throw InputError(path + ":" + std::to_string(line) + ": " + what);
}

void fail_at_offset(const std::string& path, std::size_t offset, const std::string& what) {
  throw InputError(path + ": byte offset " + std::to_string(offset) + ": " + what);
}

void fail(const std::string& path, const std::string& what) {
  throw InputError(path + ": " + what);
}

std::string quote(std::string_view token) {
  constexpr std::size_t max_length = 40;
  std::string out = "'";
  for (std::size_t i = 0; i < token.size() && i < max_length; ++i) {
    const unsigned char c = static_cast<unsigned char>(token[i]);
    out += (c >= 32 && c < 127) ? static_cast<char>(c) : '?';
  }
  if (token.size() > max_length) out += "...";
  out += "'";
  return out;
}

void check_mesh_for_writing(const std::string& path, const MeshData& mesh) {
  const auto refuse = [&](const std::string& what) {
    throw InputError("cannot write " + path + ": " + what);
  };
  const std::size_t num_vertices = mesh.num_vertices();
  for (std::size_t v = 0; v < num_vertices; ++v)
    if (!mesh.positions[v].allFinite())
      refuse("vertex " + std::to_string(v) + " has a non-finite coordinate");

  if (!mesh.face_offsets.empty()) {
    if (mesh.face_offsets.front() != 0) refuse("face_offsets must start at 0");
    if (mesh.face_offsets.back() != mesh.face_vertices.size())
      refuse("face_offsets must end at face_vertices.size() (" +
             std::to_string(mesh.face_vertices.size()) + ")");
    for (std::size_t f = 0; f + 1 < mesh.face_offsets.size(); ++f) {
      if (mesh.face_offsets[f + 1] < mesh.face_offsets[f])
        refuse("face_offsets decreases at face " + std::to_string(f));
      if (mesh.face_offsets[f + 1] - mesh.face_offsets[f] < 3)
        refuse("face " + std::to_string(f) + " has " +
               std::to_string(mesh.face_offsets[f + 1] - mesh.face_offsets[f]) +
               " vertices (a face needs at least 3)");
    }
  } else if (!mesh.face_vertices.empty()) {
    refuse("face_vertices is not empty but face_offsets is");
  }
  for (std::size_t i = 0; i < mesh.face_vertices.size(); ++i)
    if (mesh.face_vertices[i] >= num_vertices)
      refuse("face corner " + std::to_string(i) + " has the vertex index " +
             std::to_string(mesh.face_vertices[i]) + " but the mesh has " +
             std::to_string(num_vertices) + " vertices");

  if (!mesh.face_texcoords.empty()) {
    if (mesh.face_texcoords.size() != mesh.face_vertices.size())
      refuse("face_texcoords has " + std::to_string(mesh.face_texcoords.size()) +
             " entries but face_vertices has " + std::to_string(mesh.face_vertices.size()));
    for (std::size_t i = 0; i < mesh.face_texcoords.size(); ++i)
      if (mesh.face_texcoords[i] != invalid_index && mesh.face_texcoords[i] >= mesh.texcoords.size())
        refuse("face corner " + std::to_string(i) + " has the texcoord index " +
               std::to_string(mesh.face_texcoords[i]) + " but the mesh has " +
               std::to_string(mesh.texcoords.size()) + " texcoords");
  }
  for (std::size_t t = 0; t < mesh.texcoords.size(); ++t)
    if (!mesh.texcoords[t].allFinite())
      refuse("texcoord " + std::to_string(t) + " is not finite");

  if (!mesh.face_groups.empty()) {
    if (mesh.face_groups.size() != mesh.num_faces())
      refuse("face_groups has " + std::to_string(mesh.face_groups.size()) + " entries for " +
             std::to_string(mesh.num_faces()) + " faces");
    for (std::size_t f = 0; f < mesh.face_groups.size(); ++f)
      if (mesh.face_groups[f] >= mesh.group_names.size())
        refuse("face " + std::to_string(f) + " is in group " +
               std::to_string(mesh.face_groups[f]) + " but there are " +
               std::to_string(mesh.group_names.size()) + " group names");
  }
  for (const auto& name : mesh.group_names)
    if (name.find_first_of("\r\n") != std::string::npos)
      refuse("the group name " + quote(name) + " contains a line break");

  for (const auto& property : mesh.vertex_properties) {
    if (property.values.size() != num_vertices)
      refuse("vertex property '" + property.name + "' has " +
             std::to_string(property.values.size()) + " values for " +
             std::to_string(num_vertices) + " vertices");
    if (property.name.empty() ||
        std::any_of(property.name.begin(), property.name.end(), [](char c) {
          return std::isspace(static_cast<unsigned char>(c)) != 0;
        }))
      refuse("vertex property name " + quote(property.name) +
             " must be a non-empty word without spaces");
    if (property.name == "x" || property.name == "y" || property.name == "z")
      refuse("vertex property '" + property.name + "' clashes with the position coordinate");
  }
  for (std::size_t a = 0; a < mesh.vertex_properties.size(); ++a)
    for (std::size_t b = a + 1; b < mesh.vertex_properties.size(); ++b)
      if (mesh.vertex_properties[a].name == mesh.vertex_properties[b].name)
        refuse("two vertex properties are called '" + mesh.vertex_properties[a].name + "'");
}

}  // namespace mesh_io_internal

namespace {

using namespace mesh_io_internal;

std::string lower_extension(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return extension;
}

[[noreturn]] void unknown_extension(const std::string& path, const std::string& extension) {
  fail(path, "unknown mesh file extension " + quote(extension.empty() ? "(none)" : extension) +
                 " (use .obj, .off or .ply)");
}

// Unique within this process (counter) and across processes (pid) and runs (clock).
std::string temporary_name(const std::string& path) {
  static std::atomic<unsigned long long> counter{0};
  const auto ticks = static_cast<unsigned long long>(
      std::chrono::steady_clock::now().time_since_epoch().count());
  return path + ".tmp." + std::to_string(static_cast<long long>(::getpid())) + "." +
         std::to_string(counter.fetch_add(1)) + "." + std::to_string(ticks % 1000000007ull);
}

}  // namespace

MeshData read_mesh(const std::string& path) {
  const std::string extension = lower_extension(path);
  if (extension != ".obj" && extension != ".off" && extension != ".ply")
    unknown_extension(path, extension);
  const std::string bytes = read_whole_file(path);
  if (extension == ".obj") return read_obj(path, bytes);
  if (extension == ".off") return read_off(path, bytes);
  return read_ply(path, bytes);
}

void write_mesh(const std::string& path, const MeshData& mesh) {
  const std::string extension = lower_extension(path);
  if (extension == ".obj") return write_mesh(path, mesh, MeshFormat::Obj);
  if (extension == ".off") return write_mesh(path, mesh, MeshFormat::Off);
  if (extension == ".ply") return write_mesh(path, mesh, MeshFormat::PlyBinary);
  unknown_extension(path, extension);
}

void write_mesh(const std::string& path, const MeshData& mesh, MeshFormat format) {
  check_mesh_for_writing(path, mesh);
  switch (format) {
    case MeshFormat::Obj: return write_file_atomic(path, serialise_obj(mesh));
    case MeshFormat::Off: return write_file_atomic(path, serialise_off(mesh));
    case MeshFormat::PlyAscii: return write_file_atomic(path, serialise_ply(path, mesh, false));
    case MeshFormat::PlyBinary: return write_file_atomic(path, serialise_ply(path, mesh, true));
  }
  throw InputError("cannot write " + path + ": unknown mesh format");
}

void write_file_atomic(const std::string& path, const std::string& contents) {
  if (path.empty()) throw InputError("cannot write a file with an empty path");
  const std::string temporary = temporary_name(path);
  const auto give_up = [&](const std::string& why) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw InputError("cannot write " + path + ": " + why);
  };
  {
    errno = 0;
    std::ofstream stream(temporary, std::ios::binary | std::ios::trunc);
    if (!stream) {
      const int code = errno;
      give_up(std::string(code != 0 ? std::strerror(code) : "cannot create the file") +
              " (check that the folder exists and is writable)");
    }
    stream.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    stream.flush();
    if (!stream) {
      const int code = errno;
      give_up(std::string("writing failed: ") + (code != 0 ? std::strerror(code) : "stream error") +
              " (is the disk full?)");
    }
    stream.close();
    if (stream.fail()) give_up("closing the file failed (is the disk full?)");
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) give_up("cannot move the finished file into place: " + error.message());
}

}  // namespace fabcore
