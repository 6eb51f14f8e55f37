// `devfab run` driven as a user drives it, its result checked from the files alone (as an
// independent checker would read them): every strip a disk whose vertices all lie on its
// boundary (developable by construction), its flattening isometric to 1e-9 and positively
// oriented with a simple outline, the seams watertight, the strips within emax of the input
// both ways (brute-force distances), the blueprint one outline per strip; and the refusals:
// bad options (status 2), a bound that cannot be met (status 3), neither leaving a partial
// or mixed result behind.
#include "command_test_support.h"
#include "devfab_test_support.h"

#include "fabcore/mesh_io.h"

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <set>

namespace {

using namespace devfab_test;

struct ObjPatch {
  std::string name;
  std::vector<std::array<int, 3>> faces, uv_faces;  // 0-based
};

struct ObjStrips {
  std::vector<Eigen::Vector3d> v;
  std::vector<Eigen::Vector2d> vt;
  std::vector<ObjPatch> patches;
};

ObjStrips read_strips(const fs::path& file) {
  ObjStrips obj;
  std::istringstream in(read(file));
  for (std::string line; std::getline(in, line);) {
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "v") {
      Eigen::Vector3d p;
      words >> p.x() >> p.y() >> p.z();
      obj.v.push_back(p);
    } else if (key == "vt") {
      Eigen::Vector2d q;
      words >> q.x() >> q.y();
      obj.vt.push_back(q);
    } else if (key == "o") {
      obj.patches.push_back({});
      words >> obj.patches.back().name;
    } else if (key == "f") {
      std::array<int, 3> f{}, t{};
      for (int k = 0; k < 3; ++k) {
        std::string corner;
        words >> corner;
        const std::size_t slash = corner.find('/');
        f[k] = std::stoi(corner.substr(0, slash)) - 1;
        t[k] = slash == std::string::npos ? -1 : std::stoi(corner.substr(slash + 1)) - 1;
      }
      if (obj.patches.empty()) obj.patches.push_back({});
      obj.patches.back().faces.push_back(f);
      obj.patches.back().uv_faces.push_back(t);
    }
  }
  return obj;
}

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// Whether two segments cross or touch away from a shared end.
bool segments_meet(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c, const Eigen::Vector2d& d) {
  const double scale = 1e-12 * std::max((b - a).squaredNorm(), (d - c).squaredNorm());
  const double o1 = cross2(b - a, c - a), o2 = cross2(b - a, d - a), o3 = cross2(d - c, a - c), o4 = cross2(d - c, b - c);
  return o1 * o2 < -scale && o3 * o4 < -scale;
}

// The checks of one result against its input mesh; fills `failures`.
void check_result(const std::string& mesh_file, const fs::path& out, double emax, std::vector<std::string>& failures) {
  const fabcore::MeshData input = fabcore::read_mesh(mesh_file);
  Eigen::Vector3d low = input.positions.front(), high = low;
  for (const auto& p : input.positions) {
    low = low.cwiseMin(p);
    high = high.cwiseMax(p);
  }
  const double diagonal = (high - low).norm();
  const ObjStrips obj = read_strips(out / "patches.obj");
  const std::string json = read(out / "report.json");
  if (json_number(json, "patches") != static_cast<double>(obj.patches.size())) failures.push_back("report's patch count");
  std::map<std::pair<long, long>, int> seams;  // directed boundary edges by rounded end positions
  auto key = [&](const Eigen::Vector3d& p) {
    return std::array<long, 3>{std::lround(p.x() / (1e-9 * diagonal)), std::lround(p.y() / (1e-9 * diagonal)),
                               std::lround(p.z() / (1e-9 * diagonal))};
  };
  std::map<std::array<long, 3>, long> point_id;
  auto id = [&](int v) { return point_id.emplace(key(obj.v[v]), static_cast<long>(point_id.size())).first->second; };
  double isometric = 0.0;
  for (const ObjPatch& patch : obj.patches) {
    std::map<std::pair<int, int>, int> uses;
    std::set<int> vertices;
    for (std::size_t f = 0; f < patch.faces.size(); ++f) {
      const auto& a = patch.faces[f];
      const auto& t = patch.uv_faces[f];
      for (int k = 0; k < 3; ++k) {
        vertices.insert(a[k]);
        ++uses[{std::min(a[k], a[(k + 1) % 3]), std::max(a[k], a[(k + 1) % 3])}];
        if (t[k] < 0) {
          failures.push_back(patch.name + ": a face without flattened coordinates");
          return;
        }
        const double l3 = (obj.v[a[(k + 1) % 3]] - obj.v[a[k]]).norm();
        const double l2 = (obj.vt[t[(k + 1) % 3]] - obj.vt[t[k]]).norm();
        isometric = std::max(isometric, std::abs(l3 - l2) / l3);
      }
      if (!(cross2(obj.vt[t[1]] - obj.vt[t[0]], obj.vt[t[2]] - obj.vt[t[0]]) > 0.0))
        failures.push_back(patch.name + ": a flattened triangle is not positively oriented");
    }
    std::set<int> on_boundary;
    std::map<int, int> next;  // boundary, in face order
    for (std::size_t f = 0; f < patch.faces.size(); ++f)
      for (int k = 0; k < 3; ++k) {
        const int a = patch.faces[f][k], b = patch.faces[f][(k + 1) % 3];
        if (uses[{std::min(a, b), std::max(a, b)}] != 1) continue;
        on_boundary.insert(a);
        on_boundary.insert(b);
        next[a] = b;
        ++seams[{id(a), id(b)}];
      }
    if (on_boundary.size() != vertices.size()) failures.push_back(patch.name + ": a vertex inside the strip");
    const long euler = static_cast<long>(vertices.size()) - static_cast<long>(uses.size()) + static_cast<long>(patch.faces.size());
    if (euler != 1) failures.push_back(patch.name + ": not a disk");
    // The outline in the plane: simple (no two edges meet but at a shared end).
    std::map<int, int> uv_of;
    for (std::size_t f = 0; f < patch.faces.size(); ++f)
      for (int k = 0; k < 3; ++k) uv_of[patch.faces[f][k]] = patch.uv_faces[f][k];
    std::vector<Eigen::Vector2d> outline;
    int v = next.begin()->first;
    for (std::size_t guard = 0; guard <= next.size(); ++guard) {
      outline.push_back(obj.vt[uv_of[v]]);
      v = next[v];
      if (v == next.begin()->first) break;
    }
    if (outline.size() != next.size()) failures.push_back(patch.name + ": the boundary is not one loop");
    const std::size_t n = outline.size();
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 2; j < n; ++j) {
        if (i == 0 && j == n - 1) continue;
        if (segments_meet(outline[i], outline[(i + 1) % n], outline[j], outline[(j + 1) % n])) {
          failures.push_back(patch.name + ": the flattened outline crosses itself");
          i = n;
          break;
        }
      }
  }
  if (isometric > 1e-9) failures.push_back("isometric error " + std::to_string(isometric));
  // Watertight: every boundary edge of a strip is another strip's boundary edge, reversed,
  // unless it lies on the input's own boundary (an edge that carries two seams, as many
  // times each way).
  const devfab::TriangleSurface surface = [&] {
    devfab::PrepareOptions prepare;
    prepare.allow_remesh = false;
    return devfab::prepare_surface(input, mesh_file, prepare);
  }();
  for (const auto& [edge, count] : seams) {
    const auto twin = seams.find({edge.second, edge.first});
    if (twin != seams.end() && twin->second == count) continue;
    bool on_input_boundary = false;
    for (const auto& [p, q] : point_id)
      if (q == edge.first) {
        const Eigen::Vector3d at(static_cast<double>(p[0]), static_cast<double>(p[1]), static_cast<double>(p[2]));
        const Eigen::Vector3d position = at * 1e-9 * diagonal;
        for (devfab::Index e = 0; e < surface.num_edges(); ++e)
          if (surface.is_boundary_edge(e)) {
            const Eigen::Vector3d& a = surface.positions[surface.edge_vertices[e][0]];
            const Eigen::Vector3d& b = surface.positions[surface.edge_vertices[e][1]];
            const double t = std::clamp((position - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
            if ((a + t * (b - a) - position).norm() <= emax * diagonal) on_input_boundary = true;
          }
        break;
      }
    if (!on_input_boundary) {
      failures.push_back("an open seam");
      break;
    }
  }
  // Within emax both ways: strip samples (corners, edge midpoints, centroids) to the input,
  // input vertices and centroids to the strips, brute force.
  devfab::TriangleSurface strips;
  strips.positions = obj.v;
  for (const ObjPatch& patch : obj.patches)
    for (const auto& f : patch.faces)
      strips.triangles.push_back({static_cast<devfab::Index>(f[0]), static_cast<devfab::Index>(f[1]), static_cast<devfab::Index>(f[2])});
  double farthest = 0.0;
  for (const auto& t : strips.triangles) {
    const Eigen::Vector3d& a = strips.positions[t[0]];
    const Eigen::Vector3d& b = strips.positions[t[1]];
    const Eigen::Vector3d& c = strips.positions[t[2]];
    for (const Eigen::Vector3d& p : {a, Eigen::Vector3d(0.5 * (a + b)), Eigen::Vector3d(0.5 * (b + c)),
                                     Eigen::Vector3d(0.5 * (c + a)), Eigen::Vector3d((a + b + c) / 3.0)})
      farthest = std::max(farthest, distance_to_surface(surface, p));
  }
  for (devfab::Index f = 0; f < surface.num_faces(); ++f) {
    farthest = std::max(farthest, distance_to_surface(strips, surface.face_centroid(f)));
    farthest = std::max(farthest, distance_to_surface(strips, surface.positions[surface.triangles[f][0]]));
  }
  if (farthest > emax * diagonal) failures.push_back("strips " + std::to_string(farthest / diagonal) + " of the diagonal from the input");
  const double reported = json_number(json, "hausdorff_max");
  // The report's Hausdorff distance bounds the sampled one (CGAL's is within 2 % of emax).
  if (!(reported + 0.02 * emax >= farthest / diagonal)) failures.push_back("report's hausdorff_max below the sampled distance");
  // The blueprint: one outline per strip.
  const std::string svg = read(out / "blueprint.svg");
  std::size_t outlines = 0;
  for (std::size_t at = svg.find("class=\"outline\""); at != std::string::npos; at = svg.find("class=\"outline\"", at + 1)) ++outlines;
  if (outlines != obj.patches.size()) failures.push_back("blueprint outlines " + std::to_string(outlines));
  // Every seam label on both sides of its cut: a label printed once has nothing to be glued to.
  std::map<std::string, int> labels;
  for (std::size_t at = svg.find("class=\"seam\""); at != std::string::npos; at = svg.find("class=\"seam\"", at + 1)) {
    const std::size_t open = svg.find('>', at), close = svg.find("</text>", at);
    if (open != std::string::npos && close != std::string::npos && open < close) ++labels[svg.substr(open + 1, close - open - 1)];
  }
  for (const auto& [label, count] : labels)
    if (count < 2) failures.push_back("seam label " + label + " on one side only");
  for (std::size_t k = 0; k < obj.patches.size(); ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "patch_%03zu.svg", k);
    if (!fs::exists(out / "patches" / name)) failures.push_back(std::string("missing patches/") + name);
  }
}

class DevfabRunCommand : public CommandTest {
protected:
  // devfab run MESH --emax E --out OUT --quiet and `more`, which must end with status 0, its
  // result checked from its files alone; `label` names the case in failures.
  void expect_checked_run(const std::string& mesh, const std::string& out, double emax, const std::string& label,
                          const std::vector<std::string>& more = {}) {
    char bound[32];
    std::snprintf(bound, sizeof bound, "%g", emax);
    std::vector<std::string> arguments{"run", mesh, "--emax", bound, "--out", out, "--quiet"};
    arguments.insert(arguments.end(), more.begin(), more.end());
    const Result result = run(arguments);
    ASSERT_EQ(result.status, 0) << label << ": " << result.err;
    std::vector<std::string> failures;
    check_result(mesh, out, emax, failures);
    for (const auto& failure : failures) ADD_FAILURE() << label << ": " << failure;
    EXPECT_FALSE(fs::exists(out + ".tmp")) << label;
  }
};

TEST_F(DevfabRunCommand, ProceduralSurfacesGiveCheckedStripsWithinEmax) {
  for (const char* shape : {"cylinder", "cone", "saddle", "helicoid", "capsule", "torus"})
    expect_checked_run(generated(shape), path(std::string("out_") + shape), 0.02, shape);
}

// --reshape (thesis 4.2.5): the strips of the reshaped layout keep every guarantee, and the
// report says the layout was reshaped.
TEST_F(DevfabRunCommand, ReshapedLayoutGivesCheckedStrips) {
  const std::string out = path("reshaped");
  expect_checked_run(generated("ellipsoid"), out, 0.02, "ellipsoid, reshaped", {"--reshape"});
  const std::string json = read(out + "/report.json");
  EXPECT_NE(json.find("\"reshaped\": true"), std::string::npos) << json;
  EXPECT_GT(json_number(json, "reshape_displacement"), 0.0);
  EXPECT_LE(json_number(json, "reshape_displacement"), json_number(json, "layout_emax"));
}

// CGAL's data meshes (Debian's libcgal-demo, fetched by cmake/fetch-cgal-data.sh, which the
// test command runs): a surface with a border, a scan-like closed blob, a genus-3 polyhedron
// of 23 faces, each checked from its files alone; and a self-intersecting cow, refused with
// one line naming two crossing faces and nothing written.
TEST_F(DevfabRunCommand, CgalDataMeshesGiveCheckedStripsOrAReason) {
  const char* source = std::getenv("FAB_SOURCE_DIR");
  const fs::path meshes = fs::path(source != nullptr ? source : ".") / "build" / "cgal-data" / "meshes";
  if (!fs::exists(meshes / "blobby.off"))
    GTEST_SKIP() << "no CGAL data meshes in " << meshes << "; run cmake/fetch-cgal-data.sh build/cgal-data";
  for (const char* name : {"mesh_with_border", "blobby", "3torus"})
    expect_checked_run((meshes / (std::string(name) + ".off")).string(), path(std::string("cgal_") + name), 0.02, name);
  const Result cow = run({"run", (meshes / "cow.off").string(), "--out", path("cow")});
  expect_one_line_error(cow, 2, "cross");
  EXPECT_FALSE(fs::exists(path("cow")));
  EXPECT_FALSE(fs::exists(path("cow") + ".tmp"));
}

// Strips that one round of refinement cannot bring within emax: the layout is resumed from
// its paths with the patches over the bound held tighter (not laid out again from the start),
// and the result keeps every guarantee. A torus of 5 000 faces at emax 0.01 takes one resume.
TEST_F(DevfabRunCommand, StripsOverTheBoundResumeTheLayoutWithThosePatchesHeldTighter) {
  const std::string mesh = path("torus_5000.obj");
  ASSERT_EQ(run({"generate", "torus", mesh, "--faces", "5000"}).status, 0);
  const std::string out = path("resumed");
  expect_checked_run(mesh, out, 0.01, "torus of 5 000 faces", {"--refinements", "1"});
  const std::string json = read(out + "/report.json");
  EXPECT_GE(json_number(json, "resumed"), 1.0) << json;
  EXPECT_LT(json_number(json, "tight_emax"), json_number(json, "layout_emax"));
  EXPECT_GT(json_number(json, "tight_emax"), 0.0);
}

TEST_F(DevfabRunCommand, WritesEveryOutputAndTheReportsFields) {
  const std::string mesh = generated("cylinder");
  const std::string out = path("out");
  const Result result = run({"run", mesh, "--out", out, "--tabs", "--page", "A3"});
  ASSERT_EQ(result.status, 0) << result.err;
  for (const char* file : {"patches.obj", "layout.obj", "preview.svg", "blueprint.svg", "report.json", "patches/patch_000.svg"})
    EXPECT_TRUE(fs::exists(fs::path(out) / file)) << file;
  const std::string json = read(fs::path(out) / "report.json");
  EXPECT_EQ(json_number(json, "emax"), 0.02);  // the default
  // A cut cylinder is one developable strip, its flattening a rectangle of 2 pi x 3.
  EXPECT_EQ(json_number(json, "patches"), 1.0);
  for (const char* key : {"\"developable\": true", "\"bijective\": true", "\"watertight\": true", "\"arcs_per_patch\": [",
                          "\"stages\": {"})
    EXPECT_NE(json.find(key), std::string::npos) << key;
  EXPECT_LE(json_number(json, "isometric_error"), 1e-9);
  EXPECT_LE(json_number(json, "hausdorff_max"), 0.02);
  EXPECT_GE(json_number(json, "hausdorff_mean"), 0.0);
  EXPECT_LE(json_number(json, "hausdorff_mean"), json_number(json, "hausdorff_max"));
  EXPECT_GT(json_number(json, "seconds"), 0.0);
  EXPECT_GE(json_number(json, "evaluations"), 1.0);
  const ObjStrips obj = read_strips(fs::path(out) / "patches.obj");
  double area = 0.0;
  for (const auto& patch : obj.patches)
    for (const auto& t : patch.uv_faces) area += 0.5 * cross2(obj.vt[t[1]] - obj.vt[t[0]], obj.vt[t[2]] - obj.vt[t[0]]);
  // The flattening has the strip's area, which lies below 2 pi r h because its boundary cuts
  // each circle in N chords: by 1 - sin(pi/N)/(pi/N), about pi^2/(6 N^2), under 1 % for
  // N >= 13 (a ruling every 3 of the 48 edges gives N = 16).
  EXPECT_NEAR(area, 2.0 * 3.14159265358979 * 1.0 * 3.0, 0.01 * 6.0 * 3.14159265358979);
  const std::string svg = read(fs::path(out) / "blueprint.svg");
  for (const char* layer : {"inkscape:label=\"cut\"", "inkscape:label=\"score\"", "inkscape:label=\"labels\""})
    EXPECT_NE(svg.find(layer), std::string::npos) << layer;
  EXPECT_NE(svg.find("class=\"tab\""), std::string::npos);  // the cut cylinder's seam with itself
  if (std::system("command -v rsvg-convert >/dev/null 2>&1") == 0) {
    const std::string png = path("blueprint.png");
    EXPECT_EQ(std::system(("rsvg-convert -o '" + png + "' '" + out + "/blueprint.svg'").c_str()), 0);
    EXPECT_TRUE(fs::exists(png));
  }
}

TEST_F(DevfabRunCommand, RefusalsLeaveThePreviousResultOrNone) {
  const std::string mesh = generated("cylinder");
  const std::string out = path("out");
  expect_one_line_error(run({"run", mesh, "--out", out, "--page", "B7"}), 2, "--page");
  expect_one_line_error(run({"run", mesh, "--out", out, "--scale", "-1"}), 2, "--scale");
  expect_one_line_error(run({"run", mesh}), 2, "--out");
  EXPECT_FALSE(fs::exists(out));
  ASSERT_EQ(run({"run", mesh, "--out", out, "--quiet"}).status, 0);
  const std::string before = read(fs::path(out) / "report.json");
  // A piece larger than the page at the scale asked for: refused, the previous result kept whole.
  expect_one_line_error(run({"run", mesh, "--out", out, "--scale", "1000"}), 2, "piece 0");
  EXPECT_EQ(read(fs::path(out) / "report.json"), before);
  EXPECT_FALSE(fs::exists(out + ".tmp"));
  // A layout stopped by the cap: status 3, the previous result kept whole.
  const std::string torus = generated("torus");
  expect_one_line_error(run({"run", torus, "--out", out, "--emax", "0.005", "--max-insertions", "1"}), 3, "cap");
  EXPECT_EQ(read(fs::path(out) / "report.json"), before);
  // The time cap counts from the command's start: a microsecond is spent reading the mesh.
  expect_one_line_error(run({"run", torus, "--out", out, "--max-seconds", "1e-6"}), 3,
                        "reading the mesh; the time cap of 1e-06 s is reached");
  EXPECT_EQ(read(fs::path(out) / "report.json"), before);
}

TEST_F(DevfabRunCommand, SweepWritesErrorAndPatchesAgainstSeconds) {
  const std::string mesh = generated("cylinder");
  const std::string out = path("sweep");
  const Result result = run({"sweep", mesh, "--emax", "0.02,0.05", "--out", out});
  ASSERT_EQ(result.status, 0) << result.err;
  std::istringstream csv(read(fs::path(out) / "sweep.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "emax,patches,hausdorff_max,hausdorff_mean,seam_length,seconds,status");
  const double bounds[] = {0.02, 0.05};
  std::size_t rows = 0;
  for (; std::getline(csv, line); ++rows) {
    ASSERT_LT(rows, 2u) << line;
    std::vector<std::string> cells;
    std::istringstream fields(line);
    for (std::string cell; std::getline(fields, cell, ',');) cells.push_back(cell);
    ASSERT_EQ(cells.size(), 7u) << line;
    EXPECT_EQ(std::stod(cells[0]), bounds[rows]);
    EXPECT_EQ(cells[6], "\"ok\"");
    EXPECT_GE(std::stod(cells[1]), 1.0);
    EXPECT_LE(std::stod(cells[2]), bounds[rows]);  // every delivered result within its emax
    EXPECT_LE(std::stod(cells[3]), std::stod(cells[2]));
    EXPECT_GT(std::stod(cells[5]), 0.0);
  }
  EXPECT_EQ(rows, 2u);
  // Two panels: per row a point of the error, an open circle of its emax, a point of the count.
  const std::string svg = read(fs::path(out) / "sweep.svg");
  std::size_t circles = 0;
  for (std::size_t at = svg.find("<circle"); at != std::string::npos; at = svg.find("<circle", at + 1)) ++circles;
  EXPECT_EQ(circles, 6u);
}

// Extreme cases end with a checked result within emax or a one-line refusal.
TEST_F(DevfabRunCommand, ExtremeCasesEndCheckedOrRefused) {
  // A flat square: one strip, on the plane.
  const std::string square = generated("square");
  ASSERT_EQ(run({"run", square, "--out", path("square"), "--quiet"}).status, 0);
  std::vector<std::string> failures;
  check_result(square, path("square"), 0.02, failures);
  EXPECT_EQ(json_number(read(path("square") + "/report.json"), "patches"), 1.0);
  // A very loose bound on a closed surface of positive curvature everywhere.
  const std::string ellipsoid = generated("ellipsoid");
  ASSERT_EQ(run({"run", ellipsoid, "--emax", "0.5", "--out", path("loose"), "--quiet"}).status, 0);
  check_result(ellipsoid, path("loose"), 0.5, failures);
  // A torus at that bound is one patch glued to itself along both its paths, split along
  // its rulings when unfolded: one of the cuts runs along the patch's own seam, so that a
  // 3D edge carries two seams, each of which must close (they were taken for an open seam,
  // status 3, at every emax from 0.15 to 0.5).
  const std::string torus = generated("torus");
  ASSERT_EQ(run({"run", torus, "--emax", "0.5", "--out", path("loose_torus"), "--quiet"}).status, 0);
  check_result(torus, path("loose_torus"), 0.5, failures);
  EXPECT_GT(json_number(read(path("loose_torus") + "/report.json"), "patches"), 1.0);
  for (const auto& failure : failures) ADD_FAILURE() << failure;
  // A bound tighter than the strips' chords meet without refinement: status 3 naming the
  // patches and their distances, nothing written.
  const std::string cylinder = generated("cylinder");
  const Result tight = run({"run", cylinder, "--emax", "0.001", "--refinements", "0", "--out", path("tight")});
  expect_one_line_error(tight, 3, "patches over the bound");
  EXPECT_FALSE(fs::exists(path("tight")));
  EXPECT_FALSE(fs::exists(path("tight") + ".tmp"));
}

// The baseline beside devfab: VSA with as many regions as devfab has strips. On a surface
// of positive curvature everywhere no region flattens without strain (Gauss), while devfab's
// strips unfold exactly.
TEST_F(DevfabRunCommand, CompareRunsTheShapeApproximationBeside) {
  const std::string mesh = generated("ellipsoid");
  const std::string out = path("compare");
  const Result result = run({"compare", mesh, "--out", out});
  ASSERT_EQ(result.status, 0) << result.err;
  std::istringstream csv(read(fs::path(out) / "compare.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "method,patches,hausdorff_max,hausdorff_mean,strain_max,strain_mean,disks,simple,seconds");
  std::map<std::string, std::vector<double>> rows;
  while (std::getline(csv, line)) {
    std::istringstream fields(line);
    std::string method, cell;
    std::getline(fields, method, ',');
    while (std::getline(fields, cell, ',')) rows[method].push_back(std::stod(cell));
  }
  ASSERT_EQ(rows.size(), 2u);
  ASSERT_EQ(rows["devfab"].size(), 8u);
  ASSERT_EQ(rows["vsa"].size(), 8u);
  EXPECT_EQ(rows["vsa"][0], rows["devfab"][0]);  // as many regions as strips
  EXPECT_LE(rows["devfab"][1], 0.02);
  EXPECT_LE(rows["devfab"][3], 1e-9);  // devfab's strain: none
  EXPECT_GT(rows["vsa"][1], 0.0);
  EXPECT_GT(rows["vsa"][3], 1e-2);  // a curved region stretches when flattened
  EXPECT_EQ(count_lines_starting(read(fs::path(out) / "vsa_regions.obj"), "g region_"), static_cast<std::size_t>(rows["vsa"][0]));
}

// The same mesh gives the same strips and blueprint, byte for byte, on one thread and on two.
// --symmetry z on a torus (its own mirror image in z = 0): the strips are checked as every
// run's, and they are their own mirror image, each vertex's image a vertex within 1e-9 of the
// diagonal, also where the strips over the bound were refined (points that two patches put
// on a shared arc merged whatever the patches' order).
TEST_F(DevfabRunCommand, SymmetricLayoutGivesSymmetricStrips) {
  const std::string out = path("symmetric");
  expect_checked_run(generated("torus"), out, 0.02, "torus, symmetric in z", {"--symmetry", "z"});
  const std::string json = read(out + "/report.json");
  EXPECT_GE(json_number(json, "refinements"), 1.0);
  const ObjStrips strips = read_strips(fs::path(out) / "patches.obj");
  ASSERT_FALSE(strips.v.empty());
  const double diagonal = json_number(json, "diagonal");
  double farthest = 0.0;
  for (const Eigen::Vector3d& p : strips.v) {
    const Eigen::Vector3d image(p.x(), p.y(), -p.z());
    double nearest = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d& q : strips.v) nearest = std::min(nearest, (q - image).norm());
    farthest = std::max(farthest, nearest);
  }
  EXPECT_LE(farthest, 1e-9 * diagonal);
}

TEST_F(DevfabRunCommand, ResultDoesNotDependOnTheThreadCount) {
  const std::string mesh = generated("ellipsoid");
  ASSERT_EQ(run({"run", mesh, "--out", path("one"), "--threads", "1", "--quiet"}).status, 0);
  ASSERT_EQ(run({"run", mesh, "--out", path("two"), "--threads", "2", "--quiet"}).status, 0);
  for (const char* file : {"patches.obj", "layout.obj", "blueprint.svg", "preview.svg"}) {
    const std::string one = read(fs::path(path("one")) / file);
    EXPECT_FALSE(one.empty()) << file;
    EXPECT_EQ(one, read(fs::path(path("two")) / file)) << file;
  }
}

}  // namespace
