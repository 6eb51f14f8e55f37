// The catalogue of bad scenes and paths given to `biofab run`: each is refused with exit
// status 2 and one line on stderr that names the scene (and the JSON path of a bad value) and
// the problem, and nothing is written (the output folder is not even created).
#include "command_test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace {

namespace fs = std::filesystem;

struct BadScene {
  const char* name;
  std::string text;
  const char* problem;  // a part of the message: the JSON path or the defect
};

const std::string one = R"("spheroids": [{"center": [0, 0, 0], "radius": 1, "particles": 100}])";

std::vector<BadScene> catalogue() {
  std::string garbage;
  for (int k = 0; k < 300; ++k) garbage += static_cast<char>((k * 97 + 13) % 256);
  return {
      {"syntax.json", R"({"spheroids": [)", "syntax.json:1:"},
      {"empty.json", "", "JSON syntax error"},
      {"garbage.json", garbage, "JSON syntax error"},
      {"array.json", "[1, 2]", "must be an object"},
      {"no_spheroids.json", R"({"model": "solid"})", "spheroids: missing"},
      {"no_spheroid.json", R"({"spheroids": []})", "spheroids"},
      {"unknown_key.json", "{" + one + R"(, "colour": 3})", "colour: unknown key"},
      {"duplicate.json", "{" + one + R"(, "seed": 1, "seed": 2})", "seed: duplicate key"},
      {"radius_type.json", R"({"spheroids": [{"center": [0, 0, 0], "radius": "one", "particles": 100}]})",
       "spheroids[0].radius"},
      {"negative_radius.json", R"({"spheroids": [{"center": [0, 0, 0], "radius": -1, "particles": 100}]})",
       "spheroids[0].radius = -1"},
      {"short_center.json", R"({"spheroids": [{"center": [0, 0], "radius": 1, "particles": 100}]})",
       "spheroids[0].center"},
      {"overflow.json", R"({"spheroids": [{"center": [0, 0, 1e400], "radius": 1, "particles": 100}]})",
       "spheroids[0].center[2]"},
      {"no_center.json", R"({"spheroids": [{"radius": 1, "particles": 100}]})", "spheroids[0].center"},
      {"zero_particles.json", R"({"spheroids": [{"center": [0, 0, 0], "radius": 1, "particles": 0}]})",
       "spheroids[0].particles = 0"},
      {"fractional_particles.json", R"({"spheroids": [{"center": [0, 0, 0], "radius": 1, "particles": 10.5}]})",
       "spheroids[0].particles"},
      {"gigantic.json", R"({"spheroids": [{"center": [0, 0, 0], "radius": 1, "particles": 1000000000000}]})",
       "needs about"},
      {"model.json", "{" + one + R"(, "model": "gas"})", "model = \"gas\""},
      {"poisson.json", "{" + one + R"(, "material": {"poisson_ratio": 0.5}})", "material.poisson_ratio = 0.5"},
      {"young.json", "{" + one + R"(, "material": {"young_modulus": 0}})", "material.young_modulus"},
      {"dt_type.json", "{" + one + R"(, "time": {"dt": "fast"}})", "time.dt = \"fast\""},
      {"frames.json", "{" + one + R"(, "time": {"frames": -3}})", "time.frames = -3"},
      {"unstable.json", "{" + one + R"(, "time": {"dt": 5}})", "exceeds the stable time step"},
      {"adhesion.json", "{" + one + R"(, "interactions": {"adhesion": {"modulus": -1}}})",
       "interactions.adhesion.modulus = -1"},
      {"voxel.json", "{" + one + R"(, "output": {"surface": {"voxel_size": 0.0001}}})", "output.surface.voxel_size"},
      {"view.json", "{" + one + R"(, "output": {"view": [0, 0, 0]}})", "output.view"},
      {"units.json", "{" + one + R"(, "units": {"length": "furlong"}})", "units.length"},
  };
}

class BadInput : public biofab_test::CommandFixture {
protected:
  static void expect_one_line_error(const Result& result, const std::string& part) {
    EXPECT_EQ(result.status, 2);
    EXPECT_EQ(result.err.rfind("biofab: error: ", 0), 0u) << result.err;
    EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1) << result.err;
    EXPECT_NE(result.err.find(part), std::string::npos) << result.err;
  }
};

TEST_F(BadInput, BadScenesAreRefusedWithOneLineAndNothingWritten) {
  const std::vector<BadScene> cases = catalogue();
  for (const BadScene& bad : cases) {
    SCOPED_TRACE(bad.name);
    const std::string scene = path(bad.name);
    {
      std::ofstream file(scene, std::ios::binary);
      file << bad.text;
    }
    const std::string out = path(std::string("out_") + bad.name);
    const Result result = run({"run", scene, "--out", out, "--quiet"});
    expect_one_line_error(result, bad.problem);
    EXPECT_NE(result.err.find(scene), std::string::npos) << result.err;
    EXPECT_FALSE(fs::exists(out));
  }
  EXPECT_GE(cases.size(), 25u);
}

TEST_F(BadInput, PathsThatCannotBeReadOrWrittenAreRefused) {
  fs::create_directories(path("folder.json"));
  expect_one_line_error(run({"run", path("folder.json"), "--out", path("a"), "--quiet"}), "folder.json");
  expect_one_line_error(run({"run", path("missing.json"), "--out", path("b"), "--quiet"}), "cannot open the scene file");
  EXPECT_FALSE(fs::exists(path("a")));
  EXPECT_FALSE(fs::exists(path("b")));
  {
    std::ofstream(path("scene.json")) << R"({"spheroids": [{"center": [0, 0, 0], "radius": 1, "particles": 40}], "time": {"frames": 1}})";
    std::ofstream(path("plain")) << "x";
  }
  expect_one_line_error(run({"run", path("scene.json"), "--out", path("plain") + "/out", "--quiet"}), "--out");
  expect_one_line_error(run({"run", path("scene.json"), "--out", path("plain"), "--quiet"}), "--out");
}

}  // namespace
