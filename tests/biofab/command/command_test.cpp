// The `biofab` command end to end: files and headers written, bad scenes write nothing,
// exit statuses, output switches, thread-count independence, and the shipped fusion pair.
#include "biofab_test_support.h"
#include "command_test_support.h"
#include "biofab/command.h"

#include "fabcore/halfedge_mesh.h"
#include "fabcore/mesh_io.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace {

namespace fs = std::filesystem;

class AppCommand : public biofab_test::CommandFixture {};

using biofab_test::read;

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> result;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) result.push_back(line);
  return result;
}

// Two small spheroids pulled together: 2 x 20 particles, a handful of frames.
std::string tiny_scene(int frames, const std::string& output = R"({"particles": true, "metrics": true})") {
  return R"({"description": "tiny", "model": "solid",
    "spheroids": [{"center": [-1, 0, 0], "radius": 1, "particles": 40},
                  {"center": [1, 0, 0], "radius": 1, "particles": 40}],
    "interactions": {"lennard_jones": true, "attraction": {"strength": 0.5}, "adhesion": true},
    "time": {"dt": 0.01, "frames": )" + std::to_string(frames) + R"(}, "output": )" + output + "}";
}

TEST_F(AppCommand, RunWritesFramesMetricsAndReport) {
  const std::string scene = write_scene("tiny.json", tiny_scene(4));
  const std::string out = path("out");
  const Result result = run({"run", scene, "--out", out, "--quiet"});
  ASSERT_EQ(result.status, 0) << result.err;
  EXPECT_EQ(result.err, "");  // --quiet: no progress
  for (int frame = 0; frame <= 4; ++frame) {
    const std::string file = out + "/particles/" + biofab::frame_file_name(frame);
    ASSERT_TRUE(fs::exists(file)) << file;
    const fabcore::MeshData cloud = fabcore::read_mesh(file);
    ASSERT_EQ(cloud.num_vertices(), 80u);
    EXPECT_EQ(cloud.num_faces(), 0u);
    for (const char* name : {"vx", "vy", "vz", "spheroid"}) ASSERT_NE(cloud.find_property(name), nullptr) << name;
    const auto* spheroid = cloud.find_property("spheroid");
    EXPECT_EQ(spheroid->type, fabcore::VertexProperty::Type::Int32);
    EXPECT_EQ(cloud.find_property("vx")->type, fabcore::VertexProperty::Type::Float32);
    EXPECT_EQ(spheroid->values.front(), 0.0);
    EXPECT_EQ(spheroid->values.back(), 1.0);
  }
  EXPECT_FALSE(fs::exists(out + "/particles/" + biofab::frame_file_name(5)));
  const std::string ply = read(out + "/particles/frame_00000.ply");
  EXPECT_EQ(ply.rfind("ply\nformat binary_little_endian 1.0\n", 0), 0u);

  const auto metrics = lines(read(out + "/metrics.csv"));
  ASSERT_EQ(metrics.size(), 6u);  // header and frames 0..4
  EXPECT_EQ(metrics[0].rfind("frame,time,doublet_length,doublet_width,contact_length,sin2theta,mean_density,kinetic_energy", 0), 0u);
  EXPECT_EQ(metrics[0], biofab::metrics_header);
  EXPECT_EQ(metrics[1].rfind("0,0,", 0), 0u);
  EXPECT_EQ(metrics[5].rfind("4,0.04,", 0), 0u);
  EXPECT_FALSE(fs::exists(out + "/pairs.csv"));  // two spheroids: metrics.csv only
  EXPECT_NE(read(out + "/plots/metrics.svg").find("doublet length"), std::string::npos);
  EXPECT_FALSE(fs::exists(out + "/plots/silhouettes.svg"));  // no surfaces

  const nlohmann::json report = nlohmann::json::parse(read(out + "/report.json"));
  EXPECT_EQ(report["status"], "completed");
  EXPECT_EQ(report["particles"], 80);
  EXPECT_EQ(report["steps"], 4);
  EXPECT_EQ(report["dt"], 0.01);
  EXPECT_GE(report["wall_seconds"].get<double>(), 0.0);
  ASSERT_TRUE(report["stages"].is_object());
  EXPECT_TRUE(report["stages"].contains("elasticity"));
  EXPECT_TRUE(report["stages"].contains("sampling"));
  EXPECT_GE(report["threads"].get<int>(), 1);
  EXPECT_TRUE(report["warnings"].is_array());
  EXPECT_NEAR(report["simulated_time"].get<double>(), 0.04, 1e-12);
}

TEST_F(AppCommand, BadSceneWritesNothing) {
  const std::string out = path("never");
  const std::string scene = write_scene("bad.json", R"({"spheroids": [{"center": [-1, 0, 0], "radius": -2, "particles": 40},
                  {"center": [1, 0, 0], "radius": 1, "particles": 40}], "time": {"frames": 3}})");
  const Result result = run({"run", scene, "--out", out});
  EXPECT_EQ(result.status, 2);
  EXPECT_EQ(lines(result.err).size(), 1u) << result.err;
  EXPECT_NE(result.err.find("spheroids[0].radius"), std::string::npos) << result.err;
  EXPECT_FALSE(fs::exists(out));

  const Result syntax = run({"run", write_scene("syntax.json", "{\"model\": \"solid\",,}"), "--out", out});
  EXPECT_EQ(syntax.status, 2);
  EXPECT_NE(syntax.err.find("syntax.json:1:"), std::string::npos) << syntax.err;
  EXPECT_FALSE(fs::exists(out));

  const Result missing = run({"run", path("missing.json"), "--out", out});
  EXPECT_EQ(missing.status, 2);
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(AppCommand, NumericalFailureKeepsTheFramesSoFar) {
  // Two overlapping stiff spheroids stepped far beyond their stable time step diverge.
  const std::string scene = write_scene("wild.json", R"({"material": {"young_modulus": 50, "poisson_ratio": 0.49},
    "spheroids": [{"center": [0, 0, 0], "radius": 1, "particles": 40}, {"center": [0.8, 0, 0], "radius": 1, "particles": 40}],
    "interactions": {"lennard_jones": true}, "time": {"dt": 1, "frames": 50}})");
  const std::string out = path("out");
  // A fixed step above the stable limit is refused, naming the limit, and writes nothing;
  // `check` refuses it too; --force runs it anyway.
  const Result refused = run({"run", scene, "--out", out, "--quiet"});
  EXPECT_EQ(refused.status, 2) << refused.err;
  EXPECT_EQ(lines(refused.err).size(), 1u) << refused.err;
  EXPECT_NE(refused.err.find("time.dt = 1 exceeds the stable time step"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("--force"), std::string::npos) << refused.err;
  EXPECT_FALSE(fs::exists(out));
  const Result check = run({"check", scene});
  EXPECT_EQ(check.status, 2) << check.err;
  EXPECT_NE(check.out.find("dt: 1 REFUSED"), std::string::npos) << check.out;
  EXPECT_NE(check.err.find("exceeds the stable time step"), std::string::npos) << check.err;
  const Result result = run({"run", scene, "--out", out, "--quiet", "--force"});
  ASSERT_EQ(result.status, 3) << result.err;
  EXPECT_EQ(lines(result.err).size(), 1u) << result.err;
  EXPECT_NE(result.err.find("numerical failure"), std::string::npos) << result.err;
  EXPECT_TRUE(fs::exists(out + "/particles/frame_00000.ply"));
  const nlohmann::json report = nlohmann::json::parse(read(out + "/report.json"));
  EXPECT_EQ(report["status"], "numerical failure");
  EXPECT_FALSE(report["error"].get<std::string>().empty());
  const int frames = report["frames"];
  EXPECT_LT(frames, 50);
  EXPECT_TRUE(fs::exists(out + "/particles/" + biofab::frame_file_name(frames)));
  EXPECT_FALSE(fs::exists(out + "/particles/" + biofab::frame_file_name(frames + 1)));
  EXPECT_EQ(lines(read(out + "/metrics.csv")).size(), static_cast<std::size_t>(frames + 2));
}

TEST_F(AppCommand, SwitchedOffOutputsAreNotWritten) {
  const std::string out = path("out");
  const std::string scene = write_scene("quiet.json", tiny_scene(2, R"({"particles": false, "metrics": false})"));
  ASSERT_EQ(run({"run", scene, "--out", out, "--quiet"}).status, 0);
  EXPECT_FALSE(fs::exists(out + "/particles"));
  EXPECT_FALSE(fs::exists(out + "/metrics.csv"));
  EXPECT_TRUE(fs::exists(out + "/report.json"));
}

// A scene without output.surface pays nothing for surfaces: no stage, no folder, no columns.
TEST_F(AppCommand, NoSurfaceStageWithoutOutputSurface) {
  const std::string out = path("out");
  ASSERT_EQ(run({"run", write_scene("tiny.json", tiny_scene(2)), "--out", out, "--quiet"}).status, 0);
  EXPECT_FALSE(fs::exists(out + "/surface"));
  const nlohmann::json report = nlohmann::json::parse(read(out + "/report.json"));
  EXPECT_FALSE(report["stages"].contains("surface"));
  EXPECT_FALSE(report.contains("surface"));
  EXPECT_EQ(lines(read(out + "/metrics.csv"))[0], biofab::metrics_header);
}

// output.surface: an OBJ every `every` frames with a group per spheroid and the union, the
// surface columns of metrics.csv, the surface block and stage of report.json; a build without
// OpenVDB refuses the scene with status 2 and writes nothing.
TEST_F(AppCommand, RunWritesSurfacesEveryFewFrames) {
  const std::string out = path("out");
  const std::string scene = write_scene(
      "surface.json", tiny_scene(3, R"({"particles": false, "surface": {"voxels_per_diameter": 16, "every": 2}})"));
  const Result result = run({"run", scene, "--out", out, "--quiet"});
  if (!biofab::surfaces_available()) {
    EXPECT_EQ(result.status, 2);
    EXPECT_NE(result.err.find("BIOFAB_WITH_OPENVDB=ON"), std::string::npos) << result.err;
    EXPECT_FALSE(fs::exists(out));
    return;
  }
  ASSERT_EQ(result.status, 0) << result.err;
  for (int frame : {0, 2}) {
    const fabcore::MeshData mesh = fabcore::read_mesh(out + "/surface/" + biofab::surface_file_name(frame));
    EXPECT_EQ(mesh.group_names, (std::vector<std::string>{"spheroid_0", "spheroid_1", "union"}));
    EXPECT_GT(mesh.num_faces(), 100u);
  }
  EXPECT_FALSE(fs::exists(out + "/surface/" + biofab::surface_file_name(1)));
  const auto metrics = lines(read(out + "/metrics.csv"));
  ASSERT_EQ(metrics.size(), 5u);
  EXPECT_EQ(metrics[0], std::string(biofab::metrics_header) + biofab::surface_metrics_header);
  auto cells = [](const std::string& row) {
    std::vector<std::string> cells;
    std::istringstream in(row);
    for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
    if (!row.empty() && row.back() == ',') cells.push_back("");
    return cells;
  };
  const std::size_t first_surface_column = cells(biofab::metrics_header).size();
  const std::vector<std::string> frame0 = cells(metrics[1]), frame1 = cells(metrics[2]);
  ASSERT_EQ(frame0.size(), first_surface_column + 9);
  ASSERT_EQ(frame1.size(), first_surface_column + 9);
  // surface_volume is the enclosed volume of the written union (to the 12 digits of the table).
  {
    const fabcore::MeshData written = fabcore::read_mesh(out + "/surface/" + biofab::surface_file_name(0));
    fabcore::MeshData whole;
    for (std::size_t f = 0; f < written.num_faces(); ++f)
      if (written.group_names[written.face_groups[f]] == "union")
        whole.add_face(std::vector<fabcore::Index>(written.face_vertices.begin() + written.face_offsets[f],
                                                   written.face_vertices.begin() + written.face_offsets[f + 1]));
    whole.positions = written.positions;
    EXPECT_NEAR(std::stod(frame0[first_surface_column + 1]) /
                    fabcore::signed_volume(fabcore::HalfedgeMesh::from_data(whole)), 1.0, 1e-10);
  }
  EXPECT_EQ(frame1[first_surface_column + 1], "");  // no surface in frame 1
  // The silhouette of the two spheres 2 apart at frame 0: 4 long, 2 wide, within a voxel of 1/8.
  EXPECT_NEAR(std::stod(frame0[first_surface_column + 5]), 4.0, 0.125);
  EXPECT_NEAR(std::stod(frame0[first_surface_column + 6]), 2.0, 0.125);
  // The pictures: metrics with the surface's measures dashed, and one silhouette per surface frame.
  const std::string plot = read(out + "/plots/metrics.svg"), strip = read(out + "/plots/silhouettes.svg");
  EXPECT_NE(plot.find("length (surface)"), std::string::npos);
  EXPECT_NE(plot.find("stroke-dasharray"), std::string::npos);
  std::size_t silhouettes = 0;
  for (std::size_t at = strip.find("<path"); at != std::string::npos; at = strip.find("<path", at + 1)) ++silhouettes;
  EXPECT_EQ(silhouettes, 2u);
  if (std::system("command -v rsvg-convert >/dev/null 2>&1") == 0) {
    for (const char* name : {"metrics", "silhouettes"}) {
      const std::string png = path(std::string(name) + ".png");
      EXPECT_EQ(std::system(("rsvg-convert -o '" + png + "' '" + out + "/plots/" + name + ".svg'").c_str()), 0) << name;
      EXPECT_GT(fs::file_size(png), 1000u) << name;
    }
  }
  const nlohmann::json report = nlohmann::json::parse(read(out + "/report.json"));
  EXPECT_TRUE(report["stages"].contains("surface"));
  EXPECT_EQ(report["surface"]["mode"], "advect");
  EXPECT_EQ(report["surface"]["frames"], 2);
  EXPECT_DOUBLE_EQ(report["surface"]["voxel_size"].get<double>(), 2.0 / 16.0);
  EXPECT_TRUE(report["surface"].contains("largest_distance_voxels"));
}

TEST_F(AppCommand, SameOutputWithOneAndTwoThreads) {
  const std::string scene = write_scene("tiny.json", tiny_scene(6));
  ASSERT_EQ(run({"run", scene, "--out", path("one"), "--threads", "1", "--quiet"}).status, 0);
  ASSERT_EQ(run({"run", scene, "--out", path("two"), "--threads", "2", "--quiet"}).status, 0);
  for (int frame = 0; frame <= 6; ++frame) {
    const std::string name = "/particles/" + biofab::frame_file_name(frame);
    EXPECT_EQ(read(path("one") + name), read(path("two") + name)) << name;
  }
  EXPECT_EQ(read(path("one") + "/metrics.csv"), read(path("two") + "/metrics.csv"));
  const nlohmann::json one = nlohmann::json::parse(read(path("one") + "/report.json"));
  const nlohmann::json two = nlohmann::json::parse(read(path("two") + "/report.json"));
  EXPECT_EQ(one["threads"], 1);
  EXPECT_EQ(two["threads"], 2);
}

TEST_F(AppCommand, ThreeSpheroidsGetPairsCsv) {
  const std::string scene = write_scene("three.json", R"({
    "spheroids": [{"center": [0, 0, 0], "radius": 1, "particles": 40}, {"center": [2.05, 0, 0], "radius": 1, "particles": 40},
                  {"center": [5, 0, 0], "radius": 1, "particles": 40}], "time": {"frames": 2}})");
  ASSERT_EQ(run({"run", scene, "--out", path("out"), "--quiet"}).status, 0);
  const auto pairs = lines(read(path("out") + "/pairs.csv"));
  ASSERT_EQ(pairs.size(), 1u + 3u * 2u);  // frames 0..2, two pairs each
  EXPECT_EQ(pairs[0], biofab::pairs_header);
  EXPECT_EQ(pairs[1].rfind("0,0,0,1,", 0), 0u);
  EXPECT_EQ(pairs[2].rfind("0,0,1,2,", 0), 0u);
}

TEST_F(AppCommand, SurfaceTensionOfASolidSceneIsNamedAsLeftOut) {
  const std::string body = R"("material": {"surface_tension": 0.5},
    "spheroids": [{"center": [0, 0, 0], "radius": 1, "particles": 40}], "time": {"frames": 1}})";
  const std::string solid = write_scene("solid.json", "{" + body);
  const Result check = run({"check", solid});
  EXPECT_EQ(check.status, 0) << check.err;
  EXPECT_NE(check.out.find("warning: spheroids[0].material.surface_tension: acts in the fluid model only"),
            std::string::npos)
      << check.out;
  const Result ran = run({"run", solid, "--out", path("solid"), "--quiet"});
  EXPECT_EQ(ran.status, 0) << ran.err;
  const nlohmann::json report = nlohmann::json::parse(read(path("solid") + "/report.json"));
  ASSERT_EQ(report["warnings"].size(), 1u) << report["warnings"];
  EXPECT_EQ(report["warnings"][0].get<std::string>().rfind("spheroids[0].material.surface_tension", 0), 0u);
  const std::string fluid = write_scene("fluid.json", R"({"model": "fluid", )" + body);
  const Result quiet = run({"check", fluid});
  EXPECT_EQ(quiet.status, 0) << quiet.err;
  EXPECT_EQ(quiet.out.find("warning"), std::string::npos) << quiet.out;
  // The fluid's own density at the start, beside the rest density the pressure is taken from.
  EXPECT_NE(quiet.out.find("fluid density at the start: mean "), std::string::npos) << quiet.out;
  EXPECT_NE(quiet.out.find("(rest_density 1)"), std::string::npos) << quiet.out;
  EXPECT_EQ(check.out.find("fluid density"), std::string::npos) << check.out;
}

TEST_F(AppCommand, CheckHelpVersionAndArguments) {
  const std::string scene = write_scene("tiny.json", tiny_scene(3));
  const Result check = run({"check", scene});
  EXPECT_EQ(check.status, 0) << check.err;
  EXPECT_NE(check.out.find("80 particles (40, 40)"), std::string::npos) << check.out;
  EXPECT_NE(check.out.find("stable time step: "), std::string::npos) << check.out;
  EXPECT_NE(check.out.find("dt: 0.01"), std::string::npos) << check.out;
  EXPECT_FALSE(fs::exists(path("biofab-output")));

  EXPECT_EQ(run({"--help"}).status, 0);
  EXPECT_NE(run({"--help"}).out.find("biofab run"), std::string::npos);
  EXPECT_EQ(run({"--version"}).out, "biofab 0.1.0\n");
  EXPECT_EQ(run({}).status, 2);
  EXPECT_EQ(run({"simulate"}).status, 2);
  EXPECT_EQ(run({"run", scene, "--threads", "zero"}).status, 2);
  EXPECT_EQ(run({"run", scene, "--frames", "0"}).status, 2);
  EXPECT_EQ(run({"run", scene, "--colour"}).status, 2);
  EXPECT_EQ(run({"check"}).status, 2);

  const Result frames = run({"run", scene, "--out", path("out"), "--frames", "2", "--quiet"});
  ASSERT_EQ(frames.status, 0);
  EXPECT_EQ(lines(read(path("out") + "/metrics.csv")).size(), 4u);

  const Result progress = run({"run", scene, "--out", path("out2")});
  ASSERT_EQ(progress.status, 0);
  EXPECT_NE(progress.err.find("frame 3/3"), std::string::npos) << progress.err;
}

std::string text_field(const std::string& row, int column) {
  std::istringstream in(row);
  std::string value;
  for (int c = 0; c <= column; ++c) std::getline(in, value, ',');
  return value;
}

double field(const std::string& row, int column) { return std::stod(text_field(row, column)); }

int column_of(const std::string& name) {
  std::istringstream in(biofab::metrics_header);
  int column = 0;
  for (std::string value; std::getline(in, value, ','); ++column)
    if (value == name) return column;
  ADD_FAILURE() << "no column " << name;
  return 0;
}

TEST_F(AppCommand, AccuracyIndicatorsOfAUniformlyDampedTranslation) {
  // A free spheroid translating at v under the medium's damping d moves rigidly: its
  // momentum after n steps is P0 keep^n with keep = (1 - d)^(dt / 0.01), its energy is all
  // kinetic, its volume and neighbourhoods do not change.
  const double speed = 0.2, damping = 0.05, dt = 0.005;
  const std::string scene = write_scene("glide.json", R"({"spheroids": [{"center": [0, 0, 0], "radius": 1,
    "particles": 60, "velocity": [0.2, 0, 0]}], "medium": {"damping": 0.05},
    "time": {"dt": 0.005, "frames": 4, "steps_per_frame": 3}, "output": {"particles": false}})");
  const Result result = run({"run", scene, "--out", path("out"), "--quiet"});
  ASSERT_EQ(result.status, 0) << result.err;
  const auto rows = lines(read(path("out") + "/metrics.csv"));
  ASSERT_EQ(rows.size(), 6u);
  const double mass = field(rows[1], column_of("mean_density")) * field(rows[1], column_of("total_volume"));
  const double keep = std::pow(1.0 - damping, dt / 0.01);
  double previous_energy = 0.5 * mass * speed * speed;
  for (int frame = 0; frame <= 4; ++frame) {
    const std::string& row = rows[static_cast<std::size_t>(frame) + 1];
    const double factor = std::pow(keep, 3 * frame);
    const double energy = 0.5 * mass * std::pow(speed * factor, 2);
    EXPECT_NEAR(field(row, column_of("momentum_drift")), mass * speed * (1.0 - factor), 1e-12) << frame;
    EXPECT_NEAR(field(row, column_of("total_energy")), energy, 1e-12) << frame;
    EXPECT_NEAR(field(row, column_of("potential_energy")), 0.0, 1e-14) << frame;
    if (frame > 0) {
      EXPECT_NEAR(field(row, column_of("energy_change_per_step")), (energy - previous_energy) / 3.0, 1e-12);
      EXPECT_DOUBLE_EQ(field(row, column_of("dt")), dt);
    }
    EXPECT_NEAR(field(row, column_of("volume_drift")), 0.0, 1e-12) << frame;
    EXPECT_EQ(field(row, column_of("neighbour_change")), 0.0) << frame;
    EXPECT_GT(field(row, column_of("stable_dt")), dt);
    previous_energy = energy;
  }
  const nlohmann::json report = nlohmann::json::parse(read(path("out") + "/report.json"));
  const nlohmann::json& accuracy = report["accuracy"];
  EXPECT_NEAR(accuracy["largest_momentum_drift"].get<double>(), mass * speed * (1.0 - std::pow(keep, 12)), 1e-12);
  EXPECT_NEAR(accuracy["momentum_scale"].get<double>(), mass * speed, 1e-12);
  EXPECT_EQ(accuracy["largest_energy_increase_per_step"].get<double>(), 0.0);  // it only loses energy
  EXPECT_EQ(accuracy["largest_neighbour_change"].get<int>(), 0);
  EXPECT_LT(accuracy["largest_volume_drift"].get<double>(), 1e-12);
  const double ratio = accuracy["largest_dt_over_stable"].get<double>();
  EXPECT_GT(ratio, 0.0);
  EXPECT_LT(ratio, 1.0);
  EXPECT_NEAR(ratio, dt / report["stable_dt"].get<double>(), 0.01 * ratio);
}

TEST_F(AppCommand, EnergyIndicatorCountsGravity) {
  // A free spheroid falling rigidly without damping: symplectic Euler under a constant g
  // changes the kinetic plus gravitational energy by exactly -M |g|^2 dt^2 / 2 per step.
  const double g = 2.0, dt = 0.005;
  const std::string scene = write_scene("fall.json", R"({"spheroids": [{"center": [0, 0, 0], "radius": 1,
    "particles": 60}], "gravity": [0, -2, 0], "medium": {"damping": 0},
    "time": {"dt": 0.005, "frames": 3, "steps_per_frame": 2}, "output": {"particles": false}})");
  const Result result = run({"run", scene, "--out", path("out"), "--quiet"});
  ASSERT_EQ(result.status, 0) << result.err;
  const auto rows = lines(read(path("out") + "/metrics.csv"));
  ASSERT_EQ(rows.size(), 5u);
  const double mass = field(rows[1], column_of("mean_density")) * field(rows[1], column_of("total_volume"));
  for (int frame = 1; frame <= 3; ++frame) {
    const std::string& row = rows[static_cast<std::size_t>(frame) + 1];
    EXPECT_NEAR(field(row, column_of("energy_change_per_step")), -0.5 * mass * g * g * dt * dt, 1e-9 * mass) << frame;
  }
}

TEST_F(AppCommand, AccuracyIndicatorsCanBeSwitchedOff) {
  // The same frames, with empty indicator columns and no `accuracy` in the report.
  const std::string on = write_scene("on.json", tiny_scene(3));
  const std::string off =
      write_scene("off.json", tiny_scene(3, R"({"particles": true, "metrics": true, "accuracy": false})"));
  ASSERT_EQ(run({"run", on, "--out", path("on"), "--quiet"}).status, 0);
  ASSERT_EQ(run({"run", off, "--out", path("off"), "--quiet"}).status, 0);
  EXPECT_EQ(read(path("on") + "/particles/frame_00003.ply"), read(path("off") + "/particles/frame_00003.ply"));
  const auto with = lines(read(path("on") + "/metrics.csv"));
  const auto without = lines(read(path("off") + "/metrics.csv"));
  ASSERT_EQ(with.size(), without.size());
  const int first = column_of("potential_energy");
  for (std::size_t r = 1; r < with.size(); ++r) {
    // The morphology and conservation columns agree; the indicator columns are empty.
    std::size_t end = 0;  // the comma before column `first`
    for (int c = 0; c < first; ++c) end = with[r].find(',', c == 0 ? 0 : end + 1);
    EXPECT_EQ(without[r], with[r].substr(0, end) + ",,,,,,,,,,") << r;
  }
  EXPECT_TRUE(nlohmann::json::parse(read(path("on") + "/report.json")).contains("accuracy"));
  EXPECT_FALSE(nlohmann::json::parse(read(path("off") + "/report.json")).contains("accuracy"));
}

TEST_F(AppCommand, AutomaticTimeStepSubStepsEachFrame) {
  // A stiff fluid whose stable step is below the frame time: frames keep their time, each is
  // sub-stepped within the limit.
  const std::string scene = write_scene("auto.json", R"({"model": "fluid", "material": {"young_modulus": 30,
    "poisson_ratio": 0.45}, "spheroids": [{"center": [0, 0, 0], "radius": 1, "particles": 60}],
    "time": {"dt": "auto", "frames": 3, "frame_time": 0.05}, "output": {"particles": false}})");
  const Result result = run({"run", scene, "--out", path("out"), "--quiet"});
  ASSERT_EQ(result.status, 0) << result.err;
  const auto rows = lines(read(path("out") + "/metrics.csv"));
  ASSERT_EQ(rows.size(), 5u);
  for (int frame = 1; frame <= 3; ++frame) {
    const std::string& row = rows[static_cast<std::size_t>(frame) + 1];
    EXPECT_NEAR(field(row, column_of("time")), 0.05 * frame, 1e-12);
    EXPECT_LT(field(row, column_of("dt")), 0.05);
    EXPECT_EQ(text_field(row, column_of("volume_drift")), "");  // a solid's indicator
    EXPECT_NE(text_field(row, column_of("density_drift")), "");
  }
  const nlohmann::json report = nlohmann::json::parse(read(path("out") + "/report.json"));
  EXPECT_EQ(report["dt_mode"], "auto");
  EXPECT_GT(report["steps"].get<int>(), 3);
  EXPECT_LT(report["dt_max"].get<double>(), 0.05);
  EXPECT_LE(report["dt_max"].get<double>(), report["stable_dt"].get<double>() * (1.0 + 1e-9));
  EXPECT_TRUE(report["accuracy"].contains("largest_density_drift"));
  EXPECT_FALSE(report["accuracy"].contains("largest_volume_drift"));
}

// Every run with metrics and accuracy reports its distance from convergence: the same scene
// with half the particles beside it (output.h, ResolutionCheck).
TEST_F(AppCommand, ReportsTheDifferenceFromARunWithHalfTheParticles) {
  const std::string scene = write_scene("doublet.json", R"({
    "spheroids": [{"center": [-1.05, 0, 0], "radius": 1, "particles": 80},
                  {"center": [1.05, 0, 0], "radius": 1, "particles": 80}],
    "interactions": {"attraction": true}, "time": {"dt": 0.01, "frames": 20}, "output": {"particles": false}})");
  const Result result = run({"run", scene, "--out", path("doublet"), "--quiet"});
  ASSERT_EQ(result.status, 0) << result.err;
  const nlohmann::json report = nlohmann::json::parse(read(path("doublet") + "/report.json"));
  ASSERT_TRUE(report.contains("resolution")) << report.dump(2);
  const nlohmann::json& resolution = report["resolution"];
  EXPECT_EQ(resolution["companion_particles"], nlohmann::json::array({40, 40}));
  EXPECT_DOUBLE_EQ(resolution["spacing_ratio"].get<double>(), std::cbrt(2.0));
  const double length = resolution["length_difference"], contact = resolution["contact_length_difference"];
  EXPECT_GE(length, 0.0);
  EXPECT_GE(contact, 0.0);
  // The two runs sample the same spheres: their silhouettes differ by a fraction of a spacing.
  EXPECT_LT(length, 0.35);
  EXPECT_NEAR(resolution["estimated_error"].get<double>(), std::max(length, contact) / (std::cbrt(2.0) - 1.0), 1e-12);
  EXPECT_TRUE(report["stages"].contains("resolution_check"));
  // Too few particles for half of them to carry the neighbourhoods: said, not run.
  const std::string small = write_scene("small.json", R"({
    "spheroids": [{"center": [-1.05, 0, 0], "radius": 1, "particles": 40},
                  {"center": [1.05, 0, 0], "radius": 1, "particles": 40}],
    "time": {"frames": 2}, "output": {"particles": false}})");
  ASSERT_EQ(run({"run", small, "--out", path("small"), "--quiet"}).status, 0);
  const nlohmann::json skipped = nlohmann::json::parse(read(path("small") + "/report.json"));
  EXPECT_NE(skipped["resolution"]["skipped"].get<std::string>().find("neighbours"), std::string::npos);
}

TEST_F(AppCommand, ShippedFusionPairFuses) {
  // The README's example on a reduced frame count: the contact grows from nothing, the
  // doublet shortens, and the total volume stays within 5 %.
  const std::string scene = biofab::testing::source_dir() + "/examples/scenes/fusion_pair.json";
  const std::string out = path("fusion");
  const Result result = run({"run", scene, "--out", out, "--frames", "80", "--quiet"});
  ASSERT_EQ(result.status, 0) << result.err;
  const auto rows = lines(read(out + "/metrics.csv"));
  ASSERT_EQ(rows.size(), 82u);
  const std::string& first = rows[1];
  const std::string& last = rows.back();
  std::printf("fusion_pair frame 0: length %.4f contact %.4f volume %.5f; frame 80: length %.4f contact %.4f "
              "sin2theta %.4f volume %.5f\n",
              field(first, 2), field(first, 4), field(first, 8), field(last, 2), field(last, 4), field(last, 5),
              field(last, 8));
  EXPECT_LT(field(first, 4), 0.05);                    // no contact at the start
  EXPECT_GT(field(last, 4), field(first, 4) + 0.3);    // contact grows
  EXPECT_LT(field(last, 2), field(first, 2) - 0.02);   // doublet shortens
  EXPECT_NEAR(field(last, 8) / field(first, 8), 1.0, 0.05);
}

}  // namespace
