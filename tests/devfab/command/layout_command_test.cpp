// `devfab layout` driven as a user drives it: its six outputs and what they hold, the
// report's fields, one-line refusals of bad arguments (status 2) and a layout that the cap
// stops (status 3), neither of which writes anything.
#include "devfab/command.h"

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

std::string read(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::size_t count_lines_starting(const std::string& text, const std::string& start) {
  std::size_t count = 0;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(start, 0) == 0) ++count;
  return count;
}

// The number after "key": in a JSON text (the first occurrence).
double json_number(const std::string& text, const std::string& key) {
  const std::string quoted = "\"" + key + "\": ";
  const std::size_t at = text.find(quoted);
  if (at == std::string::npos) return -1.0;
  const std::size_t start = at + quoted.size();
  const std::size_t end = text.find_first_not_of("-+.0123456789eE", start);
  if (end == start) return -1.0;
  return std::stod(text.substr(start, end - start));
}

class DevfabLayoutCommand : public ::testing::Test {
protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    folder_ = fs::temp_directory_path() / ("devfab_layout_" + std::string(info->name()) + "_" + std::to_string(getpid()));
    fs::remove_all(folder_);
    fs::create_directories(folder_);
  }
  void TearDown() override { fs::remove_all(folder_); }
  std::string path(const std::string& name) const { return (folder_ / name).string(); }

  struct Result {
    int status;
    std::string out, err;
  };
  static Result run(const std::vector<std::string>& arguments) {
    std::ostringstream out, err;
    const int status = devfab::devfab_main(arguments, out, err);
    return {status, out.str(), err.str()};
  }
  std::string generated(const std::string& shape) const {
    const std::string file = path(shape + ".obj");
    const Result result = run({"generate", shape, file});
    EXPECT_EQ(result.status, 0) << result.err;
    return file;
  }
  static void expect_one_line_error(const Result& result, int status, const std::string& part) {
    EXPECT_EQ(result.status, status);
    EXPECT_EQ(result.err.rfind("devfab: ", 0), 0u) << result.err;
    EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1) << result.err;
    EXPECT_NE(result.err.find(part), std::string::npos) << result.err;
  }

  fs::path folder_;
};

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

TEST_F(DevfabLayoutCommand, CapReachedIsStatusThreeAndWritesNothing) {
  const std::string mesh = generated("torus");
  const std::string out = path("out");
  const Result result = run({"layout", mesh, "--emax", "0.005", "--out", out, "--max-insertions", "1"});
  expect_one_line_error(result, 3, "cap of 1 path insertions");
  EXPECT_NE(result.err.find("patch "), std::string::npos) << result.err;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
