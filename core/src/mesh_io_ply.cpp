// Stanford PLY (Turk 1994), ASCII, binary_little_endian and binary_big_endian. The vertex
// element gives the positions (x, y, z of any scalar type) and keeps every other scalar
// property; the face element gives the polygons (list `vertex_indices` or `vertex_index`);
// every other element and property is skipped. Writers write positions as double so that
// binary files round-trip bit for bit.
#include "mesh_io_internal.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

namespace fabcore::mesh_io_internal {
namespace {

enum class Scalar { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };
enum class Encoding { Ascii, BinaryLittleEndian, BinaryBigEndian };

bool parse_scalar_type(std::string_view name, Scalar& type) {
  struct Entry {
    std::string_view name;
    Scalar type;
  };
  static constexpr Entry table[] = {
      {"char", Scalar::Int8},      {"int8", Scalar::Int8},       {"uchar", Scalar::UInt8},
      {"uint8", Scalar::UInt8},    {"short", Scalar::Int16},     {"int16", Scalar::Int16},
      {"ushort", Scalar::UInt16},  {"uint16", Scalar::UInt16},   {"int", Scalar::Int32},
      {"int32", Scalar::Int32},    {"uint", Scalar::UInt32},     {"uint32", Scalar::UInt32},
      {"float", Scalar::Float32},  {"float32", Scalar::Float32}, {"double", Scalar::Float64},
      {"float64", Scalar::Float64}};
  for (const auto& entry : table)
    if (entry.name == name) {
      type = entry.type;
      return true;
    }
  return false;
}

std::size_t scalar_size(Scalar type) {
  switch (type) {
    case Scalar::Int8:
    case Scalar::UInt8: return 1;
    case Scalar::Int16:
    case Scalar::UInt16: return 2;
    case Scalar::Int32:
    case Scalar::UInt32:
    case Scalar::Float32: return 4;
    case Scalar::Float64: return 8;
  }
  return 8;
}

bool is_integer_type(Scalar type) { return type != Scalar::Float32 && type != Scalar::Float64; }

const char* type_word(Scalar type) {
  switch (type) {
    case Scalar::Int8: return "char";
    case Scalar::UInt8: return "uchar";
    case Scalar::Int16: return "short";
    case Scalar::UInt16: return "ushort";
    case Scalar::Int32: return "int";
    case Scalar::UInt32: return "uint";
    case Scalar::Float32: return "float";
    case Scalar::Float64: return "double";
  }
  return "double";
}

// How a value read from the file is kept: the type a writer would use again for it.
VertexProperty::Type kept_type(Scalar type) {
  switch (type) {
    case Scalar::UInt8: return VertexProperty::Type::UInt8;
    case Scalar::Int8:
    case Scalar::Int16:
    case Scalar::UInt16:
    case Scalar::Int32: return VertexProperty::Type::Int32;
    case Scalar::Float32: return VertexProperty::Type::Float32;
    case Scalar::UInt32:
    case Scalar::Float64: return VertexProperty::Type::Float64;
  }
  return VertexProperty::Type::Float64;
}

bool host_is_little_endian() {
  const std::uint16_t probe = 1;
  unsigned char first = 0;
  std::memcpy(&first, &probe, 1);
  return first == 1;
}

template <typename T>
T load(const char* bytes, bool swap) {
  char buffer[sizeof(T)];
  std::memcpy(buffer, bytes, sizeof(T));
  if (swap) std::reverse(buffer, buffer + sizeof(T));
  T value;
  std::memcpy(&value, buffer, sizeof(T));
  return value;
}

// Every PLY scalar type is exactly representable as a double.
double load_scalar(const char* bytes, Scalar type, bool swap) {
  switch (type) {
    case Scalar::Int8: return load<std::int8_t>(bytes, swap);
    case Scalar::UInt8: return load<std::uint8_t>(bytes, swap);
    case Scalar::Int16: return load<std::int16_t>(bytes, swap);
    case Scalar::UInt16: return load<std::uint16_t>(bytes, swap);
    case Scalar::Int32: return load<std::int32_t>(bytes, swap);
    case Scalar::UInt32: return load<std::uint32_t>(bytes, swap);
    case Scalar::Float32: return load<float>(bytes, swap);
    case Scalar::Float64: return load<double>(bytes, swap);
  }
  return 0.0;
}

struct Property {
  enum class Role { Skip, X, Y, Z, Extra, FaceIndices };
  std::string name;
  Scalar type = Scalar::Float64;
  bool is_list = false;
  Scalar count_type = Scalar::UInt8;
  Role role = Role::Skip;
  std::size_t extra_index = 0;
};

struct Element {
  std::string name;
  unsigned long long count = 0;
  std::vector<Property> properties;
  std::size_t line = 0;
  // Smallest size of one instance in a binary file (a list may be empty).
  std::size_t min_binary_size() const {
    std::size_t size = 0;
    for (const auto& property : properties)
      size += property.is_list ? scalar_size(property.count_type) : scalar_size(property.type);
    return size;
  }
  bool has_lists() const {
    return std::any_of(properties.begin(), properties.end(),
                       [](const Property& property) { return property.is_list; });
  }
};

std::string plural_instances(const Element& element) {
  return std::to_string(element.count) + " '" + element.name + "' elements";
}

class PlyReader {
public:
  PlyReader(const std::string& path, std::string_view bytes)
      : path_(path), bytes_(bytes), lines_(bytes) {}

  MeshData read() {
    read_header();
    assign_roles();
    if (encoding_ == Encoding::Ascii)
      read_ascii_body();
    else
      read_binary_body();
    return std::move(mesh_);
  }

private:
  // ---- header ----------------------------------------------------------------------------

  [[noreturn]] void fail_line(const std::string& what) const {
    fail_at_line(path_, lines_.line_number(), what);
  }

  void read_header() {
    std::string_view line;
    if (!lines_.next(line) || trim(line) != "ply")
      fail_at_line(path_, 1, "not a PLY file: the first line must be 'ply'");
    bool have_format = false;
    while (true) {
      if (!lines_.next(line))
        fail_line("unexpected end of file in the PLY header: 'end_header' is missing");
      std::string_view keyword;
      if (!next_token(line, keyword)) continue;
      if (keyword == "end_header") break;
      if (keyword == "comment" || keyword == "obj_info") continue;
      if (keyword == "format") {
        read_format(line);
        have_format = true;
      } else if (keyword == "element") {
        if (!have_format) fail_line("'element' before the 'format' line");
        read_element(line);
      } else if (keyword == "property") {
        if (elements_.empty()) fail_line("'property' before any 'element' line");
        read_property(line);
      } else {
        fail_line("unknown PLY header keyword " + quote(keyword) +
                  " (expected format, comment, element, property or end_header)");
      }
    }
    if (!have_format) fail_line("the PLY header has no 'format' line");
    data_start_ = lines_.position();
    header_end_line_ = lines_.line_number();
  }

  void read_format(std::string_view line) {
    std::string_view name, version;
    if (!next_token(line, name) || !next_token(line, version))
      fail_line("the format line must be 'format ascii 1.0' or 'format binary_little_endian 1.0'");
    if (name == "ascii")
      encoding_ = Encoding::Ascii;
    else if (name == "binary_little_endian")
      encoding_ = Encoding::BinaryLittleEndian;
    else if (name == "binary_big_endian")
      encoding_ = Encoding::BinaryBigEndian;
    else
      fail_line("unsupported PLY format " + quote(name) +
                " (use ascii, binary_little_endian or binary_big_endian)");
    if (version != "1.0") fail_line("unsupported PLY version " + quote(version) + " (use 1.0)");
  }

  void read_element(std::string_view line) {
    Element element;
    std::string_view name, count;
    if (!next_token(line, name) || !next_token(line, count))
      fail_line("an element line is 'element <name> <count>'");
    long long value = 0;
    if (!parse_integer(count, value) || value < 0)
      fail_line("the count of element '" + std::string(name) + "' " + quote(count) +
                " is not a non-negative integer");
    element.name = std::string(name);
    element.count = static_cast<unsigned long long>(value);
    element.line = lines_.line_number();
    elements_.push_back(std::move(element));
  }

  void read_property(std::string_view line) {
    Property property;
    std::string_view type, name;
    if (!next_token(line, type)) fail_line("a property line is 'property <type> <name>'");
    if (type == "list") {
      std::string_view count_type, item_type;
      if (!next_token(line, count_type) || !next_token(line, item_type))
        fail_line("a list property line is 'property list <count type> <item type> <name>'");
      if (!parse_scalar_type(count_type, property.count_type))
        fail_line("unknown PLY type " + quote(count_type));
      if (!parse_scalar_type(item_type, property.type))
        fail_line("unknown PLY type " + quote(item_type));
      if (!is_integer_type(property.count_type))
        fail_line("the count type of a list must be an integer type, not " + quote(count_type));
      property.is_list = true;
    } else if (!parse_scalar_type(type, property.type)) {
      fail_line("unknown PLY type " + quote(type) +
                " (use char, uchar, short, ushort, int, uint, float, double)");
    }
    if (!next_token(line, name)) fail_line("the property has no name");
    property.name = std::string(name);
    elements_.back().properties.push_back(std::move(property));
  }

  void assign_roles() {
    for (std::size_t e = 0; e < elements_.size(); ++e) {
      Element& element = elements_[e];
      if (element.name == "vertex") {
        if (vertex_element_ != npos)
          fail_at_line(path_, element.line, "a second 'vertex' element");
        vertex_element_ = e;
        if (element.count >= invalid_index)
          fail_at_line(path_, element.line,
                       "too many vertices for 32-bit indices: " + std::to_string(element.count));
        bool have[3] = {false, false, false};
        for (auto& property : element.properties) {
          if (property.is_list) continue;
          if (property.name == "x" || property.name == "y" || property.name == "z") {
            const int axis = property.name[0] - 'x';
            property.role = axis == 0 ? Property::Role::X
                                      : (axis == 1 ? Property::Role::Y : Property::Role::Z);
            have[axis] = true;
          } else {
            property.role = Property::Role::Extra;
            property.extra_index = mesh_.vertex_properties.size();
            VertexProperty extra;
            extra.name = property.name;
            extra.type = kept_type(property.type);
            mesh_.vertex_properties.push_back(std::move(extra));
          }
        }
        if (!have[0] || !have[1] || !have[2])
          fail_at_line(path_, element.line,
                       "the vertex element needs scalar properties x, y and z");
      } else if (element.name == "face") {
        if (face_element_ != npos) fail_at_line(path_, element.line, "a second 'face' element");
        face_element_ = e;
        if (element.count >= invalid_index)
          fail_at_line(path_, element.line,
                       "too many faces for 32-bit indices: " + std::to_string(element.count));
        bool found = false;
        for (auto& property : element.properties)
          if (!found && property.is_list &&
              (property.name == "vertex_indices" || property.name == "vertex_index")) {
            if (!is_integer_type(property.type))
              fail_at_line(path_, element.line,
                           "the face list '" + property.name + "' must have an integer item type");
            property.role = Property::Role::FaceIndices;
            found = true;
          }
        if (!found)
          fail_at_line(path_, element.line,
                       "the face element has no list property 'vertex_indices' (or "
                       "'vertex_index')");
      }
    }
    if (vertex_element_ == npos)
      fail_at_line(path_, header_end_line_, "the PLY header declares no 'vertex' element");
    num_vertices_ = static_cast<std::size_t>(elements_[vertex_element_].count);
  }

  // ---- values ----------------------------------------------------------------------------

  void prepare(const Element& element, std::size_t room) {
    // `room` bounds what a lying count may reserve.
    const std::size_t count = static_cast<std::size_t>(element.count);
    if (&element == &elements_[vertex_element_]) {
      mesh_.positions.assign(count, Eigen::Vector3d::Zero());
      for (auto& extra : mesh_.vertex_properties) extra.values.assign(count, 0.0);
    } else if (face_element_ != npos && &element == &elements_[face_element_] && count > 0) {
      mesh_.face_offsets.reserve(std::min(count, room) + 1);
      mesh_.face_vertices.reserve(3 * std::min(count, room));
      mesh_.face_offsets.push_back(0);
    }
  }

  // Where a value goes; `where` is the location for the message ("line 12" or offset).
  template <typename Fail>
  void store(const Property& property, std::size_t instance, double value, Fail&& fail_here) {
    switch (property.role) {
      case Property::Role::X:
      case Property::Role::Y:
      case Property::Role::Z: {
        const int axis = property.role == Property::Role::X ? 0
                         : property.role == Property::Role::Y ? 1
                                                                : 2;
        if (!std::isfinite(value))
          fail_here("vertex " + std::to_string(instance) + " has a non-finite " +
                    property.name + " coordinate: every coordinate must be a finite number");
        mesh_.positions[instance][axis] = value;
        break;
      }
      case Property::Role::Extra:
        mesh_.vertex_properties[property.extra_index].values[instance] = value;
        break;
      default: break;
    }
  }

  template <typename Fail>
  void check_face_size(double count, Fail&& fail_here) {
    if (count < 3)
      fail_here("face has " + std::to_string(static_cast<long long>(count)) +
                " vertices (a face needs at least 3)");
    if (mesh_.face_vertices.size() + static_cast<std::size_t>(count) >= invalid_index)
      fail_here("too many face corners for 32-bit indices");
  }

  template <typename Fail>
  void add_face_index(double value, Fail&& fail_here) {
    if (!(value >= 0.0 && value < static_cast<double>(num_vertices_)))
      fail_here("face index " + std::to_string(static_cast<long long>(value)) +
                " out of range (the file has " + std::to_string(num_vertices_) +
                " vertices; PLY indices start at 0)");
    mesh_.face_vertices.push_back(static_cast<Index>(value));
  }

  void end_face() {
    mesh_.face_offsets.push_back(static_cast<Index>(mesh_.face_vertices.size()));
  }

  // ---- ASCII -----------------------------------------------------------------------------

  bool next_content_line(std::string_view& line) {
    while (lines_.next(line))
      if (!trim(line).empty()) return true;
    return false;
  }

  // Reads one value; false if the token is not a number of the property's kind.
  static bool ascii_value(std::string_view token, Scalar type, double& value) {
    if (is_integer_type(type)) {
      long long integer = 0;
      if (parse_integer(token, integer)) {
        value = static_cast<double>(integer);
      } else if (!parse_double(token, value) || value != std::floor(value)) {
        return false;
      }
      // Beyond 2^53 no PLY integer type applies; keeping the range small keeps casts defined.
      return std::fabs(value) <= 9007199254740992.0;
    }
    if (type == Scalar::Float32) {
      // Read as the declared type, so that ASCII and binary files give the same doubles.
      float single = 0.0f;
      if (!parse_float(token, single)) return false;
      value = single;
      return true;
    }
    return parse_double(token, value);
  }

  static std::string describe(const Element& element, const Property& property,
                              unsigned long long instance) {
    return "property '" + property.name + "' of '" + element.name + "' element " +
           std::to_string(instance);
  }

  void read_ascii_body() {
    const auto fail_here = [this](const std::string& what) { fail_line(what); };
    for (const Element& element : elements_) {
      const std::size_t remaining = bytes_.size() - lines_.position();
      // Every value takes at least one character and one separator.
      const std::size_t min_size = std::max<std::size_t>(2 * element.properties.size(), 1);
      if (element.count > remaining / min_size + 1)
        fail_at_line(path_, element.line,
                     "the header declares " + plural_instances(element) + " but the " +
                         std::to_string(remaining) +
                         " bytes after the header cannot hold them (truncated file or wrong "
                         "count)");
      prepare(element, remaining / min_size + 1);
      for (unsigned long long i = 0; i < element.count; ++i) {
        std::string_view line, token;
        if (!next_content_line(line))
          fail_line("unexpected end of file in '" + element.name + "' element " +
                    std::to_string(i) + ": the header (line " + std::to_string(element.line) +
                    ") declares " + plural_instances(element) + " but the file has only " +
                    std::to_string(i) + " (truncated file or wrong count)");
        const std::size_t instance = static_cast<std::size_t>(i);
        for (const Property& property : element.properties) {
          if (!next_token(line, token))
            fail_line("the line has too few values: " + describe(element, property, i) +
                      " is missing");
          double value = 0.0;
          if (!property.is_list) {
            if (!ascii_value(token, property.type, value))
              fail_line(quote(token) + " is not a number of type " + type_word(property.type) +
                        " (" + describe(element, property, i) + ")");
            store(property, instance, value, fail_here);
            continue;
          }
          double count = 0.0;
          if (!ascii_value(token, property.count_type, count) || count < 0)
            fail_line(quote(token) + " is not a list length (" + describe(element, property, i) +
                      ")");
          const bool indices = property.role == Property::Role::FaceIndices;
          if (indices) check_face_size(count, fail_here);
          for (double k = 0; k < count; ++k) {
            if (!next_token(line, token))
              fail_line("the list " + describe(element, property, i) + " declares " +
                        std::to_string(static_cast<long long>(count)) + " items but has only " +
                        std::to_string(static_cast<long long>(k)));
            if (!ascii_value(token, property.type, value))
              fail_line(quote(token) + " is not a number of type " + type_word(property.type) +
                        " (" + describe(element, property, i) + ")");
            if (indices) add_face_index(value, fail_here);
          }
          if (indices) end_face();
        }
        if (next_token(line, token))
          fail_line("the line has more values than the properties of '" + element.name +
                    "' declare (found " + quote(token) + ")");
      }
    }
    std::string_view line;
    if (next_content_line(line))
      fail_line("more data after the elements the header declares: fix the counts");
  }

  // ---- binary ----------------------------------------------------------------------------

  void read_binary_body() {
    const bool swap = (encoding_ == Encoding::BinaryLittleEndian) != host_is_little_endian();
    const char* const base = bytes_.data();
    const std::size_t end = bytes_.size();
    std::size_t position = data_start_;
    std::size_t location = position;
    const auto fail_here = [&](const std::string& what) { fail_at_offset(path_, location, what); };

    for (const Element& element : elements_) {
      const std::size_t remaining = end - position;
      const std::size_t min_size = element.min_binary_size();
      if (min_size > 0 && element.count > remaining / min_size)
        fail_at_offset(path_, position,
                       "the header declares " + plural_instances(element) + " of at least " +
                           std::to_string(min_size) + " bytes each but only " +
                           std::to_string(remaining) +
                           " bytes remain (truncated file or wrong count)");
      prepare(element, min_size > 0 ? remaining / min_size : 0);
      const auto truncated = [&](unsigned long long i) {
        fail_at_offset(path_, position,
                       "unexpected end of file in '" + element.name + "' element " +
                           std::to_string(i) + " of " + std::to_string(element.count) +
                           " (truncated file or wrong count)");
      };
      if (!element.has_lists() &&
          std::all_of(element.properties.begin(), element.properties.end(),
                      [](const Property& property) { return property.role == Property::Role::Skip; })) {
        position += static_cast<std::size_t>(element.count) * min_size;
        continue;
      }
      for (unsigned long long i = 0; i < element.count; ++i) {
        const std::size_t instance = static_cast<std::size_t>(i);
        for (const Property& property : element.properties) {
          if (!property.is_list) {
            const std::size_t size = scalar_size(property.type);
            if (end - position < size) truncated(i);
            location = position;
            store(property, instance, load_scalar(base + position, property.type, swap), fail_here);
            position += size;
            continue;
          }
          const std::size_t count_size = scalar_size(property.count_type);
          if (end - position < count_size) truncated(i);
          location = position;
          const double count = load_scalar(base + position, property.count_type, swap);
          position += count_size;
          if (count < 0) fail_here("negative list length in '" + element.name + "' element " +
                                   std::to_string(i));
          const std::size_t item_size = scalar_size(property.type);
          if (static_cast<double>(end - position) < count * static_cast<double>(item_size))
            truncated(i);
          const std::size_t items = static_cast<std::size_t>(count);
          if (property.role != Property::Role::FaceIndices) {
            position += items * item_size;
            continue;
          }
          check_face_size(count, fail_here);
          for (std::size_t k = 0; k < items; ++k) {
            location = position;
            add_face_index(load_scalar(base + position, property.type, swap), fail_here);
            position += item_size;
          }
          end_face();
        }
      }
    }
    std::size_t extra = position;
    while (extra < end && (bytes_[extra] == '\n' || bytes_[extra] == '\r' || bytes_[extra] == ' '))
      ++extra;
    if (extra < end)
      fail_at_offset(path_, position,
                     std::to_string(end - position) +
                         " bytes of data after the elements the header declares: fix the counts");
  }

  static constexpr std::size_t npos = static_cast<std::size_t>(-1);

  const std::string& path_;
  std::string_view bytes_;
  LineScanner lines_;
  Encoding encoding_ = Encoding::Ascii;
  std::vector<Element> elements_;
  std::size_t data_start_ = 0;
  std::size_t header_end_line_ = 0;
  std::size_t vertex_element_ = npos;
  std::size_t face_element_ = npos;
  std::size_t num_vertices_ = 0;
  MeshData mesh_;
};

// ---- writer ------------------------------------------------------------------------------

const char* type_name(VertexProperty::Type type) {
  switch (type) {
    case VertexProperty::Type::Float32: return "float";
    case VertexProperty::Type::Float64: return "double";
    case VertexProperty::Type::Int32: return "int";
    case VertexProperty::Type::UInt8: return "uchar";
  }
  return "double";
}

void check_property_values(const std::string& path, const VertexProperty& property) {
  double low = 0.0, high = 0.0;
  switch (property.type) {
    case VertexProperty::Type::Float64: return;
    case VertexProperty::Type::Float32:
      for (std::size_t v = 0; v < property.values.size(); ++v)
        if (std::isfinite(property.values[v]) && std::fabs(property.values[v]) > FLT_MAX)
          throw InputError("cannot write " + path + ": vertex property '" + property.name +
                           "' (float) has the value " + std::to_string(property.values[v]) +
                           " at vertex " + std::to_string(v) +
                           ", which a float cannot hold (use Float64)");
      return;
    case VertexProperty::Type::Int32:
      low = -2147483648.0;
      high = 2147483647.0;
      break;
    case VertexProperty::Type::UInt8:
      low = 0.0;
      high = 255.0;
      break;
  }
  for (std::size_t v = 0; v < property.values.size(); ++v) {
    const double value = property.values[v];
    if (!(value >= low && value <= high) || value != std::floor(value))
      throw InputError("cannot write " + path + ": vertex property '" + property.name + "' (" +
                       type_name(property.type) + ") has the value " + std::to_string(value) +
                       " at vertex " + std::to_string(v) + ", which the type cannot hold");
  }
}

class BinaryWriter {
public:
  explicit BinaryWriter(std::string& out) : out_(out), swap_(!host_is_little_endian()) {}
  template <typename T>
  void put(T value) {
    char buffer[sizeof(T)];
    std::memcpy(buffer, &value, sizeof(T));
    if (swap_) std::reverse(buffer, buffer + sizeof(T));
    out_.append(buffer, sizeof(T));
  }

private:
  std::string& out_;
  bool swap_;
};

}  // namespace

MeshData read_ply(const std::string& path, std::string_view bytes) {
  return PlyReader(path, bytes).read();
}

std::string serialise_ply(const std::string& path, const MeshData& mesh, bool binary) {
  for (const auto& property : mesh.vertex_properties) check_property_values(path, property);
  std::size_t max_face_size = 0;
  for (std::size_t f = 0; f < mesh.num_faces(); ++f)
    max_face_size = std::max(max_face_size, mesh.face_size(f));
  const bool small_faces = max_face_size <= 255;
  const bool int_indices = mesh.num_vertices() <= 2147483647u;

  std::string out;
  out.reserve(256 + mesh.num_vertices() * (binary ? 24 : 60) +
              mesh.num_vertices() * mesh.vertex_properties.size() * (binary ? 8 : 16) +
              mesh.face_vertices.size() * (binary ? 4 : 12) + mesh.num_faces() * 4);
  out += "ply\nformat ";
  out += binary ? "binary_little_endian" : "ascii";
  out += " 1.0\ncomment written by fabcore\nelement vertex ";
  append_integer(out, static_cast<long long>(mesh.num_vertices()));
  out += "\nproperty double x\nproperty double y\nproperty double z\n";
  for (const auto& property : mesh.vertex_properties) {
    out += "property ";
    out += type_name(property.type);
    out += ' ';
    out += property.name;
    out += '\n';
  }
  if (mesh.num_faces() > 0) {
    out += "element face ";
    append_integer(out, static_cast<long long>(mesh.num_faces()));
    out += small_faces ? "\nproperty list uchar " : "\nproperty list int ";
    out += int_indices ? "int vertex_indices\n" : "uint vertex_indices\n";
  }
  out += "end_header\n";

  if (binary) {
    BinaryWriter writer(out);
    for (std::size_t v = 0; v < mesh.num_vertices(); ++v) {
      writer.put(mesh.positions[v].x());
      writer.put(mesh.positions[v].y());
      writer.put(mesh.positions[v].z());
      for (const auto& property : mesh.vertex_properties) {
        const double value = property.values[v];
        switch (property.type) {
          case VertexProperty::Type::Float32: writer.put(static_cast<float>(value)); break;
          case VertexProperty::Type::Float64: writer.put(value); break;
          case VertexProperty::Type::Int32: writer.put(static_cast<std::int32_t>(value)); break;
          case VertexProperty::Type::UInt8: writer.put(static_cast<std::uint8_t>(value)); break;
        }
      }
    }
    for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
      if (small_faces)
        writer.put(static_cast<std::uint8_t>(mesh.face_size(f)));
      else
        writer.put(static_cast<std::int32_t>(mesh.face_size(f)));
      for (Index i = mesh.face_offsets[f]; i < mesh.face_offsets[f + 1]; ++i) {
        if (int_indices)
          writer.put(static_cast<std::int32_t>(mesh.face_vertices[i]));
        else
          writer.put(static_cast<std::uint32_t>(mesh.face_vertices[i]));
      }
    }
    return out;
  }

  for (std::size_t v = 0; v < mesh.num_vertices(); ++v) {
    append_double(out, mesh.positions[v].x());
    out += ' ';
    append_double(out, mesh.positions[v].y());
    out += ' ';
    append_double(out, mesh.positions[v].z());
    for (const auto& property : mesh.vertex_properties) {
      out += ' ';
      const double value = property.values[v];
      switch (property.type) {
        case VertexProperty::Type::Float32: append_float(out, static_cast<float>(value)); break;
        case VertexProperty::Type::Float64: append_double(out, value); break;
        case VertexProperty::Type::Int32:
        case VertexProperty::Type::UInt8: append_integer(out, static_cast<long long>(value)); break;
      }
    }
    out += '\n';
  }
  append_counted_faces(out, mesh);
  return out;
}

}  // namespace fabcore::mesh_io_internal
