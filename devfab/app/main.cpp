// The devfab command: `devfab field` computes the cross-field and traces candidate paths
// of a mesh (thesis 4.2.1, 4.2.4) and writes them with a picture; `devfab generate` writes
// the procedural example surfaces. Exit status 2 for bad input, 3 for numerical failure.
#include "devfab/field.h"
#include "devfab/output.h"
#include "devfab/paths.h"
#include "devfab/prepare.h"
#include "devfab/procedural.h"
#include "devfab/version.h"

#include "fabcore/error.h"
#include "fabcore/mesh_io.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace {

const char* const usage =
    "usage:\n"
    "  devfab field MESH --out DIR [options]   cross-field, singularities and traced paths of MESH\n"
    "      (.obj, .off or .ply) written to DIR/cross_field.csv, singularities.csv, paths.obj, field.svg\n"
    "      --paths N           candidate paths to trace (default 200; paths.obj keeps those that do\n"
    "                          not cross an earlier one tangentially)\n"
    "      --alignment W       weight of the curvature alignment (default 1)\n"
    "      --smoothing-length F  distance over which the field trades curvature alignment for\n"
    "                          smoothness, as a fraction of the bounding-box diagonal (0.05)\n"
    "      --target-edge F     remeshing edge length as a fraction of the bounding-box diagonal (0.01)\n"
    "      --remesh / --no-remesh   force or forbid isotropic remeshing (default: when triangles are poor)\n"
    "      --quiet             no report on standard output\n"
    "  devfab field --bench [--sizes N,N,...] [--paths N]\n"
    "      seconds of each stage on generated tori (default 10000,50000,200000 faces, 1000 paths),\n"
    "      and the sum of the field, graph, tracing and smoothing stages\n"
    "  devfab generate SHAPE FILE   write a procedural surface: cylinder, cone, torus, disk, ellipsoid\n"
    "  devfab --help | --version\n"
    "exit status: 0 success, 2 bad input or arguments, 3 numerical failure\n";

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

[[noreturn]] void bad_argument(const std::string& message) {
  throw fabcore::InputError(message + " (see devfab --help)");
}

double parse_number(const std::string& option, const std::string& text) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || !std::isfinite(value))
    bad_argument(option + " expects a number, got '" + text + "'");
  return value;
}

struct FieldArguments {
  std::string mesh;
  std::string out;
  std::size_t paths = 200;
  bool bench = false;
  bool quiet = false;
  std::vector<std::size_t> sizes{10000, 50000, 200000};
  devfab::PrepareOptions prepare;
  devfab::FieldOptions field;
};

FieldArguments parse_field(int argc, char** argv) {
  FieldArguments arguments;
  bool paths_given = false;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) bad_argument(a + " needs a value");
      return argv[++i];
    };
    if (a == "--out") arguments.out = value();
    else if (a == "--paths") {
      const double n = parse_number(a, value());
      if (n < 0) bad_argument("--paths must be >= 0");
      arguments.paths = static_cast<std::size_t>(n);
      paths_given = true;
    } else if (a == "--alignment") {
      arguments.field.alignment_weight = parse_number(a, value());
      if (arguments.field.alignment_weight < 0) bad_argument("--alignment must be >= 0");
    } else if (a == "--smoothing-length") {
      arguments.field.smoothing_length = parse_number(a, value());
      if (!(arguments.field.smoothing_length > 0)) bad_argument("--smoothing-length must be > 0");
    } else if (a == "--target-edge") {
      arguments.prepare.target_edge_fraction = parse_number(a, value());
      if (!(arguments.prepare.target_edge_fraction > 0)) bad_argument("--target-edge must be > 0");
    } else if (a == "--remesh") arguments.prepare.force_remesh = true;
    else if (a == "--no-remesh") arguments.prepare.allow_remesh = false;
    else if (a == "--quiet") arguments.quiet = true;
    else if (a == "--bench") arguments.bench = true;
    else if (a == "--sizes") {
      arguments.sizes.clear();
      std::string list = value();
      std::size_t start = 0;
      while (start <= list.size()) {
        const std::size_t comma = std::min(list.find(',', start), list.size());
        const double n = parse_number("--sizes", list.substr(start, comma - start));
        if (n < 100) bad_argument("--sizes entries must be >= 100");
        arguments.sizes.push_back(static_cast<std::size_t>(n));
        start = comma + 1;
      }
    } else if (!a.empty() && a[0] == '-') bad_argument("unknown option " + a);
    else if (arguments.mesh.empty()) arguments.mesh = a;
    else bad_argument("more than one mesh given: " + a);
  }
  if (arguments.bench) {
    if (!paths_given) arguments.paths = 1000;
    return arguments;
  }
  if (arguments.mesh.empty()) bad_argument("devfab field needs a MESH");
  if (arguments.out.empty()) bad_argument("devfab field needs --out DIR");
  return arguments;
}

int run_field(const FieldArguments& arguments) {
  const fabcore::MeshData data = fabcore::read_mesh(arguments.mesh);
  devfab::PrepareReport report;
  const devfab::TriangleSurface surface = devfab::prepare_surface(data, arguments.mesh, arguments.prepare, &report);
  const devfab::Curvature curvature = devfab::compute_curvature(surface);
  const devfab::CrossField field = devfab::compute_cross_field(surface, curvature, arguments.field);
  const devfab::FieldGraph graph(surface, field);
  const double limit = 4.0 * surface.bounding_box_diagonal();
  const std::vector<devfab::TracedPath> kept = devfab::select_compatible_paths(devfab::trace_candidates(graph, arguments.paths, limit));
  const devfab::SurfaceProjector projector(surface);
  const std::vector<devfab::Polyline> polylines = devfab::smooth_paths(surface, projector, kept);

  // Everything is built before the first file is written.
  const std::string field_text = devfab::cross_field_csv(surface, curvature, field);
  const std::string singularity_text = devfab::singularities_csv(surface, field);
  const std::string paths_text = devfab::polylines_obj(polylines);
  const std::string picture = devfab::field_svg(surface, field, polylines);
  std::error_code error;
  std::filesystem::create_directories(arguments.out, error);
  if (error) throw fabcore::InputError(arguments.out + ": cannot create the output folder (" + error.message() + ")");
  const std::filesystem::path out(arguments.out);
  fabcore::write_file_atomic((out / "cross_field.csv").string(), field_text);
  fabcore::write_file_atomic((out / "singularities.csv").string(), singularity_text);
  fabcore::write_file_atomic((out / "paths.obj").string(), paths_text);
  fabcore::write_file_atomic((out / "field.svg").string(), picture);
  if (!arguments.quiet) {
    std::printf("%s: %s\n", arguments.mesh.c_str(), report.summary().c_str());
    std::printf("prepared %zu vertices, %zu faces, Euler characteristic %ld; curvature radius %.4g",
                surface.num_vertices(), surface.num_faces(), surface.euler_characteristic(), curvature.radius);
    if (curvature.unfitted_vertices > 0)
      std::printf(" (%zu vertices in tiny components left flat)", curvature.unfitted_vertices);
    std::printf("\n");
    std::printf("%zu singularities, index sum %d quarters; %zu paths kept of %zu requested\n",
                field.singularities.size(), field.index_sum(), kept.size(), arguments.paths);
    std::printf("wrote %s/{cross_field.csv,singularities.csv,paths.obj,field.svg}\n", arguments.out.c_str());
  }
  return 0;
}

int run_bench(const FieldArguments& arguments) {
  std::printf("%10s %10s %10s %10s %10s %10s %10s %8s %10s\n", "faces", "prepare_s", "curvature_s", "field_s",
              "graph_s", "trace_s", "smooth_s", "paths", "f+g+t+s_s");
  for (std::size_t size : arguments.sizes) {
    const fabcore::MeshData data = devfab::make_torus_with_faces(size);
    auto start = Clock::now();
    devfab::PrepareOptions options = arguments.prepare;
    options.allow_remesh = false;
    const devfab::TriangleSurface surface = devfab::prepare_surface(data, "torus", options);
    const double prepare_time = seconds_since(start);
    start = Clock::now();
    const devfab::Curvature curvature = devfab::compute_curvature(surface);
    const double curvature_time = seconds_since(start);
    start = Clock::now();
    const devfab::CrossField field = devfab::compute_cross_field(surface, curvature, arguments.field);
    const double field_time = seconds_since(start);
    start = Clock::now();
    const devfab::FieldGraph graph(surface, field);
    const double graph_time = seconds_since(start);
    start = Clock::now();
    const auto paths = devfab::trace_candidates(graph, arguments.paths, 4.0 * surface.bounding_box_diagonal());
    const double trace_time = seconds_since(start);
    start = Clock::now();
    const devfab::SurfaceProjector projector(surface);
    const std::vector<devfab::Polyline> polylines = devfab::smooth_paths(surface, projector, paths);
    const double smooth_time = seconds_since(start);
    std::printf("%10zu %10.3f %10.3f %10.3f %10.3f %10.3f %10.3f %8zu %10.3f\n", surface.num_faces(), prepare_time,
                curvature_time, field_time, graph_time, trace_time, smooth_time, paths.size(),
                field_time + graph_time + trace_time + smooth_time);
    std::fflush(stdout);
  }
  return 0;
}

int run_generate(int argc, char** argv) {
  if (argc != 4) bad_argument("devfab generate needs SHAPE and FILE");
  const std::string shape = argv[2];
  fabcore::MeshData mesh;
  if (shape == "cylinder") mesh = devfab::make_cylinder(1.0, 3.0, 48, 28);
  else if (shape == "cone") mesh = devfab::make_cone(1.5, 0.5, 3.0, 48, 30);
  else if (shape == "torus") mesh = devfab::make_torus(3.0, 1.0, 96, 32);
  else if (shape == "disk") mesh = devfab::make_disk(1.0, 20);
  else if (shape == "ellipsoid") mesh = devfab::make_ellipsoid(1.5, 1.0, 0.7, 4);
  else bad_argument("unknown shape '" + shape + "' (cylinder, cone, torus, disk, ellipsoid)");
  fabcore::write_mesh(argv[3], mesh);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc < 2) {
      std::fputs(usage, stderr);
      return 2;
    }
    const std::string command = argv[1];
    if (command == "--help" || command == "-h" || command == "help") {
      std::fputs(usage, stdout);
      return 0;
    }
    if (command == "--version") {
      std::printf("devfab %s\n", devfab::version().c_str());
      return 0;
    }
    if (command == "field") {
      const FieldArguments arguments = parse_field(argc, argv);
      return arguments.bench ? run_bench(arguments) : run_field(arguments);
    }
    if (command == "generate") return run_generate(argc, argv);
    bad_argument("unknown command '" + command + "'");
  } catch (const fabcore::Error& error) {
    std::fprintf(stderr, "devfab: %s\n", error.what());
    return fabcore::exit_status(error);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "devfab: unexpected failure: %s\n", error.what());
    return 3;
  }
}
