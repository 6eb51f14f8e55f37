// Mesh readers and writers: round trips in every format on meshes built here, the OBJ /
// OFF / PLY syntax variants, and every kind of malformed input (the message must name the
// file and the right line or byte offset), plus the atomic writer's failure behaviour.
#include "fabcore/error.h"
#include "fabcore/mesh_io.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using fabcore::Index;
using fabcore::InputError;
using fabcore::MeshData;
using fabcore::MeshFormat;
using fabcore::VertexProperty;

// ---- helpers -------------------------------------------------------------------------------

class MeshIoTest : public ::testing::Test {
protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    folder_ = fs::temp_directory_path() /
              ("fabcore_mesh_io_" + std::string(info->test_suite_name()) + "_" + info->name() +
               "_" + std::to_string(::getpid()));
    fs::remove_all(folder_);
    fs::create_directories(folder_);
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(folder_, ignored);
  }

  std::string path(const std::string& name) const { return (folder_ / name).string(); }

  std::string write_bytes(const std::string& name, const std::string& bytes) const {
    const std::string file = path(name);
    std::ofstream stream(file, std::ios::binary);
    stream.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return file;
  }

  static std::string read_bytes(const std::string& file) {
    std::ifstream stream(file, std::ios::binary);
    std::ostringstream contents;
    contents << stream.rdbuf();
    return contents.str();
  }

  std::vector<std::string> folder_entries() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(folder_))
      names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }

  // Reading `name` with `contents` must throw InputError whose message starts with
  // "<path>:<line>:" and contains `what`.
  void expect_line_error(const std::string& name, const std::string& contents, std::size_t line,
                         const std::string& what) const {
    const std::string file = write_bytes(name, contents);
    try {
      (void)fabcore::read_mesh(file);
      ADD_FAILURE() << name << ": no InputError, expected line " << line << ": " << what;
    } catch (const InputError& error) {
      const std::string message = error.what();
      const std::string prefix = file + ":" + std::to_string(line) + ":";
      EXPECT_EQ(message.rfind(prefix, 0), 0u) << "message: " << message << "\nwanted: " << prefix;
      EXPECT_NE(message.find(what), std::string::npos) << "message: " << message;
    }
  }

  void expect_offset_error(const std::string& name, const std::string& contents,
                           std::size_t offset, const std::string& what) const {
    const std::string file = write_bytes(name, contents);
    try {
      (void)fabcore::read_mesh(file);
      ADD_FAILURE() << name << ": no InputError, expected offset " << offset << ": " << what;
    } catch (const InputError& error) {
      const std::string message = error.what();
      const std::string prefix = file + ": byte offset " + std::to_string(offset) + ":";
      EXPECT_EQ(message.rfind(prefix, 0), 0u) << "message: " << message << "\nwanted: " << prefix;
      EXPECT_NE(message.find(what), std::string::npos) << "message: " << message;
    }
  }

  // For errors that are about the whole file (missing, empty, unknown extension).
  void expect_file_error(const std::string& file, const std::string& what) const {
    try {
      (void)fabcore::read_mesh(file);
      ADD_FAILURE() << file << ": no InputError, expected: " << what;
    } catch (const InputError& error) {
      const std::string message = error.what();
      EXPECT_NE(message.find(file), std::string::npos) << "message: " << message;
      EXPECT_NE(message.find(what), std::string::npos) << "message: " << message;
    }
  }

  fs::path folder_;
};

// Little-endian bytes of a value, whatever the host.
template <typename T>
void put_le(std::string& out, T value) {
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  const std::uint16_t probe = 1;
  unsigned char first = 0;
  std::memcpy(&first, &probe, 1);
  if (first != 1) std::reverse(bytes, bytes + sizeof(T));
  out.append(reinterpret_cast<const char*>(bytes), sizeof(T));
}

template <typename T>
void put_be(std::string& out, T value) {
  std::string little;
  put_le(little, value);
  out.append(little.rbegin(), little.rend());
}

// A box of 8 vertices with coordinates that have no short decimal form; its top and bottom
// are quads, two sides are quads and two sides are split into triangles (8 faces). Texture
// coordinates per corner, groups "top" (faces 0..1) and "sides" (faces 2..7).
MeshData polygon_mesh() {
  MeshData mesh;
  const double a = 1.0 / 3.0, b = std::sqrt(2.0), c = -std::exp(1.0) * 1e-7, d = 12345.678901234567;
  mesh.positions = {{c, c, c}, {a, c, c}, {a, b, c}, {c, b, c},
                    {c, c, d}, {a, c, d}, {a, b, d}, {c, b, d}};
  mesh.add_face({0, 3, 2, 1});     // bottom
  mesh.add_face({4, 5, 6, 7});     // top
  mesh.add_face({0, 1, 5, 4});     // side quad
  mesh.add_face({2, 3, 7, 6});     // side quad
  mesh.add_face({1, 2, 6});        // side split in two triangles
  mesh.add_face({1, 6, 5});
  mesh.add_face({3, 0, 4});        // other side split
  mesh.add_face({3, 4, 7});
  for (std::size_t i = 0; i < mesh.face_vertices.size(); ++i) {
    mesh.texcoords.emplace_back(0.1 * static_cast<double>(i) + 1e-12, 1.0 / (1.0 + static_cast<double>(i)));
    mesh.face_texcoords.push_back(static_cast<Index>(i));
  }
  mesh.group_names = {"top", "sides"};
  mesh.face_groups = {0, 0, 1, 1, 1, 1, 1, 1};
  return mesh;
}

// 60 random points with a float, an int, an unsigned char and a double property.
MeshData point_cloud() {
  MeshData cloud;
  std::mt19937 generator(12345);
  std::uniform_real_distribution<double> uniform(-10.0, 10.0);
  VertexProperty density{"density", VertexProperty::Type::Float32, {}};
  VertexProperty id{"id", VertexProperty::Type::Int32, {}};
  VertexProperty label{"label", VertexProperty::Type::UInt8, {}};
  VertexProperty pressure{"pressure", VertexProperty::Type::Float64, {}};
  for (int i = 0; i < 60; ++i) {
    cloud.positions.emplace_back(uniform(generator), uniform(generator), uniform(generator) * 1e-5);
    density.values.push_back(static_cast<double>(static_cast<float>(uniform(generator))));
    id.values.push_back(static_cast<double>(i * 1000003 - 30000000));
    label.values.push_back(static_cast<double>((i * 37) % 256));
    pressure.values.push_back(uniform(generator) * 1e5);
  }
  cloud.vertex_properties = {density, id, label, pressure};
  return cloud;
}

void expect_positions_near(const MeshData& actual, const MeshData& expected, double tolerance) {
  ASSERT_EQ(actual.num_vertices(), expected.num_vertices());
  for (std::size_t v = 0; v < expected.num_vertices(); ++v)
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(actual.positions[v][k], expected.positions[v][k], tolerance)
          << "vertex " << v << " axis " << k;
}

void expect_positions_bit_exact(const MeshData& actual, const MeshData& expected) {
  ASSERT_EQ(actual.num_vertices(), expected.num_vertices());
  EXPECT_EQ(std::memcmp(actual.positions.data(), expected.positions.data(),
                        expected.num_vertices() * sizeof(Eigen::Vector3d)),
            0);
}

void expect_same_faces(const MeshData& actual, const MeshData& expected) {
  EXPECT_EQ(actual.face_offsets, expected.face_offsets);
  EXPECT_EQ(actual.face_vertices, expected.face_vertices);
}

void expect_same_properties(const MeshData& actual, const MeshData& expected) {
  ASSERT_EQ(actual.vertex_properties.size(), expected.vertex_properties.size());
  for (std::size_t p = 0; p < expected.vertex_properties.size(); ++p) {
    const auto& a = actual.vertex_properties[p];
    const auto& e = expected.vertex_properties[p];
    EXPECT_EQ(a.name, e.name);
    EXPECT_EQ(a.type, e.type) << e.name;
    ASSERT_EQ(a.values.size(), e.values.size()) << e.name;
    for (std::size_t v = 0; v < e.values.size(); ++v) {
      // float values are stored exactly as float, so every type round-trips exactly.
      EXPECT_EQ(a.values[v], e.values[v]) << e.name << " vertex " << v;
    }
  }
}

// ---- round trips ---------------------------------------------------------------------------

using MeshIoRoundTrip = MeshIoTest;

TEST_F(MeshIoRoundTrip, ObjKeepsPositionsTexcoordsFacesAndGroups) {
  const MeshData mesh = polygon_mesh();
  const std::string file = path("box.obj");
  fabcore::write_mesh(file, mesh);
  const MeshData back = fabcore::read_mesh(file);
  expect_positions_near(back, mesh, 1e-9);
  expect_positions_bit_exact(back, mesh);  // shortest round-trip decimal text
  expect_same_faces(back, mesh);
  ASSERT_EQ(back.texcoords.size(), mesh.texcoords.size());
  for (std::size_t t = 0; t < mesh.texcoords.size(); ++t)
    EXPECT_NEAR((back.texcoords[t] - mesh.texcoords[t]).norm(), 0.0, 1e-9);
  EXPECT_EQ(back.face_texcoords, mesh.face_texcoords);
  EXPECT_EQ(back.group_names, mesh.group_names);
  EXPECT_EQ(back.face_groups, mesh.face_groups);
  EXPECT_EQ(folder_entries(), std::vector<std::string>{"box.obj"});  // no temporary left
}

TEST_F(MeshIoRoundTrip, OffKeepsPositionsAndFaces) {
  const MeshData mesh = polygon_mesh();
  const std::string file = path("box.off");
  fabcore::write_mesh(file, mesh);
  const MeshData back = fabcore::read_mesh(file);
  expect_positions_near(back, mesh, 1e-9);
  expect_same_faces(back, mesh);
  EXPECT_TRUE(back.texcoords.empty());
  EXPECT_TRUE(back.face_groups.empty());
}

TEST_F(MeshIoRoundTrip, PlyAsciiKeepsPolygonMesh) {
  const MeshData mesh = polygon_mesh();
  const std::string file = path("box.ply");
  fabcore::write_mesh(file, mesh, MeshFormat::PlyAscii);
  EXPECT_NE(read_bytes(file).find("format ascii 1.0\n"), std::string::npos);
  const MeshData back = fabcore::read_mesh(file);
  expect_positions_near(back, mesh, 1e-9);
  expect_same_faces(back, mesh);
  EXPECT_TRUE(back.vertex_properties.empty());
}

TEST_F(MeshIoRoundTrip, PlyBinaryKeepsPolygonMeshBitExact) {
  const MeshData mesh = polygon_mesh();
  const std::string file = path("box.ply");
  fabcore::write_mesh(file, mesh);  // .ply defaults to binary
  EXPECT_NE(read_bytes(file).find("format binary_little_endian 1.0\n"), std::string::npos);
  const MeshData back = fabcore::read_mesh(file);
  expect_positions_bit_exact(back, mesh);
  expect_same_faces(back, mesh);
}

TEST_F(MeshIoRoundTrip, PlyPointCloudKeepsPropertiesAndTypes) {
  const MeshData cloud = point_cloud();
  for (const MeshFormat format : {MeshFormat::PlyAscii, MeshFormat::PlyBinary}) {
    const std::string file = path(format == MeshFormat::PlyAscii ? "ascii.ply" : "binary.ply");
    fabcore::write_mesh(file, cloud, format);
    const std::string bytes = read_bytes(file);
    EXPECT_EQ(bytes.find("element face"), std::string::npos) << "a point cloud has no faces";
    EXPECT_NE(bytes.find("property float density\n"), std::string::npos);
    EXPECT_NE(bytes.find("property int id\n"), std::string::npos);
    EXPECT_NE(bytes.find("property uchar label\n"), std::string::npos);
    EXPECT_NE(bytes.find("property double pressure\n"), std::string::npos);
    const MeshData back = fabcore::read_mesh(file);
    if (format == MeshFormat::PlyBinary)
      expect_positions_bit_exact(back, cloud);
    else
      expect_positions_near(back, cloud, 1e-9);
    EXPECT_EQ(back.num_faces(), 0u);
    EXPECT_TRUE(back.face_offsets.empty());
    expect_same_properties(back, cloud);
  }
}

TEST_F(MeshIoRoundTrip, BinaryPlyHasTheExpectedSize) {
  // Header + 8 vertices of 3 doubles + 8 faces of (uchar count + int indices).
  const MeshData mesh = polygon_mesh();
  const std::string file = path("box.ply");
  fabcore::write_mesh(file, mesh, MeshFormat::PlyBinary);
  const std::string bytes = read_bytes(file);
  const std::string end_header = "end_header\n";
  const std::size_t header = bytes.find(end_header) + end_header.size();
  EXPECT_EQ(bytes.size(), header + 8 * 24 + 8 * 1 + mesh.face_vertices.size() * 4);
}

// ---- format variants -----------------------------------------------------------------------

using MeshIoObj = MeshIoTest;

TEST_F(MeshIoObj, ReadsEveryCornerFormRelativeIndicesAndIgnoredStatements) {
  const std::string text =
      "# a comment\r\n"
      "mtllib box.mtl\r\n"
      "\r\n"
      "v 0 0 0\r\n"
      "v 1 0 0 1.0\r\n"          // optional w
      "v 1 1 0 0.5 0.5 0.5\r\n"  // vertex colour
      "v 0 1 0\r\n"
      "vt 0 0\r\n"
      "vt 1 0\r\n"
      "vt 1 1\r\n"
      "vn 0 0 1\r\n"
      "usemtl red\r\n"
      "s off\r\n"
      "o first\r\n"
      "f 1 2 3\r\n"
      "f 1/1 3/3 4/2   # trailing comment\r\n"
      "g second\r\n"
      "f 1//1 2//1 3//1 4//1\r\n"
      "f -4/-3/1 -3/-2/1 -2/-1/1\r\n"
      "g first\r\n"
      "f 2 3 4\n";
  const std::string file = write_bytes("forms.obj", text);
  const MeshData mesh = fabcore::read_mesh(file);
  ASSERT_EQ(mesh.num_vertices(), 4u);
  EXPECT_EQ(mesh.positions[2], Eigen::Vector3d(1, 1, 0));
  ASSERT_EQ(mesh.num_faces(), 5u);
  EXPECT_EQ(mesh.face_offsets, (std::vector<Index>{0, 3, 6, 10, 13, 16}));
  EXPECT_EQ(mesh.face_vertices,
            (std::vector<Index>{0, 1, 2, 0, 2, 3, 0, 1, 2, 3, 0, 1, 2, 1, 2, 3}));
  const Index none = fabcore::invalid_index;
  EXPECT_EQ(mesh.face_texcoords, (std::vector<Index>{none, none, none, 0, 2, 1, none, none, none,
                                                     none, 0, 1, 2, none, none, none}));
  ASSERT_EQ(mesh.texcoords.size(), 3u);
  EXPECT_EQ(mesh.texcoords[2], Eigen::Vector2d(1, 1));
  EXPECT_EQ(mesh.group_names, (std::vector<std::string>{"first", "second"}));
  EXPECT_EQ(mesh.face_groups, (std::vector<Index>{0, 0, 1, 1, 0}));

  // Written back and read again, faces with and without texture coordinates and the
  // non-contiguous group "first" come out the same.
  const std::string again = path("again.obj");
  fabcore::write_mesh(again, mesh);
  const MeshData back = fabcore::read_mesh(again);
  expect_positions_bit_exact(back, mesh);
  expect_same_faces(back, mesh);
  EXPECT_EQ(back.face_texcoords, mesh.face_texcoords);
  EXPECT_EQ(back.group_names, mesh.group_names);
  EXPECT_EQ(back.face_groups, mesh.face_groups);
}

TEST_F(MeshIoObj, FacesBeforeAnyGroupGoToDefault) {
  const std::string file =
      write_bytes("default.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\ng named\nf 3 2 1\n");
  const MeshData mesh = fabcore::read_mesh(file);
  EXPECT_EQ(mesh.group_names, (std::vector<std::string>{"named", "default"}));
  EXPECT_EQ(mesh.face_groups, (std::vector<Index>{1, 0}));
}

TEST_F(MeshIoObj, MeshWithoutGroupsHasNoFaceGroups) {
  const std::string file = write_bytes("plain.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const MeshData mesh = fabcore::read_mesh(file);
  EXPECT_TRUE(mesh.group_names.empty());
  EXPECT_TRUE(mesh.face_groups.empty());
  EXPECT_TRUE(mesh.face_texcoords.empty());
}

using MeshIoOff = MeshIoTest;

TEST_F(MeshIoOff, ReadsCommentsAndIgnoresFaceColours) {
  const std::string text =
      "OFF\n"
      "# a square split in two and a quad\n"
      "\n"
      "5 3 0\n"
      "0 0 0\n"
      "1 0 0  # comment after a vertex\n"
      "1 1 0\n"
      "0 1 0\n"
      "0.5 0.5 -2.5e-3\n"
      "3 0 1 2 255 0 0\n"
      "3 0 2 3 0.1 0.2 0.3 1.0\n"
      "4 0 1 2 4\n";
  const MeshData mesh = fabcore::read_mesh(write_bytes("colours.off", text));
  ASSERT_EQ(mesh.num_vertices(), 5u);
  EXPECT_EQ(mesh.positions[4], Eigen::Vector3d(0.5, 0.5, -2.5e-3));
  EXPECT_EQ(mesh.face_offsets, (std::vector<Index>{0, 3, 6, 10}));
  EXPECT_EQ(mesh.face_vertices, (std::vector<Index>{0, 1, 2, 0, 2, 3, 0, 1, 2, 4}));
}

TEST_F(MeshIoOff, ReadsCountsOnTheHeaderLineAndColouredVertices) {
  const std::string text = "COFF 3 1 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 2 0 0 0 255 255\n3 2 1 0\n";
  const MeshData mesh = fabcore::read_mesh(write_bytes("coloured.off", text));
  ASSERT_EQ(mesh.num_vertices(), 3u);
  EXPECT_EQ(mesh.positions[2], Eigen::Vector3d(0, 2, 0));
  EXPECT_EQ(mesh.face_vertices, (std::vector<Index>{2, 1, 0}));
}

using MeshIoPly = MeshIoTest;

TEST_F(MeshIoPly, AsciiWithEveryTypeOtherElementsAndFaceExtras) {
  const std::string text =
      "ply\r\n"
      "format ascii 1.0\r\n"
      "comment made by hand\r\n"
      "obj_info nothing\r\n"
      "element vertex 4\r\n"
      "property int16 x\r\n"
      "property uint8 y\r\n"
      "property float64 z\r\n"
      "property char temperature\r\n"
      "property list uchar int neighbours\r\n"
      "property ushort count\r\n"
      "property uint big\r\n"
      "element edge 1\r\n"
      "property list int int ends\r\n"
      "property float weight\r\n"
      "element face 2\r\n"
      "property list uchar float texcoord\r\n"
      "property list uint8 uint32 vertex_index\r\n"
      "property uchar red\r\n"
      "end_header\r\n"
      "-3 200 0.25 -7 2 1 2 65535 4000000000\r\n"
      "1 0 1e-3 8 0 0 0\r\n"
      "\r\n"
      "2 1 -5 0 3 1 2 3 7 9\r\n"
      "0 255 6 1 0 1 1\r\n"
      "2 0 1 0.5\r\n"
      "6 0 0 1 1 0 0 3 0 1 2 255\r\n"
      "0 3 0 2 3 128\r\n";
  const MeshData mesh = fabcore::read_mesh(write_bytes("types.ply", text));
  ASSERT_EQ(mesh.num_vertices(), 4u);
  EXPECT_EQ(mesh.positions[0], Eigen::Vector3d(-3, 200, 0.25));
  EXPECT_EQ(mesh.positions[2], Eigen::Vector3d(2, 1, -5));
  EXPECT_EQ(mesh.face_offsets, (std::vector<Index>{0, 3, 6}));
  EXPECT_EQ(mesh.face_vertices, (std::vector<Index>{0, 1, 2, 0, 2, 3}));
  ASSERT_EQ(mesh.vertex_properties.size(), 3u);
  EXPECT_EQ(mesh.vertex_properties[0].name, "temperature");
  EXPECT_EQ(mesh.vertex_properties[0].type, VertexProperty::Type::Int32);
  EXPECT_EQ(mesh.vertex_properties[0].values, (std::vector<double>{-7, 8, 0, 1}));
  EXPECT_EQ(mesh.vertex_properties[1].name, "count");
  EXPECT_EQ(mesh.vertex_properties[1].values, (std::vector<double>{65535, 0, 7, 1}));
  EXPECT_EQ(mesh.vertex_properties[2].name, "big");
  EXPECT_EQ(mesh.vertex_properties[2].type, VertexProperty::Type::Float64);
  EXPECT_EQ(mesh.vertex_properties[2].values, (std::vector<double>{4e9, 0, 9, 1}));
  ASSERT_NE(mesh.find_property("count"), nullptr);
  EXPECT_EQ(mesh.find_property("red"), nullptr);  // face properties are not vertex properties
}

// The same content as binary little- and big-endian files built byte by byte.
std::string binary_ply(bool little_endian) {
  std::string out = "ply\nformat ";
  out += little_endian ? "binary_little_endian" : "binary_big_endian";
  out +=
      " 1.0\n"
      "element vertex 3\n"
      "property float x\n"
      "property double y\n"
      "property short z\n"
      "property list uchar uchar skipped\n"
      "property uint16 flag\n"
      "element material 2\n"
      "property uchar r\n"
      "property int g\n"
      "element face 1\n"
      "property list ushort uint vertex_indices\n"
      "end_header\n";
  const auto put = [&](auto value) {
    if (little_endian)
      put_le(out, value);
    else
      put_be(out, value);
  };
  const float xs[3] = {0.5f, -1.25f, 3.0f};
  const double ys[3] = {1.0 / 3.0, 2.0, -4.0};
  const std::int16_t zs[3] = {-2, 7, 32767};
  for (int v = 0; v < 3; ++v) {
    put(xs[v]);
    put(ys[v]);
    put(zs[v]);
    put(static_cast<std::uint8_t>(v));  // list of v items
    for (int k = 0; k < v; ++k) put(static_cast<std::uint8_t>(99));
    put(static_cast<std::uint16_t>(1000 + v));
  }
  for (int m = 0; m < 2; ++m) {
    put(static_cast<std::uint8_t>(m));
    put(static_cast<std::int32_t>(-m));
  }
  put(static_cast<std::uint16_t>(3));
  put(static_cast<std::uint32_t>(2));
  put(static_cast<std::uint32_t>(0));
  put(static_cast<std::uint32_t>(1));
  return out;
}

TEST_F(MeshIoPly, BinaryBothEndiannessesWithSkippedListsAndElements) {
  for (const bool little : {true, false}) {
    const MeshData mesh =
        fabcore::read_mesh(write_bytes(little ? "little.ply" : "big.ply", binary_ply(little)));
    ASSERT_EQ(mesh.num_vertices(), 3u) << little;
    EXPECT_EQ(mesh.positions[0], Eigen::Vector3d(0.5, 1.0 / 3.0, -2));
    EXPECT_EQ(mesh.positions[1], Eigen::Vector3d(-1.25, 2.0, 7));
    EXPECT_EQ(mesh.positions[2], Eigen::Vector3d(3.0, -4.0, 32767));
    ASSERT_EQ(mesh.vertex_properties.size(), 1u);
    EXPECT_EQ(mesh.vertex_properties[0].name, "flag");
    EXPECT_EQ(mesh.vertex_properties[0].values, (std::vector<double>{1000, 1001, 1002}));
    EXPECT_EQ(mesh.face_offsets, (std::vector<Index>{0, 3}));
    EXPECT_EQ(mesh.face_vertices, (std::vector<Index>{2, 0, 1}));
  }
}

TEST_F(MeshIoPly, PointCloudWithoutFaceElement) {
  const std::string text =
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
      "property float z\nproperty float radius\nend_header\n1 2 3 0.5\n4 5 6 0.25\n";
  const MeshData cloud = fabcore::read_mesh(write_bytes("cloud.ply", text));
  EXPECT_EQ(cloud.num_vertices(), 2u);
  EXPECT_EQ(cloud.num_faces(), 0u);
  EXPECT_EQ(cloud.positions[1], Eigen::Vector3d(4, 5, 6));
  ASSERT_NE(cloud.find_property("radius"), nullptr);
  EXPECT_EQ(cloud.find_property("radius")->type, VertexProperty::Type::Float32);
  EXPECT_EQ(cloud.find_property("radius")->values, (std::vector<double>{0.5, 0.25}));
}

// ---- malformed input -----------------------------------------------------------------------

using MeshIoErrors = MeshIoTest;

TEST_F(MeshIoErrors, MissingFileUnknownExtensionAndEmptyFiles) {
  expect_file_error(path("missing.obj"), "cannot open");
  expect_file_error(write_bytes("mesh.stl", "solid x\n"), "unknown mesh file extension");
  expect_file_error(path("noextension"), "unknown mesh file extension");
  for (const char* name : {"empty.obj", "empty.off", "empty.ply"})
    expect_file_error(write_bytes(name, ""), "empty");
  fs::create_directories(path("folder.obj"));
  expect_file_error(path("folder.obj"), "is a folder");
}

const char* const cube_vertices =
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n";  // lines 1..8

TEST_F(MeshIoErrors, ObjIndicesOutOfRange) {
  const std::string head = std::string(cube_vertices) + "# faces\n\nf 1 2 3\n";  // lines 9..11
  expect_line_error("mesh.obj", head + "f 1 2 9\n", 12,
                    "face index 9 out of range (the file has 8 vertices)");
  expect_line_error("zero.obj", head + "f 0 1 2\n", 12, "face index 0 is invalid");
  expect_line_error("negative.obj", head + "f 1 2 -9\n", 12, "face index -9 out of range");
  expect_line_error("texcoord.obj", head + "vt 0 0\nf 1/1 2/2 3/1\n", 13,
                    "texture coordinate index 2 out of range (the file has 1 texture coordinates)");
  // A forward reference that a later vertex satisfies is fine.
  const MeshData forward =
      fabcore::read_mesh(write_bytes("forward.obj", "v 0 0 0\nv 1 0 0\nf 1 2 3\nv 0 1 0\n"));
  EXPECT_EQ(forward.face_vertices, (std::vector<Index>{0, 1, 2}));
}

TEST_F(MeshIoErrors, ObjBadFacesAndNumbers) {
  const std::string head = cube_vertices;
  expect_line_error("short.obj", head + "f 1 2\n", 9, "face has 2 vertices");
  expect_line_error("word.obj", head + "v 1 abc 3\n", 9, "'abc' is not a number");
  expect_line_error("partial.obj", "v 1 2\n", 1, "missing vertex z coordinate");
  expect_line_error("nan.obj", head + "v 1 nan 3\n", 9, "not finite");
  expect_line_error("inf.obj", "\n\nv -inf 0 0\n", 3, "not finite");
  expect_line_error("huge.obj", "v 1e999 0 0\n", 1, "not a number");
  expect_line_error("corner.obj", head + "f 1/x 2 3\n", 9, "'x' is not an integer");
  expect_line_error("slashes.obj", head + "f 1 2/ 3//z\n", 9, "bad face corner");
  expect_line_error("garbage.obj", "v 0 0 0\nv 1 0 0\n\x01\xff\xfe\x7f garbage\nv 0 1 0\n", 3,
                    "unknown statement");
  expect_line_error("comments.obj", "# only a comment\n\n", 2, "no vertices");
}

const char* const off_head =
    "OFF\n"                   // 1
    "# square\n"              // 2
    "4 2 0\n"                 // 3
    "0 0 0\n1 0 0\n1 1 0\n0 1 0\n";  // 4..7

TEST_F(MeshIoErrors, OffCountsAndTruncation) {
  expect_line_error("truncated_faces.off", std::string(off_head) + "3 0 1 2\n", 8,
                    "declares 4 vertices and 2 faces but the file has only 4 vertices and 1 faces");
  expect_line_error("truncated_vertices.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n", 4,
                    "the file has only 2 vertices");
  expect_line_error("cut_line.off", "OFF\n2 0 0\n0 0 0\n1 0\n", 4, "no z coordinate");
  expect_line_error("extra.off", std::string(off_head) + "3 0 1 2\n3 0 2 3\n3 1 2 3\n", 10,
                    "more data after");
  expect_line_error("no_counts.off", "OFF\n# nothing\n", 2, "counts line");
  expect_line_error("bad_count.off", "OFF\nfour 2 0\n", 2, "'four' is not a non-negative integer");
  expect_line_error("negative_count.off", "OFF\n-4 2 0\n", 2, "not a non-negative integer");
  // A header that promises a billion vertices in a tiny file is an error, not an allocation.
  expect_line_error("liar.off", "OFF\n1000000000 1000000000 0\n0 0 0\n", 3,
                    "declares 1000000000 vertices");
}

TEST_F(MeshIoErrors, OffBadFacesAndNumbers) {
  const std::string head = off_head;
  expect_line_error("range.off", head + "3 0 1 4\n3 0 2 3\n", 8,
                    "face index 4 out of range (the file has 4 vertices");
  expect_line_error("negative.off", head + "3 0 2 3\n3 0 -1 2\n", 9, "face index -1 out of range");
  expect_line_error("short.off", head + "2 0 1\n3 0 2 3\n", 8, "face has 2 vertices");
  expect_line_error("listed.off", head + "4 0 1 2\n3 0 2 3\n", 8,
                    "face declares 4 vertices but lists only 3");
  expect_line_error("word.off", "OFF\n1 0 0\n0 zero 0\n", 3, "'zero' is not a number");
  expect_line_error("nan.off", "OFF\n1 0 0\n0 0 NaN\n", 3, "not finite");
  expect_line_error("header.off", "\n# c\nOBJ\n1 0 0\n", 3, "not an OFF file");
  expect_line_error("garbage.off", "\xff\xd8\xff\xe0 JFIF\n", 1, "not an OFF file");
  expect_line_error("binary.off", "OFF BINARY\n", 1, "binary OFF files are not supported");
  expect_line_error("four.off", "4OFF\n", 1, "only 3D OFF files");
}

const std::string ply_ascii_head =
    "ply\n"                                      // 1
    "format ascii 1.0\n"                         // 2
    "element vertex 4\n"                         // 3
    "property float x\n"                         // 4
    "property float y\n"                         // 5
    "property float z\n"                         // 6
    "element face 2\n"                           // 7
    "property list uchar int vertex_indices\n"   // 8
    "end_header\n"                               // 9
    "0 0 0\n1 0 0\n1 1 0\n0 1 0\n";              // 10..13

TEST_F(MeshIoErrors, PlyAsciiData) {
  expect_line_error("truncated.ply", ply_ascii_head + "3 0 1 2\n", 14,
                    "declares 2 'face' elements but the file has only 1");
  expect_line_error("range.ply", ply_ascii_head + "3 0 1 2\n3 0 2 4\n", 15,
                    "face index 4 out of range (the file has 4 vertices");
  expect_line_error("short.ply", ply_ascii_head + "2 0 1\n3 0 2 3\n", 14, "face has 2 vertices");
  expect_line_error("list.ply", ply_ascii_head + "4 0 1 2\n3 0 2 3\n", 14,
                    "declares 4 items but has only 3");
  expect_line_error("extra_values.ply", ply_ascii_head + "3 0 1 2 7\n3 0 2 3\n", 14,
                    "more values");
  expect_line_error("extra_lines.ply", ply_ascii_head + "3 0 1 2\n3 0 2 3\n3 1 2 3\n", 16,
                    "more data after");
  std::string nan_file = ply_ascii_head;
  nan_file.replace(nan_file.find("1 1 0\n"), 6, "1 nan 0\n");
  expect_line_error("nan.ply", nan_file + "3 0 1 2\n3 0 2 3\n", 12, "non-finite y coordinate");
  std::string word_file = ply_ascii_head;
  word_file.replace(word_file.find("1 0 0\n"), 6, "1 zero 0\n");
  expect_line_error("word.ply", word_file + "3 0 1 2\n3 0 2 3\n", 11, "'zero' is not a number");
  expect_line_error("fraction.ply", ply_ascii_head + "3 0 1 2.5\n3 0 2 3\n", 14,
                    "'2.5' is not a number of type int");
  // 4 vertices declared, only 3 present: the first face line is read as a vertex and the
  // error shows up where the file ends.
  std::string few_vertices = ply_ascii_head;
  few_vertices.replace(few_vertices.find("0 1 0\n"), 6, "");
  expect_line_error("few_vertices.ply", few_vertices + "3 0 1 2\n", 13, "more values");
}

TEST_F(MeshIoErrors, PlyHeaders) {
  expect_line_error("magic.ply", "PLY\nformat ascii 1.0\n", 1, "not a PLY file");
  expect_line_error("garbage.ply", "\x89PNG\r\n\x1a\n", 1, "not a PLY file");
  expect_line_error("format.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n", 2,
                    "unsupported PLY format 'binary_middle_endian'");
  expect_line_error("version.ply", "ply\nformat ascii 2.0\nend_header\n", 2,
                    "unsupported PLY version");
  expect_line_error("no_end.ply", "ply\nformat ascii 1.0\nelement vertex 0\n", 3,
                    "'end_header' is missing");
  expect_line_error("type.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty real x\n", 4,
                    "unknown PLY type 'real'");
  expect_line_error("keyword.ply", "ply\nformat ascii 1.0\nvertices 3\n", 3,
                    "unknown PLY header keyword 'vertices'");
  expect_line_error("count.ply", "ply\nformat ascii 1.0\nelement vertex many\n", 3,
                    "is not a non-negative integer");
  expect_line_error("no_y.ply",
                    "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float z\n"
                    "end_header\n0 0\n",
                    3, "needs scalar properties x, y and z");
  expect_line_error("no_indices.ply",
                    "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
                    "property float z\nelement face 0\nproperty list uchar int corners\n"
                    "end_header\n",
                    7, "no list property 'vertex_indices'");
  expect_line_error("no_vertex.ply", "ply\nformat ascii 1.0\nend_header\n", 3,
                    "no 'vertex' element");
  // A lying count in an ASCII file is reported at the element's header line.
  expect_line_error("liar.ply",
                    "ply\nformat ascii 1.0\nelement vertex 5000000000\nproperty float x\n"
                    "property float y\nproperty float z\nend_header\n0 0 0\n",
                    3, "too many vertices");
  expect_line_error("liar2.ply",
                    "ply\nformat ascii 1.0\nelement vertex 400000000\nproperty float x\n"
                    "property float y\nproperty float z\nend_header\n0 0 0\n",
                    3, "cannot hold them");
}

// Binary PLY: 3 vertices of 3 floats (12 bytes), 1 triangle of uchar + 3 ints (13 bytes).
struct BinaryTriangle {
  std::string header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n";
  std::vector<float> coordinates = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  std::vector<std::int32_t> indices = {0, 1, 2};
  std::uint8_t count = 3;
  std::string bytes() const {
    std::string out = header;
    for (const float c : coordinates) put_le(out, c);
    put_le(out, count);
    for (const std::int32_t i : indices) put_le(out, i);
    return out;
  }
};

TEST_F(MeshIoErrors, PlyBinaryData) {
  const BinaryTriangle good;
  const std::size_t h = good.header.size();
  ASSERT_EQ(fabcore::read_mesh(write_bytes("good.ply", good.bytes())).num_faces(), 1u);

  // Truncated inside the face list: the message points at the missing bytes.
  expect_offset_error("truncated.ply", good.bytes().substr(0, h + 36 + 1 + 4), h + 36 + 1,
                      "unexpected end of file in 'face' element 0 of 1");
  // Truncated inside the vertices: caught before reading them.
  expect_offset_error("short_vertices.ply", good.bytes().substr(0, h + 30), h,
                      "declares 3 'vertex' elements of at least 12 bytes each but only 30 bytes");
  BinaryTriangle range = good;
  range.indices[2] = 3;
  expect_offset_error("range.ply", range.bytes(), h + 36 + 1 + 8,
                      "face index 3 out of range (the file has 3 vertices");
  BinaryTriangle negative = good;
  negative.indices[1] = -1;
  expect_offset_error("negative.ply", negative.bytes(), h + 36 + 1 + 4,
                      "face index -1 out of range");
  BinaryTriangle nan = good;
  nan.coordinates[4] = std::numeric_limits<float>::quiet_NaN();  // vertex 1, y
  expect_offset_error("nan.ply", nan.bytes(), h + 16, "vertex 1 has a non-finite y coordinate");
  BinaryTriangle inf = good;
  inf.coordinates[8] = std::numeric_limits<float>::infinity();  // vertex 2, z
  expect_offset_error("inf.ply", inf.bytes(), h + 32, "non-finite z coordinate");
  BinaryTriangle two = good;
  two.count = 2;
  two.indices = {0, 1};
  expect_offset_error("short.ply", two.bytes(), h + 36, "face has 2 vertices");
  expect_offset_error("trailing.ply", good.bytes() + "garbage", h + 36 + 13, "7 bytes of data after");
  // Trailing line breaks are tolerated.
  EXPECT_EQ(fabcore::read_mesh(write_bytes("newline.ply", good.bytes() + "\n")).num_faces(), 1u);

  // A header that promises 4 billion faces in a 100-byte file: an error, no allocation.
  BinaryTriangle liar = good;
  liar.header.replace(liar.header.find("element face 1"), 14, "element face 4000000");
  expect_offset_error("liar.ply", liar.bytes(), liar.header.size() + 36,
                      "declares 4000000 'face' elements of at least 1 bytes each but only 13");
  // Random bytes after a valid header.
  std::string noise = good.header;
  std::mt19937 generator(7);
  for (int i = 0; i < 49; ++i) noise += static_cast<char>(generator() & 0xff);
  const std::string noise_file = write_bytes("noise.ply", noise);
  EXPECT_THROW((void)fabcore::read_mesh(noise_file), InputError);
}

// ---- writers -------------------------------------------------------------------------------

using MeshIoWrite = MeshIoTest;

TEST_F(MeshIoWrite, AtomicWriteReplacesAndLeavesNoTemporary) {
  const std::string file = path("notes.txt");
  fabcore::write_file_atomic(file, "first");
  fabcore::write_file_atomic(file, std::string("second\0with a zero byte", 23));
  EXPECT_EQ(read_bytes(file), std::string("second\0with a zero byte", 23));
  EXPECT_EQ(folder_entries(), std::vector<std::string>{"notes.txt"});
}

TEST_F(MeshIoWrite, FailedWriteIntoMissingFolderLeavesNothing) {
  const std::string file = path("no/such/folder/mesh.obj");
  try {
    fabcore::write_mesh(file, polygon_mesh());
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find(file), std::string::npos) << error.what();
  }
  EXPECT_TRUE(folder_entries().empty());
}

TEST_F(MeshIoWrite, FailedRenameKeepsTheExistingTargetAndRemovesTheTemporary) {
  // The target is a non-empty folder: the rename fails after the temporary was written.
  const std::string target = path("target.ply");
  fs::create_directories(target);
  write_bytes("target.ply/keep.txt", "keep");
  try {
    fabcore::write_mesh(target, polygon_mesh());
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find(target), std::string::npos) << error.what();
  }
  EXPECT_EQ(folder_entries(), std::vector<std::string>{"target.ply"});
  EXPECT_TRUE(fs::is_directory(target));
  EXPECT_EQ(read_bytes(path("target.ply/keep.txt")), "keep");
}

TEST_F(MeshIoWrite, InvalidMeshDoesNotReplaceAnExistingFile) {
  const std::string file = path("box.obj");
  fabcore::write_mesh(file, polygon_mesh());
  const std::string before = read_bytes(file);

  MeshData bad_index = polygon_mesh();
  bad_index.face_vertices[5] = 8;
  MeshData bad_position = polygon_mesh();
  bad_position.positions[3].y() = std::numeric_limits<double>::quiet_NaN();
  MeshData bad_property = point_cloud();
  bad_property.vertex_properties[2].values[7] = 256;  // does not fit a uchar
  MeshData bad_int = point_cloud();
  bad_int.vertex_properties[1].values[0] = 0.5;  // not an integer
  MeshData short_property = point_cloud();
  short_property.vertex_properties[0].values.pop_back();
  MeshData two_corner_face = polygon_mesh();
  two_corner_face.face_offsets = {0, 2, static_cast<Index>(two_corner_face.face_vertices.size())};
  two_corner_face.face_groups.clear();
  const std::vector<std::pair<const MeshData*, std::string>> cases = {
      {&bad_index, "vertex index 8"},        {&bad_position, "vertex 3 has a non-finite"},
      {&bad_property, "'label' (uchar)"},    {&bad_int, "'id' (int)"},
      {&short_property, "'density' has 59"}, {&two_corner_face, "face 0 has 2 vertices"}};
  for (const auto& [mesh, what] : cases)
    for (const MeshFormat format :
         {MeshFormat::Obj, MeshFormat::Off, MeshFormat::PlyAscii, MeshFormat::PlyBinary}) {
      const bool ply_only = what.find('\'') != std::string::npos && what[0] == '\'';
      if (ply_only && format != MeshFormat::PlyAscii && format != MeshFormat::PlyBinary) continue;
      try {
        fabcore::write_mesh(file, *mesh, format);
        ADD_FAILURE() << "no InputError for " << what;
      } catch (const InputError& error) {
        const std::string message = error.what();
        EXPECT_NE(message.find(file), std::string::npos) << message;
        EXPECT_NE(message.find(what), std::string::npos) << message;
      }
      EXPECT_EQ(read_bytes(file), before);
      EXPECT_EQ(folder_entries(), std::vector<std::string>{"box.obj"});
    }
}

TEST_F(MeshIoWrite, UnknownExtensionIsRefused) {
  EXPECT_THROW(fabcore::write_mesh(path("mesh.stl"), polygon_mesh()), InputError);
  EXPECT_TRUE(folder_entries().empty());
}

}  // namespace

namespace {

// A file whose bytes and parsed mesh would not fit in the memory the machine (here the job's
// FAB_MEMORY_LIMIT) has free is refused before its bytes are read, naming the file; within
// the limit it reads.
class MeshIoMemory : public MeshIoTest {};

TEST_F(MeshIoMemory, FileBeyondTheFreeMemoryIsRefusedBeforeReading) {
  std::string text;
  for (int k = 0; k < 200; ++k) text += "v " + std::to_string(k) + " 0 0\n";
  text += "f 1 2 3\n";
  const std::string file = write_bytes("large.obj", text);
  setenv("FAB_MEMORY_LIMIT", "2K", 1);
  try {
    (void)fabcore::read_mesh(file);
    ADD_FAILURE() << "accepted";
  } catch (const fabcore::InputError& error) {
    EXPECT_NE(std::string(error.what()).find(file + ": reading a mesh file of"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("more than the 2.0 KiB this machine has free"), std::string::npos)
        << error.what();
  }
  setenv("FAB_MEMORY_LIMIT", "1M", 1);
  EXPECT_EQ(fabcore::read_mesh(file).num_vertices(), 200u);
  unsetenv("FAB_MEMORY_LIMIT");
}

}  // namespace
