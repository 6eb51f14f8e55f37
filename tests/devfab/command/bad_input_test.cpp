// The catalogue of bad meshes and paths given to `devfab run`: each is refused with exit
// status 2 and one line on stderr that names the input and the problem, and nothing is
// written (neither the output folder nor its staging folder).
#include "command_test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace {

using devfab_test::CommandTest;
namespace fs = std::filesystem;

struct BadMesh {
  const char* name;      // the file, whose extension picks the reader
  std::string contents;
  const char* problem;   // a part of the message that names the problem
};

// A closed ribbon along a figure of eight, one manifold component that passes through itself
// where the curve crosses.
std::string figure_of_eight_ribbon() {
  const int n = 48;
  std::string text;
  for (int k = 0; k < n; ++k) {
    const double t = 2.0 * M_PI * (k + 0.5) / n;  // no vertex where the curve crosses itself
    for (double z : {0.0, 1.0})
      text += "v " + std::to_string(std::sin(2.0 * t)) + " " + std::to_string(2.0 * std::sin(t)) + " " + std::to_string(z) + "\n";
  }
  for (int k = 0; k < n; ++k) {
    const int a = 2 * k + 1, b = 2 * ((k + 1) % n) + 1;
    text += "f " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(b + 1) + "\n";
    text += "f " + std::to_string(a) + " " + std::to_string(b + 1) + " " + std::to_string(a + 1) + "\n";
  }
  return text;
}

std::string binary_garbage() {
  std::string bytes;
  for (int k = 0; k < 400; ++k) bytes += static_cast<char>((k * 151 + 17) % 256);
  return bytes;
}

const std::string ply_header = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
                               "property float y\nproperty float z\nelement face 1\nproperty list uchar int "
                               "vertex_indices\nend_header\n";

std::vector<BadMesh> catalogue() {
  return {
      {"truncated.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n", "unexpected end of file"},
      {"garbage.off", binary_garbage(), "not an OFF file"},
      {"garbage.obj", binary_garbage(), "garbage.obj:"},
      {"garbage.ply", binary_garbage(), "garbage.ply"},
      {"wrong_counts.off", "OFF\n4 5 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n3 0 1 2\n3 1 3 2\n", "declares 4 vertices and 5 faces"},
      {"index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n", "face index 7 out of range"},
      {"index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", "face index 9 out of range"},
      {"negative.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -100 2 3\n", "face index -100 out of range"},
      {"index.ply", ply_header + std::string("\0\0\0\0\0\0\0\0\0\0\0\0\0\0\x80\x3f\0\0\0\0\0\0\0\0\0\0\0\0\0\0\x80\x3f\0\0\0\0\x03\0\0\0\0\x01\0\0\0\x05\0\0\0", 49), "out of range"},
      {"nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n", "is not finite"},
      {"inf.off", "OFF\n3 1 0\n0 0 0\n1 inf 0\n0 1 0\n3 0 1 2\n", "is not finite"},
      {"no_faces.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n", "no faces"},
      {"empty.obj", "", "the file is empty"},
      {"empty.off", "", "empty"},
      {"empty.ply", "", "empty"},
      {"non_manifold.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n", "non-manifold edge"},
      {"zero_area.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 3 0 0\nf 1 2 3\nf 2 3 4\n", "degenerate"},
      {"self_intersecting.obj", figure_of_eight_ribbon(), "intersects itself"},
      {"gigantic.off", "OFF\n99999999999 1 0\n0 0 0\n", "too large"},
      {"gigantic.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\nproperty "
                       "float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n",
       "4000000000 'vertex' elements"},
      {"truncated.ply", ply_header + "abc", "truncated file or wrong count"},
      {"version.ply", "ply\nformat ascii 2.0\nend_header\n", "unsupported PLY version"},
      {"two_corners.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n", "a face needs at least 3"},
      {"junk.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3 junk\n", "'junk' is not an integer"},
      {"mesh.stl", "solid x\n", "unknown mesh file extension"},
  };
}

TEST_F(CommandTest, BadMeshesAreRefusedWithOneLineAndNothingWritten) {
  const std::vector<BadMesh> cases = catalogue();
  for (const BadMesh& bad : cases) {
    SCOPED_TRACE(bad.name);
    const std::string mesh = path(bad.name);
    {
      std::ofstream file(mesh, std::ios::binary);
      file << bad.contents;
    }
    const std::string out = path(std::string("out_") + bad.name);
    const Result result = run({"run", mesh, "--out", out, "--quiet"});
    expect_one_line_error(result, 2, bad.problem);
    EXPECT_NE(result.err.find(bad.name), std::string::npos) << result.err;
    EXPECT_FALSE(fs::exists(out));
    EXPECT_FALSE(fs::exists(out + ".tmp"));
  }
  EXPECT_GE(cases.size(), 25u);
}

TEST_F(CommandTest, PathsThatCannotBeReadOrWrittenAreRefused) {
  fs::create_directories(path("folder.obj"));
  expect_one_line_error(run({"run", path("folder.obj"), "--out", path("a"), "--quiet"}), 2, "is a folder");
  expect_one_line_error(run({"run", path("missing.obj"), "--out", path("b"), "--quiet"}), 2, "cannot open the file");
  EXPECT_FALSE(fs::exists(path("a")));
  EXPECT_FALSE(fs::exists(path("b")));
  // An output folder under a plain file.
  const std::string mesh = generated("cylinder");
  { std::ofstream(path("plain")) << "x"; }
  const Result result = run({"run", mesh, "--out", path("plain") + "/out", "--quiet"});
  expect_one_line_error(result, 2, "plain");
}

}  // namespace
