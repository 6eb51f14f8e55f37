// Writes the binary PLY seeds of fuzz_ply into the folder given as the only argument:
// files of the toolkit's own PLY writer (binary little endian: a tetrahedron with vertex
// properties, a point cloud), big-endian files packed here with every scalar type, a
// skipped list and a skipped element, and broken variants of them (truncated, lying counts,
// an index out of range, data after the elements). Built and run by tests/fuzz/CMakeLists.txt.
#include "fabcore/error.h"
#include "fabcore/mesh_data.h"
#include "fabcore/mesh_io.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

using fabcore::MeshData;
using fabcore::VertexProperty;

void write_file(const std::filesystem::path& file, const std::string& bytes) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw fabcore::InputError(file.string() + ": cannot write the seed");
}

std::string read_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Big-endian bytes of a value, whatever the host.
template <typename T>
void put_be(std::string& out, T value) {
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  const std::uint16_t probe = 1;
  unsigned char first = 0;
  std::memcpy(&first, &probe, 1);
  if (first == 1) std::reverse(bytes, bytes + sizeof(T));
  out.append(reinterpret_cast<const char*>(bytes), sizeof(T));
}

MeshData tetrahedron() {
  MeshData mesh;
  mesh.positions = {{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}};
  mesh.add_face({0, 2, 1});
  mesh.add_face({0, 1, 3});
  mesh.add_face({0, 3, 2});
  mesh.add_face({1, 2, 3});
  VertexProperty id{"id", VertexProperty::Type::Int32, {0.0, 1.0, 2.0, 3.0}};
  VertexProperty red{"red", VertexProperty::Type::UInt8, {255.0, 0.0, 128.0, 7.0}};
  VertexProperty weight{"weight", VertexProperty::Type::Float32, {0.5, 0.25, -1.0, 2.0}};
  mesh.vertex_properties = {id, red, weight};
  return mesh;
}

MeshData point_cloud() {
  MeshData mesh;
  mesh.positions = {{0.5, -1.5, 2.25}, {1e-3, 3e5, -7.0}};
  mesh.vertex_properties = {VertexProperty{"velocity_x", VertexProperty::Type::Float64, {0.125, -4.0}}};
  return mesh;
}

// Big endian, every scalar type: a vertex element (x y z as float, a char, short, ushort,
// int, uint and double property each), a skipped element between, and the face element
// with a skipped list before its uint indices.
std::string big_endian_mixed(unsigned face_index) {
  std::string out =
      "ply\nformat binary_big_endian 1.0\ncomment seed of fuzz_ply\n"
      "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "property char c\nproperty short s\nproperty ushort us\nproperty int i\nproperty uint ui\n"
      "property double d\n"
      "element edge 1\nproperty int vertex1\nproperty int vertex2\n"
      "element face 1\nproperty list uchar short skipped\nproperty list ushort uint vertex_indices\n"
      "end_header\n";
  for (int v = 0; v < 3; ++v) {
    put_be(out, static_cast<float>(v));
    put_be(out, static_cast<float>(v == 1 ? 1 : 0));
    put_be(out, static_cast<float>(v == 2 ? 1 : 0));
    put_be(out, static_cast<std::int8_t>(-v));
    put_be(out, static_cast<std::int16_t>(-300 * v));
    put_be(out, static_cast<std::uint16_t>(60000 - v));
    put_be(out, static_cast<std::int32_t>(-70000 * v));
    put_be(out, static_cast<std::uint32_t>(4000000000u - static_cast<unsigned>(v)));
    put_be(out, 0.1 * v);
  }
  put_be(out, static_cast<std::int32_t>(0));
  put_be(out, static_cast<std::int32_t>(1));
  put_be(out, static_cast<std::uint8_t>(2));
  put_be(out, static_cast<std::int16_t>(5));
  put_be(out, static_cast<std::int16_t>(6));
  put_be(out, static_cast<std::uint16_t>(3));
  put_be(out, static_cast<std::uint32_t>(0));
  put_be(out, static_cast<std::uint32_t>(1));
  put_be(out, static_cast<std::uint32_t>(face_index));
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_ply_seeds FOLDER\n");
    return 2;
  }
  try {
    const std::filesystem::path folder(argv[1]);
    std::filesystem::create_directories(folder);
    fabcore::write_mesh((folder / "tetrahedron_le.ply").string(), tetrahedron(), fabcore::MeshFormat::PlyBinary);
    fabcore::write_mesh((folder / "points_le.ply").string(), point_cloud(), fabcore::MeshFormat::PlyBinary);
    const std::string tetrahedron_le = read_file(folder / "tetrahedron_le.ply");
    write_file(folder / "mixed_be.ply", big_endian_mixed(2));
    // Broken: truncated in the faces, one byte of data too many, an index out of range, and
    // a header whose face count is more than the bytes can hold.
    write_file(folder / "truncated_le.ply", tetrahedron_le.substr(0, tetrahedron_le.size() - 5));
    write_file(folder / "extra_data_le.ply", tetrahedron_le + "x");
    write_file(folder / "index_out_of_range_be.ply", big_endian_mixed(3));
    std::string lying = tetrahedron_le;
    const std::size_t count = lying.find("element face 4");
    if (count != std::string::npos) lying.replace(count, 14, "element face 9");
    write_file(folder / "lying_count_le.ply", lying);
  } catch (const fabcore::Error& error) {
    std::fprintf(stderr, "fuzz_ply_seeds: %s\n", error.what());
    return 1;
  }
  return 0;
}
