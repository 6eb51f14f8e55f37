// Pieces the mesh readers and writers share: whole-file reading, line and token scanning,
// number parsing and formatting with std::from_chars / std::to_chars, error messages in the
// form "file:line: what was wrong", and the check a mesh passes before it is written.
#pragma once

#include "fabcore/error.h"
#include "fabcore/mesh_data.h"

#include <charconv>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace fabcore::mesh_io_internal {

// The whole file as bytes. Throws InputError for a missing, unreadable or empty file.
std::string read_whole_file(const std::string& path);

[[noreturn]] void fail_at_line(const std::string& path, std::size_t line, const std::string& what);
[[noreturn]] void fail_at_offset(const std::string& path, std::size_t offset,
                                 const std::string& what);
[[noreturn]] void fail(const std::string& path, const std::string& what);

// A token as it may appear in a message: at most 40 characters, non-printable bytes as '?'.
std::string quote(std::string_view token);

// Splits text into lines (without "\n" or "\r\n") and counts them from 1.
class LineScanner {
public:
  explicit LineScanner(std::string_view text) : text_(text) {}

  bool next(std::string_view& line) {
    if (position_ >= text_.size()) return false;
    std::size_t end = text_.find('\n', position_);
    if (end == std::string_view::npos) end = text_.size();
    line = text_.substr(position_, end - position_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    position_ = end + 1;
    ++line_number_;
    return true;
  }
  std::size_t line_number() const { return line_number_; }
  // Byte offset just past the last line returned.
  std::size_t position() const { return position_ < text_.size() ? position_ : text_.size(); }

private:
  std::string_view text_;
  std::size_t position_ = 0;
  std::size_t line_number_ = 0;
};

inline bool is_blank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

// Takes the next whitespace-separated token off the front of `line`; false when none is left.
inline bool next_token(std::string_view& line, std::string_view& token) {
  std::size_t begin = 0;
  while (begin < line.size() && is_blank(line[begin])) ++begin;
  if (begin == line.size()) {
    line = std::string_view();
    return false;
  }
  std::size_t end = begin;
  while (end < line.size() && !is_blank(line[end])) ++end;
  token = line.substr(begin, end - begin);
  line.remove_prefix(end);
  return true;
}

inline std::string_view trim(std::string_view text) {
  while (!text.empty() && is_blank(text.front())) text.remove_prefix(1);
  while (!text.empty() && is_blank(text.back())) text.remove_suffix(1);
  return text;
}

// The whole token must be the number (a leading '+' is allowed). Non-finite values parse;
// callers decide whether they are acceptable.
inline bool parse_double(std::string_view token, double& value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const char* end = token.data() + token.size();
  const auto result = std::from_chars(token.data(), end, value);
  return result.ec == std::errc() && result.ptr == end;
}

inline bool parse_float(std::string_view token, float& value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const char* end = token.data() + token.size();
  const auto result = std::from_chars(token.data(), end, value);
  return result.ec == std::errc() && result.ptr == end;
}

inline bool parse_integer(std::string_view token, long long& value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const char* end = token.data() + token.size();
  const auto result = std::from_chars(token.data(), end, value);
  return result.ec == std::errc() && result.ptr == end;
}

// Shortest text that reads back to the same double (std::to_chars round-trip guarantee).
inline void append_double(std::string& out, double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out.append(buffer, result.ptr);
}

inline void append_float(std::string& out, float value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out.append(buffer, result.ptr);
}

inline void append_integer(std::string& out, long long value) {
  char buffer[24];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out.append(buffer, result.ptr);
}

// One line per face, "count i0 i1 ...": the face section of OFF and ASCII PLY files.
inline void append_counted_faces(std::string& out, const MeshData& mesh) {
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    append_integer(out, static_cast<long long>(mesh.face_size(f)));
    for (Index i = mesh.face_offsets[f]; i < mesh.face_offsets[f + 1]; ++i) {
      out += ' ';
      append_integer(out, mesh.face_vertices[i]);
    }
    out += '\n';
  }
}

// Throws InputError naming `path` if the mesh is not consistent enough to be written and
// read back: offsets, indices in range, faces of at least 3 vertices, finite positions,
// texcoord, group and property arrays of the right sizes.
void check_mesh_for_writing(const std::string& path, const MeshData& mesh);

// Format readers and serialisers (one file per format).
MeshData read_obj(const std::string& path, std::string_view text);
MeshData read_off(const std::string& path, std::string_view text);
MeshData read_ply(const std::string& path, std::string_view bytes);

std::string serialise_obj(const MeshData& mesh);
std::string serialise_off(const MeshData& mesh);
std::string serialise_ply(const std::string& path, const MeshData& mesh, bool binary);

}  // namespace fabcore::mesh_io_internal
