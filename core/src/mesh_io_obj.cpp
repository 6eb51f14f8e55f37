// Wavefront OBJ: `v`, `vt`, `f` (v, v/vt, v//vn, v/vt/vn, negative relative indices),
// `o` / `g` groups. Normals, materials, smoothing groups and free-form statements are
// accepted and ignored.
#include "mesh_io_internal.h"

#include <array>
#include <cmath>
#include <unordered_map>
#include <vector>

namespace fabcore::mesh_io_internal {
namespace {

bool is_ignored_statement(std::string_view keyword) {
  static constexpr std::array<std::string_view, 34> ignored = {
      "vn",    "vp",         "mtllib",     "usemtl", "s",     "l",        "p",
      "cstype", "deg",       "bmat",       "step",   "curv",  "curv2",    "surf",
      "parm",  "trim",       "hole",       "scrv",   "sp",    "end",      "con",
      "mg",    "bevel",      "c_interp",   "d_interp", "lod", "usemap",   "maplib",
      "shadow_obj", "trace_obj", "ctech",  "stech",  "call",  "csh"};
  for (const auto& word : ignored)
    if (keyword == word) return true;
  return false;
}

// An index that points past the elements defined so far; OBJ allows it as long as the
// element appears later in the file, so it is checked once the whole file is read.
struct ForwardReference {
  std::size_t line;
  long long index;  // as written (1-based)
  bool texcoord;
};

class ObjReader {
public:
  ObjReader(const std::string& path, std::string_view text) : path_(path), lines_(text) {}

  MeshData read() {
    std::string_view line;
    while (lines_.next(line)) {
      const std::size_t hash = line.find('#');
      if (hash != std::string_view::npos) line = line.substr(0, hash);
      std::string_view keyword;
      if (!next_token(line, keyword)) continue;
      if (keyword == "v") {
        read_vertex(line);
      } else if (keyword == "f") {
        read_face(line);
      } else if (keyword == "vt") {
        read_texcoord(line);
      } else if (keyword == "g" || keyword == "o") {
        read_group(line);
      } else if (!is_ignored_statement(keyword)) {
        fail_at_line(path_, lines_.line_number(),
                     "unknown statement " + quote(keyword) + " (is this an OBJ file?)");
      }
    }
    finish();
    return std::move(mesh_);
  }

private:
  [[noreturn]] void fail_here(const std::string& what) const {
    fail_at_line(path_, lines_.line_number(), what);
  }

  double read_number(std::string_view& line, const char* what) {
    std::string_view token;
    if (!next_token(line, token)) fail_here(std::string("missing ") + what);
    double value = 0.0;
    if (!parse_double(token, value))
      fail_here(quote(token) + " is not a number (" + what + ")");
    if (!std::isfinite(value))
      fail_here(std::string(what) + " " + quote(token) +
                " is not finite: every coordinate must be a finite number");
    return value;
  }

  void read_vertex(std::string_view line) {
    Eigen::Vector3d position;
    position.x() = read_number(line, "vertex x coordinate");
    position.y() = read_number(line, "vertex y coordinate");
    position.z() = read_number(line, "vertex z coordinate");
    // An optional w or per-vertex colour may follow; they are ignored.
    mesh_.positions.push_back(position);
  }

  void read_texcoord(std::string_view line) {
    Eigen::Vector2d texcoord(0.0, 0.0);
    texcoord.x() = read_number(line, "texture coordinate u");
    std::string_view rest = line, token;
    if (next_token(rest, token)) texcoord.y() = read_number(line, "texture coordinate v");
    mesh_.texcoords.push_back(texcoord);
  }

  void read_group(std::string_view line) {
    std::string name(trim(line));
    if (name.empty()) name = "default";
    current_group_ = group_index(name);
  }

  Index group_index(const std::string& name) {
    const auto found = group_lookup_.find(name);
    if (found != group_lookup_.end()) return found->second;
    const auto index = static_cast<Index>(mesh_.group_names.size());
    mesh_.group_names.push_back(name);
    group_lookup_.emplace(name, index);
    return index;
  }

  // Resolves a 1-based or negative (relative) index against `count` elements defined so far.
  Index resolve(std::string_view token, std::size_t count, bool texcoord) {
    const char* kind = texcoord ? "texture coordinate index" : "face index";
    const char* elements = texcoord ? "texture coordinates" : "vertices";
    long long value = 0;
    if (!parse_integer(token, value))
      fail_here(quote(token) + " is not an integer (" + kind + ")");
    if (value == 0)
      fail_here(std::string(kind) + " 0 is invalid (OBJ indices start at 1; -1 is the last " +
                (texcoord ? "texture coordinate" : "vertex") + ")");
    if (value < 0) {
      const long long resolved = static_cast<long long>(count) + value;
      if (resolved < 0)
        fail_here(std::string(kind) + " " + std::to_string(value) + " out of range (only " +
                  std::to_string(count) + " " + elements + " are defined before this line)");
      return static_cast<Index>(resolved);
    }
    if (value > static_cast<long long>(invalid_index) - 1)
      fail_here(std::string(kind) + " " + std::to_string(value) + " is too large");
    if (static_cast<unsigned long long>(value) > count)
      forward_references_.push_back({lines_.line_number(), value, texcoord});
    return static_cast<Index>(value - 1);
  }

  void read_face(std::string_view line) {
    corner_vertices_.clear();
    corner_texcoords_.clear();
    bool any_texcoord = false;
    std::string_view token;
    while (next_token(line, token)) {
      const std::size_t first_slash = token.find('/');
      const std::string_view vertex_part = token.substr(0, first_slash);
      std::string_view texcoord_part;
      if (first_slash != std::string_view::npos) {
        const std::string_view rest = token.substr(first_slash + 1);
        const std::size_t second_slash = rest.find('/');
        texcoord_part = rest.substr(0, second_slash);
        if (second_slash != std::string_view::npos) {
          const std::string_view normal_part = rest.substr(second_slash + 1);
          long long ignored = 0;
          if (!normal_part.empty() && !parse_integer(normal_part, ignored))
            fail_here("bad face corner " + quote(token) +
                      " (expected v, v/vt, v//vn or v/vt/vn with integer indices)");
        }
      }
      if (vertex_part.empty())
        fail_here("bad face corner " + quote(token) +
                  " (expected v, v/vt, v//vn or v/vt/vn with integer indices)");
      corner_vertices_.push_back(resolve(vertex_part, mesh_.positions.size(), false));
      if (!texcoord_part.empty()) {
        corner_texcoords_.push_back(resolve(texcoord_part, mesh_.texcoords.size(), true));
        any_texcoord = true;
      } else {
        corner_texcoords_.push_back(invalid_index);
      }
    }
    if (corner_vertices_.size() < 3)
      fail_here("face has " + std::to_string(corner_vertices_.size()) +
                " vertices (a face needs at least 3)");
    if (mesh_.face_vertices.size() + corner_vertices_.size() >= invalid_index)
      fail_here("too many face corners for 32-bit indices");
    if (any_texcoord && !has_face_texcoords_) {
      mesh_.face_texcoords.assign(mesh_.face_vertices.size(), invalid_index);
      has_face_texcoords_ = true;
    }
    if (mesh_.face_offsets.empty()) mesh_.face_offsets.push_back(0);
    mesh_.face_vertices.insert(mesh_.face_vertices.end(), corner_vertices_.begin(),
                               corner_vertices_.end());
    if (has_face_texcoords_)
      mesh_.face_texcoords.insert(mesh_.face_texcoords.end(), corner_texcoords_.begin(),
                                  corner_texcoords_.end());
    mesh_.face_offsets.push_back(static_cast<Index>(mesh_.face_vertices.size()));
    mesh_.face_groups.push_back(current_group_);
  }

  void finish() {
    for (const auto& reference : forward_references_) {
      const std::size_t count =
          reference.texcoord ? mesh_.texcoords.size() : mesh_.positions.size();
      if (static_cast<unsigned long long>(reference.index) > count)
        fail_at_line(path_, reference.line,
                     std::string(reference.texcoord ? "texture coordinate index " : "face index ") +
                         std::to_string(reference.index) + " out of range (the file has " +
                         std::to_string(count) +
                         (reference.texcoord ? " texture coordinates)" : " vertices)"));
    }
    if (mesh_.positions.empty())
      fail_at_line(path_, lines_.line_number(),
                   "no vertices found (an OBJ file lists its vertices on 'v x y z' lines)");
    if (mesh_.group_names.empty()) {
      mesh_.face_groups.clear();
    } else {
      Index fallback = invalid_index;
      for (Index& group : mesh_.face_groups)
        if (group == invalid_index) {
          if (fallback == invalid_index) fallback = group_index("default");
          group = fallback;
        }
    }
  }

  const std::string& path_;
  LineScanner lines_;
  MeshData mesh_;
  Index current_group_ = invalid_index;
  bool has_face_texcoords_ = false;
  std::unordered_map<std::string, Index> group_lookup_;
  std::vector<ForwardReference> forward_references_;
  std::vector<Index> corner_vertices_;
  std::vector<Index> corner_texcoords_;
};

}  // namespace

MeshData read_obj(const std::string& path, std::string_view text) {
  return ObjReader(path, text).read();
}

std::string serialise_obj(const MeshData& mesh) {
  std::string out;
  out.reserve(mesh.num_vertices() * 64 + mesh.texcoords.size() * 44 +
              mesh.face_vertices.size() * 16 + mesh.num_faces() * 4 + 128);
  out += "# OBJ written by fabcore: ";
  append_integer(out, static_cast<long long>(mesh.num_vertices()));
  out += " vertices, ";
  append_integer(out, static_cast<long long>(mesh.num_faces()));
  out += " faces\n";
  for (const auto& position : mesh.positions) {
    out += "v ";
    append_double(out, position.x());
    out += ' ';
    append_double(out, position.y());
    out += ' ';
    append_double(out, position.z());
    out += '\n';
  }
  for (const auto& texcoord : mesh.texcoords) {
    out += "vt ";
    append_double(out, texcoord.x());
    out += ' ';
    append_double(out, texcoord.y());
    out += '\n';
  }
  Index group = invalid_index;
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    if (!mesh.face_groups.empty() && mesh.face_groups[f] != group) {
      group = mesh.face_groups[f];
      out += "g ";
      out += mesh.group_names[group];
      out += '\n';
    }
    const std::size_t begin = mesh.face_offsets[f];
    const std::size_t end = mesh.face_offsets[f + 1];
    // A face either has a texture coordinate at every corner or is written without any.
    bool with_texcoords = !mesh.face_texcoords.empty();
    for (std::size_t i = begin; with_texcoords && i < end; ++i)
      if (mesh.face_texcoords[i] == invalid_index) with_texcoords = false;
    out += 'f';
    for (std::size_t i = begin; i < end; ++i) {
      out += ' ';
      append_integer(out, static_cast<long long>(mesh.face_vertices[i]) + 1);
      if (with_texcoords) {
        out += '/';
        append_integer(out, static_cast<long long>(mesh.face_texcoords[i]) + 1);
      }
    }
    out += '\n';
  }
  return out;
}

}  // namespace fabcore::mesh_io_internal
