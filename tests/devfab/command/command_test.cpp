// The devfab command driven in-process as a user drives it: help and version, exit
// statuses and one-line messages for bad arguments and input, the four field outputs with
// their values, byte-identical on a second run, the benchmark table and `generate`.
#include "command_test_support.h"
#include "devfab/command.h"
#include "devfab/field.h"
#include "devfab/output.h"
#include "devfab/prepare.h"
#include "devfab/procedural.h"
#include "devfab/version.h"

#include "fabcore/mesh_io.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace {

namespace fs = std::filesystem;

const char* const output_files[] = {"cross_field.csv", "singularities.csv", "paths.obj", "field.svg"};

using devfab_test::read;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<double> cells_of(const std::string& line, char separator) {
  std::vector<double> values;
  std::istringstream in(line);
  for (std::string cell; std::getline(in, cell, separator);)
    if (!cell.empty()) values.push_back(std::stod(cell));
  return values;
}

// A fresh scratch folder per test (command_test_support.h).
class DevfabCommand : public devfab_test::CommandTest {
protected:
  // The shipped disk (devfab generate disk), written into the scratch folder.
  std::string disk() const {
    const std::string file = path("disk.obj");
    const Result result = run({"generate", "disk", file});
    EXPECT_EQ(result.status, 0) << result.err;
    return file;
  }

  // A failure is exactly one line on standard error, prefixed with the program's name, and
  // nothing on standard output.
  static void expect_one_line_error(const Result& result, int status, const std::string& part) {
    CommandTest::expect_one_line_error(result, status, part);
    EXPECT_TRUE(result.out.empty()) << result.out;
    EXPECT_EQ(result.err.back(), '\n');
  }
};

TEST_F(DevfabCommand, HelpPrintsTheUsageAndExitsZero) {
  for (const char* flag : {"--help", "-h", "help"}) {
    const Result result = run({flag});
    EXPECT_EQ(result.status, 0) << flag;
    EXPECT_EQ(result.out, devfab::usage()) << flag;
    EXPECT_TRUE(result.err.empty()) << flag;
  }
  const std::string text = devfab::usage();
  EXPECT_EQ(text.rfind("usage:\n", 0), 0u);
  for (const char* part : {"devfab field MESH --out DIR", "--bench", "devfab generate SHAPE FILE", "--quiet"})
    EXPECT_NE(text.find(part), std::string::npos) << part;
}

TEST_F(DevfabCommand, NoArgumentsPrintTheUsageAsAnError) {
  const Result result = run({});
  EXPECT_EQ(result.status, 2);
  EXPECT_TRUE(result.out.empty());
  EXPECT_EQ(result.err, devfab::usage());
}

TEST_F(DevfabCommand, VersionPrintsTheLibraryVersion) {
  const Result result = run({"--version"});
  EXPECT_EQ(result.status, 0);
  EXPECT_EQ(result.out, "devfab 0.1.0\n");
  EXPECT_EQ(result.out, "devfab " + devfab::version() + "\n");
}

TEST_F(DevfabCommand, UnknownOptionIsOneLineNamingItAndWritesNothing) {
  const std::string mesh = disk();
  const Result result = run({"field", mesh, "--out", path("out"), "--frobnicate"});
  expect_one_line_error(result, 2, "'--frobnicate'");
  EXPECT_NE(result.err.find("devfab --help"), std::string::npos) << result.err;
  EXPECT_FALSE(fs::exists(path("out")));
}

TEST_F(DevfabCommand, MissingMeshFileIsOneLineNamingTheFile) {
  const std::string missing = path("missing.obj");
  const Result result = run({"field", missing, "--out", path("out")});
  expect_one_line_error(result, 2, missing);
  EXPECT_FALSE(fs::exists(path("out")));
}

TEST_F(DevfabCommand, BadArgumentsAreRefusedWithTheRule) {
  const std::string mesh = disk();
  const std::string out = path("out");
  expect_one_line_error(run({"field", mesh, "--out", out, "--alignment", "abc"}), 2,
                        "--alignment expects a number, got 'abc'");
  expect_one_line_error(run({"field", mesh, "--out", out, "--paths", "-1"}), 2, "--paths must be >= 0");
  expect_one_line_error(run({"field", mesh, "--out", out, "--smoothing-length", "0"}), 2,
                        "--smoothing-length must be > 0");
  expect_one_line_error(run({"field", mesh, "--out", out, "--target-edge", "-0.5"}), 2, "--target-edge must be > 0");
  expect_one_line_error(run({"field", mesh, "--out"}), 2, "--out needs a value");
  expect_one_line_error(run({"field", mesh}), 2, "devfab field needs --out DIR");
  expect_one_line_error(run({"field", "--out", out}), 2, "devfab field needs a MESH");
  expect_one_line_error(run({"field", mesh, mesh, "--out", out}), 2, "more than one mesh given");
  expect_one_line_error(run({"field", "--bench", "--sizes", "5000,50"}), 2, "--sizes entries must be >= 100");
  expect_one_line_error(run({"frobnicate"}), 2, "unknown command 'frobnicate'");
  EXPECT_FALSE(fs::exists(out));
}

// Found by fuzz_devfab_args (tests/fuzz/corpus/devfab_args/crash_field_sizes.txt and
// crash_field_paths.txt): devfab field's --sizes and --paths took any number above their
// minimum and cast it to an integer, undefined beyond its range (UBSan: "9.91e+203 is
// outside the range of representable values of type 'unsigned long'").
TEST_F(DevfabCommand, CountsBeyondTheirRangeAreRefusedBeforeTheCast) {
  const std::string out = path("out");
  expect_one_line_error(run({"field", "--bench", "--sizes", "1000,9.91e203"}), 2,
                        "--sizes entries must be at most 100000000");
  expect_one_line_error(run({"field", "mesh.obj", "--out", out, "--paths", "5.5e98"}), 2,
                        "--paths must be at most 1000000");
  expect_one_line_error(run({"field", "mesh.obj", "--out", out, "--paths", "1000001"}), 2,
                        "--paths must be at most 1000000");
  // The largest count is still read: the command goes on to the (missing) mesh.
  expect_one_line_error(run({"field", path("missing.obj"), "--out", out, "--paths", "1000000"}), 2,
                        path("missing.obj"));
  EXPECT_FALSE(fs::exists(out));
}

// fuzz_devfab_args' check of accepted arguments (tests/fuzz/corpus/devfab_args/infinite_page.txt):
// a page of 400 digits read as an infinite width and was accepted; devfab run then computed
// the whole pipeline before the blueprint refused "the page size" without naming --page.
TEST_F(DevfabCommand, PageTooLargeToReadIsRefusedAsAnArgument) {
  const std::string out = path("out");
  expect_one_line_error(run({"run", "--out", out, "--page", std::string(400, '9') + "x100mm"}), 2,
                        "--page: \"" + std::string(400, '9') + "x100mm\" is not a page size");
  expect_one_line_error(run({"compare", "--out", out, "--page", "1x" + std::string(310, '1') + "mm"}), 2,
                        "is not a page size");
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(DevfabCommand, OutputFolderThatCannotBeMadeIsAnInputError) {
  const std::string mesh = disk();
  std::ofstream(path("blocker")) << "a file, not a folder\n";
  expect_one_line_error(run({"field", mesh, "--out", path("blocker/out"), "--paths", "4"}), 2,
                        "cannot create the output folder");
}

TEST_F(DevfabCommand, GenerateWritesTheProceduralShape) {
  const std::string file = disk();
  const fabcore::MeshData mesh = fabcore::read_mesh(file);
  // A centre and 20 rings of 6 k vertices; 6 k^2 triangles inside ring k.
  EXPECT_EQ(mesh.num_vertices(), 1261u);
  EXPECT_EQ(mesh.num_faces(), 2400u);
  double radius = 0.0;
  for (const auto& p : mesh.positions) {
    EXPECT_EQ(p.z(), 0.0);
    radius = std::max(radius, p.head<2>().norm());
  }
  EXPECT_NEAR(radius, 1.0, 1e-12);

  const std::string bad = path("sphere.obj");
  expect_one_line_error(run({"generate", "sphere", bad}), 2, "unknown shape 'sphere'");
  EXPECT_FALSE(fs::exists(bad));
  expect_one_line_error(run({"generate", "disk"}), 2, "devfab generate needs SHAPE and FILE");
}

TEST_F(DevfabCommand, FieldWritesTheFourOutputsAndRepeatsThemByteForByte) {
  const std::string mesh = disk();
  const std::string out = path("field");
  const Result first = run({"field", mesh, "--out", out, "--paths", "40"});
  ASSERT_EQ(first.status, 0) << first.err;
  EXPECT_TRUE(first.err.empty()) << first.err;
  for (const char* name : output_files) ASSERT_TRUE(fs::is_regular_file(fs::path(out) / name)) << name;

  // The report: the disk is prepared without remeshing, and its boundary-aligned field has
  // index sum 4 quarters (Euler characteristic 1, Poincare-Hopf).
  const std::vector<std::string> report = lines_of(first.out);
  ASSERT_EQ(report.size(), 4u) << first.out;
  EXPECT_EQ(report[0], mesh + ": input 1261 vertices, 2400 faces; 1 component; 0 poor triangles");
  EXPECT_EQ(report[1].rfind("prepared 1261 vertices, 2400 faces, Euler characteristic 1; curvature radius ", 0), 0u)
      << report[1];
  EXPECT_NE(report[2].find("index sum 4 quarters"), std::string::npos) << report[2];
  EXPECT_EQ(report[3], "wrote " + out + "/{cross_field.csv,singularities.csv,paths.obj,field.svg}");
  std::size_t kept = 0;
  ASSERT_EQ(std::sscanf(report[2].c_str(),
                        "%*u singularities (%*u before; %*u close pairs released, %*u merged), index sum %*d quarters; "
                        "%zu paths kept of 40",
                        &kept),
            1)
      << report[2];

  // cross_field.csv: one unit direction in the plane of the disk per face; a flat surface
  // has no anisotropy.
  const std::vector<std::string> field = lines_of(read(fs::path(out) / "cross_field.csv"));
  ASSERT_EQ(field.size(), 2401u);
  EXPECT_EQ(field[0], "face,cx,cy,cz,dx,dy,dz,anisotropy");
  for (std::size_t f = 1; f < field.size(); ++f) {
    const std::vector<double> v = cells_of(field[f], ',');
    ASSERT_EQ(v.size(), 8u) << field[f];
    EXPECT_EQ(v[0], static_cast<double>(f - 1));
    EXPECT_LE(std::hypot(v[1], v[2]), 1.0);
    EXPECT_NEAR(std::sqrt(v[4] * v[4] + v[5] * v[5] + v[6] * v[6]), 1.0, 1e-8) << field[f];
    EXPECT_NEAR(v[6], 0.0, 1e-8) << field[f];
    EXPECT_EQ(v[7], 0.0) << field[f];
  }

  // singularities.csv: interior vertices whose indices sum to 4 quarters.
  const std::vector<std::string> singularities = lines_of(read(fs::path(out) / "singularities.csv"));
  ASSERT_GE(singularities.size(), 2u);
  EXPECT_EQ(singularities[0], "vertex,x,y,z,index");
  int index_sum = 0;
  for (std::size_t i = 1; i < singularities.size(); ++i) {
    const std::vector<double> v = cells_of(singularities[i], ',');
    ASSERT_EQ(v.size(), 5u);
    EXPECT_LT(std::hypot(v[1], v[2]), 1.0 - 1e-6) << "a singularity on the boundary";
    index_sum += static_cast<int>(v[4]);
  }
  EXPECT_EQ(index_sum, 4);
  EXPECT_EQ(report[2].rfind(std::to_string(singularities.size() - 1) + " singularities", 0), 0u) << report[2];

  // paths.obj: one polyline per kept path, all points on the disk.
  const std::vector<std::string> obj = lines_of(read(fs::path(out) / "paths.obj"));
  std::size_t polylines = 0;
  for (const std::string& line : obj) {
    if (line.rfind("l ", 0) == 0) ++polylines;
    if (line.rfind("v ", 0) != 0) continue;
    const std::vector<double> v = cells_of(line.substr(2), ' ');
    ASSERT_EQ(v.size(), 3u);
    EXPECT_NEAR(v[2], 0.0, 1e-9);
    EXPECT_LE(std::hypot(v[0], v[1]), 1.0 + 1e-9);
  }
  EXPECT_GT(kept, 0u);
  EXPECT_EQ(polylines, kept);

  const std::string picture = read(fs::path(out) / "field.svg");
  EXPECT_EQ(picture.rfind("<svg", 0), 0u);
  EXPECT_NE(picture.find("2400 faces, " + std::to_string(singularities.size() - 1) + " singularities"),
            std::string::npos);

  // The command writes what the library computes with the same defaults.
  const devfab::TriangleSurface surface = devfab::prepare_surface(fabcore::read_mesh(mesh), mesh);
  const devfab::Curvature curvature = devfab::compute_curvature(surface);
  const devfab::CrossField cross_field = devfab::compute_cross_field(surface, curvature);
  EXPECT_EQ(read(fs::path(out) / "cross_field.csv"), devfab::cross_field_csv(surface, curvature, cross_field));
  EXPECT_EQ(read(fs::path(out) / "singularities.csv"), devfab::singularities_csv(surface, cross_field));

  // A second run into the same folder replaces every file with the same bytes.
  std::vector<std::string> before;
  for (const char* name : output_files) before.push_back(read(fs::path(out) / name));
  const Result second = run({"field", mesh, "--out", out, "--paths", "40"});
  ASSERT_EQ(second.status, 0) << second.err;
  EXPECT_EQ(second.out, first.out);
  for (std::size_t i = 0; i < before.size(); ++i)
    EXPECT_EQ(read(fs::path(out) / output_files[i]), before[i]) << output_files[i];
}

TEST_F(DevfabCommand, QuietWritesTheOutputsWithoutAReport) {
  const std::string mesh = disk();
  const std::string out = path("quiet");
  const Result result = run({"field", mesh, "--out", out, "--paths", "8", "--quiet"});
  EXPECT_EQ(result.status, 0) << result.err;
  EXPECT_TRUE(result.out.empty()) << result.out;
  EXPECT_TRUE(result.err.empty()) << result.err;
  for (const char* name : output_files) EXPECT_TRUE(fs::is_regular_file(fs::path(out) / name)) << name;
}

TEST_F(DevfabCommand, BenchTimesEveryStageOfEachSize) {
  const Result result = run({"field", "--bench", "--sizes", "1000,2000", "--paths", "12"});
  ASSERT_EQ(result.status, 0) << result.err;
  const std::vector<std::string> table = lines_of(result.out);
  ASSERT_EQ(table.size(), 3u) << result.out;
  EXPECT_EQ(table[0], "     faces  prepare_s curvature_s    field_s    graph_s    trace_s   smooth_s    paths  f+g+t+s_s");
  const std::size_t sizes[] = {1000, 2000};
  for (std::size_t row = 0; row < 2; ++row) {
    const std::vector<double> v = cells_of(table[row + 1], ' ');
    ASSERT_EQ(v.size(), 9u) << table[row + 1];
    EXPECT_EQ(v[0], static_cast<double>(devfab::make_torus_with_faces(sizes[row]).num_faces()));
    for (std::size_t stage = 1; stage <= 6; ++stage) EXPECT_GE(v[stage], 0.0);
    // A closed torus has loops from every source it tries.
    EXPECT_GT(v[7], 0.0);
    EXPECT_LE(v[7], 12.0);
    // The last column is the sum of field, graph, tracing and smoothing, each printed
    // rounded to a millisecond.
    EXPECT_NEAR(v[8], v[3] + v[4] + v[5] + v[6], 0.0026) << table[row + 1];
  }
}

}  // namespace
