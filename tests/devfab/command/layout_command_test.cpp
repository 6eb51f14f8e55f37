// `devfab layout` driven as a user drives it: its six outputs and what they hold, the
// report's fields, one-line refusals of bad arguments (status 2) and a layout that the cap
// stops (status 3), neither of which writes anything.
#include "command_test_support.h"

namespace {

using namespace devfab_test;

class DevfabLayoutCommand : public CommandTest {};

TEST_F(DevfabLayoutCommand, WritesTheLayoutAndItsReport) {
  const std::string mesh = generated("cylinder");
  const std::string out = path("out");
  const Result result = run({"layout", mesh, "--emax", "0.01", "--out", out, "--threads", "2"});
  ASSERT_EQ(result.status, 0) << result.err;
  EXPECT_NE(result.out.find("1 patches"), std::string::npos) << result.out;
  for (const char* file : {"prepared.obj", "paths.obj", "layout.obj", "morphed.obj", "rulings.obj", "layout.json"})
    EXPECT_TRUE(fs::exists(fs::path(out) / file)) << file;
  const std::string json = read(fs::path(out) / "layout.json");
  // A cut cylinder is one developable patch.
  EXPECT_EQ(json_number(json, "patches"), 1.0);
  EXPECT_EQ(json_number(json, "emax"), 0.01);
  const double displacement = json_number(json, "max_displacement");
  EXPECT_GE(displacement, 0.0);
  EXPECT_LE(displacement, 0.01);
  EXPECT_EQ(json_number(json, "prepare_distance"), 0.0);  // the generated cylinder is not remeshed
  EXPECT_GE(json_number(json, "evaluations"), 2.0);
  EXPECT_EQ(json_number(json, "threads"), 2.0);
  EXPECT_EQ(json_number(json, "features"), 0.0);  // a cylinder has no crease
  std::size_t entries = 0;
  for (std::size_t at = json.find("{\"id\": "); at != std::string::npos; at = json.find("{\"id\": ", at + 1)) ++entries;
  EXPECT_EQ(entries, 1u);  // one per_patch entry per patch
  EXPECT_GT(json_number(json, "seconds"), 0.0);
  for (const char* key : {"\"inserted\": [", "\"removed\": [", "\"stages\": {", "\"per_patch\": [", "\"ruling_family\": \"",
                          "\"disk\": true", "\"arcs\": 4"})
    EXPECT_NE(json.find(key), std::string::npos) << key;
  // layout.obj: one group per patch over the refined surface; morphed.obj: the rulings as
  // edges; rulings.obj: one polyline per ruling.
  const std::string layout = read(fs::path(out) / "layout.obj");
  EXPECT_EQ(count_lines_starting(layout, "g patch_"), 1u);
  EXPECT_GT(count_lines_starting(layout, "f "), 2000u);
  const std::string morphed = read(fs::path(out) / "morphed.obj");
  const std::size_t rulings = count_lines_starting(morphed, "l ");
  EXPECT_GE(rulings, 10u);
  EXPECT_EQ(count_lines_starting(read(fs::path(out) / "rulings.obj"), "l "), rulings);
  EXPECT_GE(count_lines_starting(read(fs::path(out) / "paths.obj"), "l "), 1u);
}

TEST_F(DevfabLayoutCommand, BadArgumentsAreOneLineAndWriteNothing) {
  const std::string mesh = generated("cylinder");
  const std::string out = path("out");
  expect_one_line_error(run({"layout", mesh, "--out", out}), 2, "--emax");
  expect_one_line_error(run({"layout", mesh, "--emax", "2", "--out", out}), 2, "--emax");
  expect_one_line_error(run({"layout", mesh, "--emax", "0.01"}), 2, "--out");
  expect_one_line_error(run({"layout", mesh, "--emax", "0.01", "--out", out, "--symmetry", "w"}), 2, "--symmetry");
  expect_one_line_error(run({"layout", mesh, "--emax", "0.01", "--out", out, "--max-arcs", "1"}), 2, "--max-arcs");
  expect_one_line_error(run({"layout", mesh, "--emax", "0.01", "--out", out, "--threads", "0"}), 2, "--threads");
  expect_one_line_error(run({"layout", path("missing.obj"), "--emax", "0.01", "--out", out}), 2, "missing.obj");
  EXPECT_FALSE(fs::exists(out));
}

// A symmetric layout of a surface that is not its own mirror image could not be within
// emax of it: the cone (apex up, along z) is refused with --symmetry z, its mirror image
// 0.18 of the diagonal away, and laid out with --symmetry x, a plane it is symmetric about.
TEST_F(DevfabLayoutCommand, SymmetryOfAnAsymmetricSurfaceIsRefused) {
  const std::string mesh = generated("cone");
  const std::string out = path("out");
  const Result refused = run({"layout", mesh, "--emax", "0.02", "--out", out, "--symmetry", "z"});
  expect_one_line_error(refused, 2, "--symmetry z: the surface is not mirror-symmetric about z = ");
  EXPECT_NE(refused.err.find("without --symmetry"), std::string::npos) << refused.err;
  EXPECT_FALSE(fs::exists(out));
  const Result laid = run({"layout", mesh, "--emax", "0.02", "--out", out, "--symmetry", "x", "--quiet"});
  EXPECT_EQ(laid.status, 0) << laid.err;
}

TEST_F(DevfabLayoutCommand, CapReachedIsStatusThreeAndWritesNothing) {
  const std::string mesh = generated("torus");
  const std::string out = path("out");
  const Result result = run({"layout", mesh, "--emax", "0.005", "--out", out, "--max-insertions", "1"});
  expect_one_line_error(result, 3, "cap of 1 path insertions");
  EXPECT_NE(result.err.find("patch "), std::string::npos) << result.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(DevfabLayoutCommand, TimeCapReachedIsStatusThreeAndWritesNothing) {
  const std::string mesh = generated("torus");
  const std::string out = path("out");
  // The torus needs insertions; a cap of a microsecond stops the loop before the first.
  const Result result = run({"layout", mesh, "--emax", "0.005", "--out", out, "--max-seconds", "1e-6"});
  expect_one_line_error(result, 3, "time cap of 1e-06 s: 0 path insertions");
  EXPECT_FALSE(fs::exists(out));
  expect_one_line_error(run({"layout", mesh, "--emax", "0.005", "--out", out, "--max-seconds", "0"}), 2, "--max-seconds");
}

}  // namespace
