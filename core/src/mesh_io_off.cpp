// Object File Format (OFF, with the COFF / NOFF / STOFF variants whose extra vertex columns
// are ignored): header, counts, one vertex per line, one face per line ("n i1 .. in",
// optional colour columns after the indices ignored). Comments start with '#'.
#include "mesh_io_internal.h"

#include <algorithm>
#include <cmath>

namespace fabcore::mesh_io_internal {
namespace {

// "OFF" with the optional prefixes ST, C, N, 4 and n of the Geomview specification.
bool is_off_keyword(std::string_view word, bool& higher_dimension) {
  if (word.size() < 3 || word.substr(word.size() - 3) != "OFF") return false;
  std::string_view prefix = word.substr(0, word.size() - 3);
  if (prefix.substr(0, 2) == "ST") prefix.remove_prefix(2);
  for (const char flag : {'C', 'N', '4', 'n'})
    if (!prefix.empty() && prefix.front() == flag) {
      if (flag == '4' || flag == 'n') higher_dimension = true;
      prefix.remove_prefix(1);
    }
  return prefix.empty();
}

class OffReader {
public:
  OffReader(const std::string& path, std::string_view text)
      : path_(path), text_size_(text.size()), lines_(text) {}

  MeshData read() {
    std::string_view line;
    if (!next_content_line(line)) fail(path_, "the file has no content, only comments");
    std::string_view keyword;
    next_token(line, keyword);
    bool higher_dimension = false;
    if (!is_off_keyword(keyword, higher_dimension))
      fail_here("not an OFF file: the first line must be 'OFF', found " + quote(keyword));
    if (higher_dimension)
      fail_here("only 3D OFF files are supported, not " + quote(keyword));
    std::string_view rest = line, token;
    if (next_token(rest, token) && token == "BINARY")
      fail_here("binary OFF files are not supported (convert the file to ASCII OFF or PLY)");
    if (trim(line).empty() && !next_content_line(line))
      fail_here("unexpected end of file: the counts line 'vertices faces edges' is missing");
    read_counts(line);

    MeshData mesh;
    // The counts come from the file: reserve no more than the bytes can hold
    // (a vertex line has at least 6 bytes, a face line at least 8).
    mesh.positions.reserve(std::min<std::size_t>(num_vertices_, text_size_ / 6));
    for (std::size_t v = 0; v < num_vertices_; ++v) {
      if (!next_content_line(line)) truncated(v, 0);
      Eigen::Vector3d position;
      for (int axis = 0; axis < 3; ++axis) position[axis] = read_coordinate(line, axis);
      mesh.positions.push_back(position);
    }
    if (num_faces_ > 0) {
      mesh.face_offsets.reserve(std::min<std::size_t>(num_faces_, text_size_ / 8) + 1);
      mesh.face_offsets.push_back(0);
    }
    for (std::size_t f = 0; f < num_faces_; ++f) {
      if (!next_content_line(line)) truncated(num_vertices_, f);
      read_face(line, mesh);
    }
    if (next_content_line(line))
      fail_here("more data after the " + std::to_string(num_vertices_) + " vertices and " +
                std::to_string(num_faces_) + " faces the header on line " +
                std::to_string(counts_line_) + " declares: fix the counts");
    return mesh;
  }

private:
  [[noreturn]] void fail_here(const std::string& what) const {
    fail_at_line(path_, lines_.line_number(), what);
  }

  // The next line with something other than blanks and a comment, comment removed.
  bool next_content_line(std::string_view& line) {
    while (lines_.next(line)) {
      const std::size_t hash = line.find('#');
      if (hash != std::string_view::npos) line = line.substr(0, hash);
      if (!trim(line).empty()) return true;
    }
    return false;
  }

  std::size_t read_count(std::string_view& line, const char* what) {
    std::string_view token;
    if (!next_token(line, token))
      fail_here(std::string("missing the number of ") + what +
                " (the counts line is 'vertices faces edges')");
    long long value = 0;
    if (!parse_integer(token, value) || value < 0)
      fail_here("the number of " + std::string(what) + " " + quote(token) +
                " is not a non-negative integer");
    if (value >= static_cast<long long>(invalid_index))
      fail_here("the number of " + std::string(what) + " " + std::to_string(value) +
                " is too large for 32-bit indices");
    return static_cast<std::size_t>(value);
  }

  void read_counts(std::string_view line) {
    counts_line_ = lines_.line_number();
    num_vertices_ = read_count(line, "vertices");
    num_faces_ = read_count(line, "faces");
    // The edge count is optional in practice and never used.
  }

  [[noreturn]] void truncated(std::size_t vertices_read, std::size_t faces_read) const {
    fail_at_line(path_, lines_.line_number(),
                 "unexpected end of file: the header on line " + std::to_string(counts_line_) +
                     " declares " + std::to_string(num_vertices_) + " vertices and " +
                     std::to_string(num_faces_) + " faces but the file has only " +
                     std::to_string(vertices_read) + " vertices and " +
                     std::to_string(faces_read) + " faces (truncated file or wrong counts)");
  }

  double read_coordinate(std::string_view& line, int axis) {
    static const char* const names[] = {"x", "y", "z"};
    std::string_view token;
    if (!next_token(line, token))
      fail_here(std::string("vertex line has no ") + names[axis] +
                " coordinate (a vertex line is 'x y z')");
    double value = 0.0;
    if (!parse_double(token, value))
      fail_here(quote(token) + " is not a number (vertex " + names[axis] + " coordinate)");
    if (!std::isfinite(value))
      fail_here(std::string("vertex ") + names[axis] + " coordinate " + quote(token) +
                " is not finite: every coordinate must be a finite number");
    return value;
  }

  void read_face(std::string_view line, MeshData& mesh) {
    std::string_view token;
    next_token(line, token);
    long long size = 0;
    if (!parse_integer(token, size))
      fail_here(quote(token) + " is not an integer (the number of vertices of the face)");
    if (size < 3)
      fail_here("face has " + std::to_string(size) + " vertices (a face needs at least 3)");
    if (mesh.face_vertices.size() + static_cast<unsigned long long>(size) >= invalid_index)
      fail_here("too many face corners for 32-bit indices");
    for (long long i = 0; i < size; ++i) {
      if (!next_token(line, token))
        fail_here("face declares " + std::to_string(size) + " vertices but lists only " +
                  std::to_string(i));
      long long index = 0;
      if (!parse_integer(token, index))
        fail_here(quote(token) + " is not an integer (face vertex index)");
      if (index < 0 || static_cast<unsigned long long>(index) >= num_vertices_)
        fail_here("face index " + std::to_string(index) + " out of range (the file has " +
                  std::to_string(num_vertices_) + " vertices; OFF indices start at 0)");
      mesh.face_vertices.push_back(static_cast<Index>(index));
    }
    // Anything after the indices is a colour and is ignored.
    mesh.face_offsets.push_back(static_cast<Index>(mesh.face_vertices.size()));
  }

  const std::string& path_;
  std::size_t text_size_;
  LineScanner lines_;
  std::size_t num_vertices_ = 0;
  std::size_t num_faces_ = 0;
  std::size_t counts_line_ = 0;
};

}  // namespace

MeshData read_off(const std::string& path, std::string_view text) {
  return OffReader(path, text).read();
}

std::string serialise_off(const MeshData& mesh) {
  std::string out;
  out.reserve(mesh.num_vertices() * 60 + mesh.face_vertices.size() * 12 + mesh.num_faces() * 4 +
              64);
  out += "OFF\n";
  append_integer(out, static_cast<long long>(mesh.num_vertices()));
  out += ' ';
  append_integer(out, static_cast<long long>(mesh.num_faces()));
  out += " 0\n";
  for (const auto& position : mesh.positions) {
    append_double(out, position.x());
    out += ' ';
    append_double(out, position.y());
    out += ' ';
    append_double(out, position.z());
    out += '\n';
  }
  append_counted_faces(out, mesh);
  return out;
}

}  // namespace fabcore::mesh_io_internal
