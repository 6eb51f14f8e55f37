// The devfab command (see command.h): arguments read by fabcore::CommandLine, the stages
// called in pipeline order, the four outputs written atomically once all are built.
#include "devfab/command.h"

#include "devfab/field.h"
#include "devfab/layout.h"
#include "devfab/output.h"
#include "devfab/paths.h"
#include "devfab/prepare.h"
#include "devfab/procedural.h"
#include "devfab/version.h"

#include "fabcore/command_line.h"
#include "fabcore/error.h"
#include "fabcore/mesh_io.h"
#include "fabcore/stage_timer.h"

#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <omp.h>
#include <ostream>
#include <string>
#include <unistd.h>
#include <vector>

namespace devfab {
namespace {

const char* const help = "see devfab --help";

// printf formatting, so that the report keeps its number formats exactly.
[[gnu::format(printf, 1, 2)]] std::string format(const char* pattern, ...) {
  std::va_list arguments;
  va_start(arguments, pattern);
  std::va_list measure;
  va_copy(measure, arguments);
  const int length = std::vsnprintf(nullptr, 0, pattern, measure);
  va_end(measure);
  std::string text(static_cast<std::size_t>(length > 0 ? length : 0), '\0');
  std::vsnprintf(text.data(), text.size() + 1, pattern, arguments);
  va_end(arguments);
  return text;
}

struct FieldArguments {
  std::string mesh;
  std::string out;
  std::size_t paths = 200;
  bool bench = false;
  bool quiet = false;
  std::vector<std::size_t> sizes{10000, 50000, 200000};
  PrepareOptions prepare;
  FieldOptions field;
};

// The options devfab field and devfab layout share (preparation, field, --quiet): true when
// the current argument was one of them.
bool read_field_option(fabcore::CommandLine& line, PrepareOptions& prepare, FieldOptions& field, bool& quiet) {
  if (line.is("--alignment")) {
    field.alignment_weight = line.number();
    if (field.alignment_weight < 0) line.fail("--alignment must be >= 0");
  } else if (line.is("--smoothing-length")) {
    field.smoothing_length = line.number();
    if (!(field.smoothing_length > 0)) line.fail("--smoothing-length must be > 0");
  } else if (line.is("--target-edge")) {
    prepare.target_edge_fraction = line.number();
    if (!(prepare.target_edge_fraction > 0)) line.fail("--target-edge must be > 0");
  } else if (line.is("--remesh")) {
    prepare.force_remesh = true;
  } else if (line.is("--no-remesh")) {
    prepare.allow_remesh = false;
  } else if (line.is("--quiet")) {
    quiet = true;
  } else {
    return false;
  }
  return true;
}

FieldArguments parse_field(const std::vector<std::string>& arguments) {
  FieldArguments parsed;
  bool paths_given = false;
  fabcore::CommandLine line(arguments, help, 1);
  while (line.next()) {
    if (line.is("--out")) {
      parsed.out = line.value();
    } else if (line.is("--paths")) {
      const double count = line.number();
      if (count < 0) line.fail("--paths must be >= 0");
      parsed.paths = static_cast<std::size_t>(count);
      paths_given = true;
    } else if (read_field_option(line, parsed.prepare, parsed.field, parsed.quiet)) {
    } else if (line.is("--bench")) {
      parsed.bench = true;
    } else if (line.is("--sizes")) {
      parsed.sizes.clear();
      for (double size : line.numbers()) {
        if (size < 100) line.fail("--sizes entries must be >= 100");
        parsed.sizes.push_back(static_cast<std::size_t>(size));
      }
    } else if (line.is_option()) {
      line.unknown_option("devfab field");
    } else if (parsed.mesh.empty()) {
      parsed.mesh = line.current();
    } else {
      line.fail("more than one mesh given: " + line.current());
    }
  }
  if (parsed.bench) {
    if (!paths_given) parsed.paths = 1000;
    return parsed;
  }
  if (parsed.mesh.empty()) line.fail("devfab field needs a MESH");
  if (parsed.out.empty()) line.fail("devfab field needs --out DIR");
  return parsed;
}

void write_outputs(const std::string& folder, const std::string& field_text, const std::string& singularity_text,
                   const std::string& paths_text, const std::string& picture) {
  std::error_code error;
  std::filesystem::create_directories(folder, error);
  if (error) throw fabcore::InputError(folder + ": cannot create the output folder (" + error.message() + ")");
  const std::filesystem::path out(folder);
  fabcore::write_file_atomic((out / "cross_field.csv").string(), field_text);
  fabcore::write_file_atomic((out / "singularities.csv").string(), singularity_text);
  fabcore::write_file_atomic((out / "paths.obj").string(), paths_text);
  fabcore::write_file_atomic((out / "field.svg").string(), picture);
}

int run_field(const FieldArguments& arguments, std::ostream& out) {
  const fabcore::MeshData data = fabcore::read_mesh(arguments.mesh);
  PrepareReport report;
  const TriangleSurface surface = prepare_surface(data, arguments.mesh, arguments.prepare, &report);
  const Curvature curvature = compute_curvature(surface);
  const CrossField field = compute_cross_field(surface, curvature, arguments.field);
  const FieldGraph graph(surface, field);
  const double limit = 4.0 * surface.bounding_box_diagonal();
  const std::vector<TracedPath> kept =
      select_compatible_paths(filter_candidates(graph, trace_candidates(graph, arguments.paths, limit)));
  const SurfaceProjector projector(surface);
  const std::vector<Polyline> polylines = smooth_paths(surface, projector, kept);

  // Everything is built before the first file is written.
  write_outputs(arguments.out, cross_field_csv(surface, curvature, field), singularities_csv(surface, field),
                polylines_obj(polylines), field_svg(surface, field, polylines));
  if (!arguments.quiet) {
    out << arguments.mesh << ": " << report.summary() << "\n";
    out << "prepared " << surface.num_vertices() << " vertices, " << surface.num_faces()
        << " faces, Euler characteristic " << surface.euler_characteristic() << "; curvature radius "
        << format("%.4g", curvature.radius);
    if (curvature.unfitted_vertices > 0)
      out << " (" << curvature.unfitted_vertices << " vertices in tiny components left flat)";
    out << "\n";
    out << field.singularities.size() << " singularities (" << field.initial_singularities << " before; "
        << field.released_pairs << " close pairs released, " << field.merged_pairs << " merged), index sum "
        << field.index_sum() << " quarters; "
        << kept.size() << " paths kept of " << arguments.paths << " requested\n";
    out << "wrote " << arguments.out << "/{cross_field.csv,singularities.csv,paths.obj,field.svg}\n";
  }
  return 0;
}


struct LayoutArguments {
  std::string mesh;
  std::string out;
  std::size_t paths = 200;
  bool quiet = false;
  int threads = 0;  // 0: OpenMP's default
  std::string symmetry;
  PrepareOptions prepare;
  FieldOptions field;
  LayoutOptions layout;
};

LayoutArguments parse_layout(const std::vector<std::string>& arguments) {
  LayoutArguments parsed;
  bool emax_given = false;
  fabcore::CommandLine line(arguments, help, 1);
  while (line.next()) {
    if (line.is("--out")) {
      parsed.out = line.value();
    } else if (line.is("--emax")) {
      parsed.layout.emax = line.number();
      if (!(parsed.layout.emax > 0 && parsed.layout.emax < 1)) line.fail("--emax must be a fraction in (0, 1) of the bounding-box diagonal");
      emax_given = true;
    } else if (line.is("--max-arcs")) {
      parsed.layout.max_arcs = static_cast<std::size_t>(line.integer(2, 1000));
    } else if (line.is("--max-insertions")) {
      parsed.layout.max_insertions = static_cast<std::size_t>(line.integer(1, 100000));
    } else if (line.is("--tjunctions")) {
      parsed.layout.tjunctions = true;
    } else if (line.is("--symmetry")) {
      parsed.symmetry = line.value();
      if (parsed.symmetry != "x" && parsed.symmetry != "y" && parsed.symmetry != "z")
        line.fail("--symmetry must be x, y or z (the normal of the mirror plane through the centre)");
    } else if (line.is("--threads")) {
      parsed.threads = static_cast<int>(line.integer(1, 1024));
    } else if (line.is("--paths")) {
      parsed.paths = static_cast<std::size_t>(line.integer(1, 1000000));
    } else if (read_field_option(line, parsed.prepare, parsed.field, parsed.quiet)) {
    } else if (line.is_option()) {
      line.unknown_option("devfab layout");
    } else if (parsed.mesh.empty()) {
      parsed.mesh = line.current();
    } else {
      line.fail("more than one mesh given: " + line.current());
    }
  }
  if (parsed.mesh.empty()) line.fail("devfab layout needs a MESH");
  if (!emax_given) line.fail("devfab layout needs --emax E (a fraction of the bounding-box diagonal, e.g. 0.01)");
  if (parsed.out.empty()) line.fail("devfab layout needs --out DIR");
  return parsed;
}

int run_layout(const LayoutArguments& arguments, std::ostream& out, std::ostream& err) {
  const fabcore::Clock::time_point start = fabcore::Clock::now();
  if (arguments.threads > 0) omp_set_num_threads(arguments.threads);
  const bool show_progress = !arguments.quiet && isatty(2) != 0;
  fabcore::StageSeconds stages;
  const fabcore::MeshData data = [&] {
    const fabcore::StageTimer timer(stages.slot("read"));
    return fabcore::read_mesh(arguments.mesh);
  }();
  PrepareReport report;
  PrepareOptions prepare = arguments.prepare;
  prepare.error_bound = arguments.layout.emax;
  const TriangleSurface surface = [&] {
    const fabcore::StageTimer timer(stages.slot("prepare"));
    return prepare_surface(data, arguments.mesh, prepare, &report);
  }();
  const double diagonal = surface.bounding_box_diagonal();
  // emax is a fraction of the input's diagonal (the prepared surface's differs by the
  // remeshing, which moved no vertex farther than report.distance).
  double data_diagonal = 0.0;
  {
    Eigen::Vector3d low = data.positions.front(), high = low;
    for (const auto& p : data.positions) {
      low = low.cwiseMin(p);
      high = high.cwiseMax(p);
    }
    data_diagonal = (high - low).norm();
  }
  // With symmetry, everything up to the layout works on one half.
  const int axis = arguments.symmetry.empty() ? -1 : arguments.symmetry[0] - 'x';
  double centre = 0.0;
  TriangleSurface half;
  if (axis >= 0) {
    const fabcore::StageTimer timer(stages.slot("clip"));
    double low = surface.positions.front()[axis], high = low;
    for (const auto& p : surface.positions) {
      low = std::min(low, p[axis]);
      high = std::max(high, p[axis]);
    }
    centre = 0.5 * (low + high);
    half = clip_surface(surface, axis, centre, arguments.mesh);
  }
  const TriangleSurface& working = axis >= 0 ? half : surface;
  const Curvature curvature = [&] {
    const fabcore::StageTimer timer(stages.slot("curvature"));
    return compute_curvature(working);
  }();
  const CrossField field = [&] {
    const fabcore::StageTimer timer(stages.slot("field"));
    return compute_cross_field(working, curvature, arguments.field);
  }();
  std::vector<TracedPath> candidates;
  const FieldGraph graph = [&] {
    const fabcore::StageTimer timer(stages.slot("graph"));
    return FieldGraph(working, field);
  }();
  {
    const fabcore::StageTimer timer(stages.slot("trace"));
    candidates = filter_candidates(graph, trace_candidates(graph, arguments.paths, 4.0 * diagonal));
  }
  LayoutOptions options = arguments.layout;
  options.diagonal = data_diagonal;
  {
    const fabcore::StageTimer timer(stages.slot("features"));
    // A remeshed surface has feature lines only where the preparation kept sharp edges (it
    // takes those of a noisy scan for noise); one as it came has its creases unless more
    // than the noisy share of its edges lies on them.
    if (!report.remeshed || report.sharp_edges > 0) options.features = feature_lines(working, prepare);
    std::size_t feature_edges = 0;
    for (const auto& chain : options.features) feature_edges += chain.size() - 1;
    if (!report.remeshed &&
        static_cast<double>(feature_edges) > prepare.noisy_sharp_fraction * static_cast<double>(working.num_edges()))
      options.features.clear();
  }
  if (show_progress) options.progress = [&err](const std::string& line) { err << "  " << line << "\n" << std::flush; };
  Layout layout = [&] {
    const fabcore::StageTimer timer(stages.slot("layout"));
    return build_layout(working, curvature, graph, candidates, options);
  }();
  MirroredLayout mirrored;
  if (axis >= 0) {
    const fabcore::StageTimer timer(stages.slot("mirror"));
    mirrored = mirror_layout(half, curvature, layout, axis, centre, options);
    layout = std::move(mirrored.layout);
  }

  LayoutSummary summary;
  summary.mesh = arguments.mesh;
  summary.emax = options.emax;
  summary.diagonal = data_diagonal;
  summary.prepare_distance = report.distance / data_diagonal;
  summary.candidates = layout.candidates;
  summary.threads = static_cast<std::size_t>(omp_get_max_threads());
  summary.symmetry = arguments.symmetry;
  summary.plane_arcs = mirrored.plane_arcs;
  summary.merged = mirrored.merged;
  summary.tjunctions = options.tjunctions;
  summary.max_arcs = options.max_arcs;
  // Everything is built before the first file is written.
  const std::string prepared_text = [&] {
    const fabcore::MeshData prepared = to_mesh_data(surface);
    std::string text = "# the prepared surface\n";
    char buffer[40];
    for (const auto& p : prepared.positions) {
      text += "v";
      for (int c = 0; c < 3; ++c) {
        std::snprintf(buffer, sizeof buffer, " %.12g", p[c]);
        text += buffer;
      }
      text += "\n";
    }
    for (const auto& t : surface.triangles)
      text += "f " + std::to_string(t[0] + 1) + " " + std::to_string(t[1] + 1) + " " + std::to_string(t[2] + 1) + "\n";
    return text;
  }();
  const std::string paths_text = arcs_obj(layout.result.embedding);
  const std::string layout_text = layout_obj(layout.result);
  const std::string morphed_text = morphed_obj(layout.result);
  const std::string rulings_text = rulings_obj(layout.result);
  summary.seconds = fabcore::seconds_since(start);
  summary.stages = stages.list();
  for (const auto& [name, seconds] : layout.seconds.list()) summary.stages.emplace_back("layout." + name, seconds);
  const std::string json = layout_json(summary, layout);

  std::error_code error;
  std::filesystem::create_directories(arguments.out, error);
  if (error) throw fabcore::InputError(arguments.out + ": cannot create the output folder (" + error.message() + ")");
  const std::filesystem::path folder(arguments.out);
  fabcore::write_file_atomic((folder / "prepared.obj").string(), prepared_text);
  fabcore::write_file_atomic((folder / "paths.obj").string(), paths_text);
  fabcore::write_file_atomic((folder / "layout.obj").string(), layout_text);
  fabcore::write_file_atomic((folder / "morphed.obj").string(), morphed_text);
  fabcore::write_file_atomic((folder / "rulings.obj").string(), rulings_text);
  fabcore::write_file_atomic((folder / "layout.json").string(), json);
  if (!arguments.quiet) {
    out << arguments.mesh << ": " << report.summary() << "\n";
    out << "prepared " << surface.num_vertices() << " vertices, " << surface.num_faces() << " faces; "
        << field.singularities.size() << " singularities (" << field.initial_singularities << " before; "
        << field.released_pairs << " close pairs released, " << field.merged_pairs << " merged); "
        << candidates.size() << " candidate paths\n";
    out << layout.result.reports.size() << " patches from " << layout.inserted.size() << " paths";
    if (layout.features > 0) out << " and " << layout.features << " feature lines";
    out << " ("
        << layout.insertions << " inserted, " << layout.removed.size() << " removed";
    if (options.tjunctions) out << ", " << layout.removed_arcs << " arcs removed";
    if (axis >= 0) out << "; mirrored at " << arguments.symmetry << " = " << format("%.6g", centre) << ", " << mirrored.merged
                       << " of " << mirrored.plane_arcs << " arcs on the plane merged";
    out << "), " << layout.evaluations << " evaluations; largest displacement "
        << format("%.4g", layout.result.max_displacement) << " of the diagonal (emax " << format("%.4g", options.emax)
        << "); " << format("%.2f", fabcore::seconds_since(start)) << " s\n";
    out << "wrote " << arguments.out << "/{prepared.obj,paths.obj,layout.obj,morphed.obj,rulings.obj,layout.json}\n";
  }
  return 0;
}

// The result of `stage`, with the seconds it took added to `seconds`.
template <class Stage>
auto timed(double& seconds, Stage stage) {
  const fabcore::StageTimer timer(seconds);
  return stage();
}

int run_bench(const FieldArguments& arguments, std::ostream& out) {
  out << format("%10s %10s %10s %10s %10s %10s %10s %8s %10s\n", "faces", "prepare_s", "curvature_s", "field_s",
                "graph_s", "trace_s", "smooth_s", "paths", "f+g+t+s_s");
  for (std::size_t size : arguments.sizes) {
    const fabcore::MeshData data = make_torus_with_faces(size);
    PrepareOptions options = arguments.prepare;
    options.allow_remesh = false;
    double prepare_seconds = 0.0, curvature_seconds = 0.0, field_seconds = 0.0;
    double graph_seconds = 0.0, trace_seconds = 0.0, smooth_seconds = 0.0;
    const TriangleSurface surface = timed(prepare_seconds, [&] { return prepare_surface(data, "torus", options); });
    const Curvature curvature = timed(curvature_seconds, [&] { return compute_curvature(surface); });
    const CrossField field =
        timed(field_seconds, [&] { return compute_cross_field(surface, curvature, arguments.field); });
    const FieldGraph graph = timed(graph_seconds, [&] { return FieldGraph(surface, field); });
    const std::vector<TracedPath> paths = timed(trace_seconds, [&] {
      return trace_candidates(graph, arguments.paths, 4.0 * surface.bounding_box_diagonal());
    });
    const SurfaceProjector projector = timed(smooth_seconds, [&] { return SurfaceProjector(surface); });
    timed(smooth_seconds, [&] { return smooth_paths(surface, projector, paths); });
    out << format("%10zu %10.3f %10.3f %10.3f %10.3f %10.3f %10.3f %8zu %10.3f\n", surface.num_faces(),
                  prepare_seconds, curvature_seconds, field_seconds, graph_seconds, trace_seconds, smooth_seconds,
                  paths.size(), field_seconds + graph_seconds + trace_seconds + smooth_seconds);
    out.flush();
  }
  return 0;
}

int run_generate(const std::vector<std::string>& arguments) {
  fabcore::CommandLine line(arguments, help, 1);
  std::vector<std::string> operands;
  while (line.next()) {
    if (line.is_option()) line.unknown_option("devfab generate");
    operands.push_back(line.current());
  }
  if (operands.size() != 2) line.fail("devfab generate needs SHAPE and FILE");
  const std::string& shape = operands[0];
  fabcore::MeshData mesh;
  if (shape == "cylinder") mesh = make_cylinder(1.0, 3.0, 48, 28);
  else if (shape == "cone") mesh = make_cone(1.5, 0.5, 3.0, 48, 30);
  else if (shape == "torus") mesh = make_torus(3.0, 1.0, 96, 32);
  else if (shape == "disk") mesh = make_disk(1.0, 20);
  else if (shape == "ellipsoid") mesh = make_ellipsoid(1.5, 1.0, 0.7, 4);
  else if (shape == "square") mesh = make_square(2.0, 40);
  else if (shape == "saddle") mesh = make_saddle(2.0, 0.5, 40);
  else if (shape == "helicoid") mesh = make_helicoid_band(1.0, 1.6, 2.0, 0.5, 9, 60);
  else if (shape == "capsule") mesh = make_capsule(1.0, 2.0, 0.1);
  else line.fail("unknown shape '" + shape + "' (cylinder, cone, torus, disk, ellipsoid, square, saddle, helicoid, capsule)");
  fabcore::write_mesh(operands[1], mesh);
  return 0;
}

}  // namespace

std::string usage() {
  return "usage:\n"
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
         "  devfab layout MESH --emax E --out DIR [options]   ruling patches of MESH: paths inserted until\n"
         "      every patch is a disk with at most N sides that morphs into a ruled surface moving no vertex\n"
         "      more than E (a fraction of the bounding-box diagonal), then removed where they can be; writes\n"
         "      DIR/prepared.obj, paths.obj, layout.obj, morphed.obj, rulings.obj, layout.json\n"
         "      --max-arcs N        most sides of a patch (default 6)\n"
         "      --tjunctions        then remove single arcs where the layout stays viable (T-junctions)\n"
         "      --symmetry x|y|z    lay out one half of a mirror-symmetric mesh and mirror it\n"
         "      --max-insertions N  the iteration cap (default 80)\n"
         "      --threads N         threads (default: all); the result does not depend on it\n"
         "      and --paths (default 200), --alignment, --smoothing-length, --target-edge, --remesh,\n"
         "      --no-remesh, --quiet as for devfab field\n"
         "  devfab generate SHAPE FILE   write a procedural surface: cylinder, cone, torus, disk, ellipsoid,\n"
         "      square, saddle, helicoid, capsule\n"
         "  devfab --help | --version\n"
         "exit status: 0 success, 2 bad input or arguments, 3 numerical failure\n";
}

int devfab_main(const std::vector<std::string>& arguments, std::ostream& out, std::ostream& err) {
  try {
    if (arguments.empty()) {
      err << usage();
      return 2;
    }
    const std::string& command = arguments.front();
    if (command == "--help" || command == "-h" || command == "help") {
      out << usage();
      return 0;
    }
    if (command == "--version") {
      out << "devfab " << version() << "\n";
      return 0;
    }
    if (command == "field") {
      const FieldArguments parsed = parse_field(arguments);
      return parsed.bench ? run_bench(parsed, out) : run_field(parsed, out);
    }
    if (command == "layout") return run_layout(parse_layout(arguments), out, err);
    if (command == "generate") return run_generate(arguments);
    fabcore::CommandLine(arguments, help).fail("unknown command '" + command + "'");
  } catch (const fabcore::Error& error) {
    err << "devfab: " << error.what() << "\n";
    return fabcore::exit_status(error);
  } catch (const std::exception& error) {
    err << "devfab: unexpected failure: " << error.what() << "\n";
    return 3;
  }
}

}  // namespace devfab
