// The devfab command (see command.h): arguments read by parse_command (arguments.cpp), the
// stages called in pipeline order, the four outputs written atomically once all are built.
#include "devfab/command.h"

#include "devfab/blueprint.h"
#include "devfab/compare.h"
#include "devfab/fabrication.h"
#include "devfab/field.h"
#include "devfab/layout.h"
#include "devfab/output.h"
#include "devfab/paths.h"
#include "devfab/prepare.h"
#include "devfab/procedural.h"
#include "devfab/version.h"

#include "command/arguments_internal.h"

#include "fabcore/error.h"
#include "fabcore/memory.h"
#include "fabcore/mesh_io.h"
#include "fabcore/stage_timer.h"

#include <algorithm>
#include <cstdarg>
#include <cstdio>
#include <fcntl.h>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <omp.h>
#include <ostream>
#include <string>
#include <unistd.h>
#include <vector>

namespace devfab {
namespace {

using internal::FieldArguments;
using internal::GenerateArguments;
using internal::LayoutArguments;
using internal::SweepArguments;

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


// Everything `devfab layout` computes, which `devfab run` continues from.
struct LayoutRun {
  fabcore::Clock::time_point start;
  fabcore::StageSeconds stages;
  PrepareReport report;
  TriangleSurface surface;
  fabcore::BoundingBox data_box;  // of the input as read: emax is a fraction of its diagonal
  int axis = -1;
  double centre = 0.0;
  std::string singularity_text;
  std::size_t candidates = 0;
  LayoutOptions options;
  Layout layout;
  MirroredLayout mirrored;
  // What a resumed layout runs on: the surface the loop ran on (the half, with symmetry),
  // its curvature and its field graph (which points to that surface, so all three are kept
  // together where they do not move).
  struct LoopInputs {
    TriangleSurface surface;
    Curvature curvature;
    std::unique_ptr<FieldGraph> graph;
  };
  std::shared_ptr<LoopInputs> inputs;
};

// The built-in example (the shipped examples/meshes/ellipsoid.obj) for a run with no mesh.
const char* const example_name = "ellipsoid (built-in example)";

// The mesh of the arguments (the built-in example without one), and the seconds it took.
fabcore::MeshData read_input(const LayoutArguments& arguments, double& seconds) {
  const fabcore::StageTimer timer(seconds);
  if (arguments.mesh.empty()) return make_ellipsoid(1.5, 1.0, 0.7, 4);
  return fabcore::read_mesh(arguments.mesh);
}

// Everything up to the layout, from the input `data` (read in `read_seconds`).
LayoutRun compute_layout(const LayoutArguments& arguments, const fabcore::MeshData& data, double read_seconds,
                         std::ostream& err, bool keep_repaired) {
  LayoutRun run;
  run.start = fabcore::Clock::now();
  if (arguments.threads > 0) omp_set_num_threads(arguments.threads);
  const bool show_progress = !arguments.quiet && isatty(2) != 0;
  auto& stages = run.stages;
  stages.add("read", read_seconds);
  const std::string source = arguments.mesh.empty() ? example_name : arguments.mesh;
  PrepareOptions prepare = arguments.prepare;
  prepare.error_bound = arguments.layout.emax;
  prepare.keep_repaired = keep_repaired;
  run.surface = [&] {
    const fabcore::StageTimer timer(stages.slot("prepare"));
    return prepare_surface(data, source, prepare, &run.report);
  }();
  const TriangleSurface& surface = run.surface;
  {
    // The pipeline's memory grows with the prepared faces: about 5.3 kB a face over 13 MB
    // (measured: 40 MB at 5 000 faces, 120 MB at 20 000).
    const double faces = static_cast<double>(surface.num_faces());
    const double expected = 13.0e6 + 5.3e3 * faces;
    fabcore::require_memory(expected, source + ": laying out " + std::to_string(surface.num_faces()) + " faces",
                            "simplify the mesh (or a larger --target-edge), or set FAB_MEMORY_LIMIT to the bytes this "
                            "job may use");
    if (!arguments.quiet && faces >= 1.0e5)
      err << "devfab: " << surface.num_faces() << " faces to lay out: expecting about " << fabcore::memory_text(expected)
          << " of memory (" << fabcore::memory_text(static_cast<double>(fabcore::available_memory_bytes()))
          << " free)\n";
  }
  const double diagonal = surface.bounding_box_diagonal();
  // emax is a fraction of the input's diagonal (the prepared surface's differs by the
  // remeshing, which moved no vertex farther than report.distance).
  run.data_box = fabcore::bounding_box(data.positions);
  // With symmetry, everything up to the layout works on one half.
  run.axis = arguments.symmetry.empty() ? -1 : arguments.symmetry[0] - 'x';
  const int axis = run.axis;
  TriangleSurface half;
  if (axis >= 0) {
    const fabcore::StageTimer timer(stages.slot("clip"));
    double low = surface.positions.front()[axis], high = low;
    for (const auto& p : surface.positions) {
      low = std::min(low, p[axis]);
      high = std::max(high, p[axis]);
    }
    run.centre = 0.5 * (low + high);
    // The layout is made symmetric, so it can be within emax of the surface only where the
    // surface is within emax of its own mirror image: refused here, not after the layout.
    TriangleSoup original{surface.positions, surface.triangles};
    TriangleSoup image = original;
    for (auto& p : image.positions) p[axis] = 2.0 * run.centre - p[axis];
    const double emax = arguments.result_emax > 0.0 ? arguments.result_emax : arguments.layout.emax;
    const double bound = emax * run.data_box.diagonal();
    const double error = 0.1 * bound;
    const double apart = surface_distance(original, image, error).hausdorff;
    if (apart - error > bound)
      throw fabcore::InputError(source + ": --symmetry " + arguments.symmetry + ": the surface is not mirror-symmetric about " +
                                arguments.symmetry + " = " + format("%.6g", run.centre) + ": its mirror image lies " +
                                format("%.4g", apart / run.data_box.diagonal()) + " of the diagonal from it, more than emax " +
                                format("%.4g", emax) + "; lay it out without --symmetry");
    half = clip_surface(surface, axis, run.centre, source);
  }
  run.inputs = std::make_shared<LayoutRun::LoopInputs>();
  run.inputs->surface = axis >= 0 ? half : surface;
  const TriangleSurface& working = run.inputs->surface;
  run.inputs->curvature = [&] {
    const fabcore::StageTimer timer(stages.slot("curvature"));
    return compute_curvature(working);
  }();
  const Curvature& curvature = run.inputs->curvature;
  const CrossField field = [&] {
    const fabcore::StageTimer timer(stages.slot("field"));
    return compute_cross_field(working, curvature, arguments.field);
  }();
  run.singularity_text = std::to_string(field.singularities.size()) + " singularities (" +
                         std::to_string(field.initial_singularities) + " before; " +
                         std::to_string(field.released_pairs) + " close pairs released, " +
                         std::to_string(field.merged_pairs) + " merged)";
  std::vector<TracedPath> candidates;
  run.inputs->graph = [&] {
    const fabcore::StageTimer timer(stages.slot("graph"));
    return std::make_unique<FieldGraph>(working, field);
  }();
  const FieldGraph& graph = *run.inputs->graph;
  {
    const fabcore::StageTimer timer(stages.slot("trace"));
    candidates = filter_candidates(graph, trace_candidates(graph, arguments.paths, 4.0 * diagonal));
  }
  run.candidates = candidates.size();
  LayoutOptions& options = run.options;
  options = arguments.layout;
  options.diagonal = run.data_box.diagonal();
  // The time cap counts from the command's start, the stages above included.
  if (options.time_origin == fabcore::Clock::time_point{}) options.time_origin = run.start;
  // devfab run measures its strips' distance to the repaired input after the loop. Per face,
  // a pass took 4.8 to 6.9 times what the curvature stage took per face of the surface it
  // works on (tori of 20 000 to 200 000 faces, CGAL's knot2 and bear_bis; the machine's own
  // speed, measured in this run): the loop keeps 8 times the curvature stage, scaled to the
  // repaired input's faces where they are more, for it.
  if (keep_repaired && options.max_seconds > 0.0)
    options.reserve_seconds = 8.0 * stages.slot("curvature") *
                              std::max(1.0, static_cast<double>(run.report.repaired.triangles.size()) /
                                                static_cast<double>(std::max<std::size_t>(working.num_faces(), 1)));
  {
    const fabcore::StageTimer timer(stages.slot("features"));
    // A remeshed surface has feature lines only where the preparation kept sharp edges (it
    // takes those of a noisy scan for noise); one as it came has its creases unless more
    // than the noisy share of its edges lies on them.
    if (!run.report.remeshed || run.report.sharp_edges > 0) options.features = feature_lines(working, prepare);
    std::size_t feature_edges = 0;
    for (const auto& chain : options.features) feature_edges += chain.size() - 1;
    if (!run.report.remeshed &&
        static_cast<double>(feature_edges) > prepare.noisy_sharp_fraction * static_cast<double>(working.num_edges()))
      options.features.clear();
  }
  if (show_progress) options.progress = [&err](const std::string& line) { err << "  " << line << "\n" << std::flush; };
  run.layout = [&] {
    const fabcore::StageTimer timer(stages.slot("layout"));
    // With symmetry the final reshape is of the mirrored whole, not of the half.
    LayoutOptions half_options = options;
    if (axis >= 0) half_options.reshape = false;
    return build_layout(working, curvature, graph, candidates, half_options);
  }();
  if (axis >= 0) {
    const fabcore::StageTimer timer(stages.slot("mirror"));
    run.mirrored = mirror_layout(half, curvature, run.layout, axis, run.centre, options);
    run.layout = std::move(run.mirrored.layout);
  }
  options.progress = nullptr;
  return run;
}

LayoutSummary summarise(const LayoutArguments& arguments, const LayoutRun& run) {
  LayoutSummary summary;
  summary.mesh = arguments.mesh.empty() ? example_name : arguments.mesh;
  summary.emax = run.options.emax;
  summary.diagonal = run.data_box.diagonal();
  summary.prepare_distance = run.report.distance / run.data_box.diagonal();
  summary.candidates = run.layout.candidates;
  summary.threads = static_cast<std::size_t>(omp_get_max_threads());
  summary.symmetry = arguments.symmetry;
  summary.plane_arcs = run.mirrored.plane_arcs;
  summary.merged = run.mirrored.merged;
  summary.tjunctions = run.options.tjunctions;
  summary.max_arcs = run.options.max_arcs;
  summary.stages = run.stages.list();
  for (const auto& [name, seconds] : run.layout.seconds.list()) summary.stages.emplace_back("layout." + name, seconds);
  return summary;
}

void print_layout(const LayoutArguments& arguments, const LayoutRun& run, std::ostream& out) {
  const Layout& layout = run.layout;
  out << (arguments.mesh.empty() ? example_name : arguments.mesh) << ": " << run.report.summary() << "\n";
  out << "prepared " << run.surface.num_vertices() << " vertices, " << run.surface.num_faces() << " faces; "
      << run.singularity_text << "; " << run.candidates << " candidate paths\n";
  out << layout.result.reports.size() << " patches from " << layout.inserted.size() << " paths";
  if (layout.features > 0) out << " and " << layout.features << " feature lines";
  out << " (" << layout.insertions << " inserted, " << layout.removed.size() << " removed";
  if (run.options.tjunctions) out << ", " << layout.removed_arcs << " arcs removed";
  if (run.axis >= 0)
    out << "; mirrored at " << arguments.symmetry << " = " << format("%.6g", run.centre) << ", " << run.mirrored.merged
        << " of " << run.mirrored.plane_arcs << " arcs on the plane merged";
  out << "), " << layout.evaluations << " evaluations; largest displacement "
      << format("%.4g", layout.result.max_displacement) << " of the diagonal (emax " << format("%.4g", run.options.emax)
      << "); " << format("%.2f", fabcore::seconds_since(run.start)) << " s\n";
}

void create_folder(const std::string& folder) {
  std::error_code error;
  std::filesystem::create_directories(folder, error);
  if (error) throw fabcore::InputError(folder + ": cannot create the output folder (" + error.message() + ")");
}

int run_layout(const LayoutArguments& arguments, std::ostream& out, std::ostream& err) {
  double read_seconds = 0.0;
  const fabcore::MeshData data = read_input(arguments, read_seconds);
  LayoutRun run = compute_layout(arguments, data, read_seconds, err, false);
  const Layout& layout = run.layout;
  LayoutSummary summary = summarise(arguments, run);
  // Everything is built before the first file is written.
  const std::string prepared_text = surface_obj(run.surface, "the prepared surface");
  const std::string paths_text = arcs_obj(layout.result.embedding);
  const std::string layout_text = layout_obj(layout.result);
  const std::string morphed_text = morphed_obj(layout.result);
  const std::string rulings_text = rulings_obj(layout.result);
  summary.seconds = fabcore::seconds_since(run.start);
  const std::string json = layout_json(summary, layout);

  create_folder(arguments.out);
  const std::filesystem::path folder(arguments.out);
  fabcore::write_file_atomic((folder / "prepared.obj").string(), prepared_text);
  fabcore::write_file_atomic((folder / "paths.obj").string(), paths_text);
  fabcore::write_file_atomic((folder / "layout.obj").string(), layout_text);
  fabcore::write_file_atomic((folder / "morphed.obj").string(), morphed_text);
  fabcore::write_file_atomic((folder / "rulings.obj").string(), rulings_text);
  fabcore::write_file_atomic((folder / "layout.json").string(), json);
  if (!arguments.quiet) {
    print_layout(arguments, run, out);
    out << "wrote " << arguments.out << "/{prepared.obj,paths.obj,layout.obj,morphed.obj,rulings.obj,layout.json}\n";
  }
  return 0;
}

// Seam labels A, B, ..., Z, AA, AB, ...: letters, so that they do not read as patch numbers.
std::string seam_label(std::size_t k) {
  std::string text;
  for (std::size_t n = k + 1; n > 0; n = (n - 1) / 26) text.insert(text.begin(), static_cast<char>('A' + (n - 1) % 26));
  return text;
}

// The pieces of the blueprint: each strip's outline, rulings and seams; the first side of a
// seam to be reached carries its glue tab.
std::vector<BlueprintPiece> blueprint_pieces(const StripSet& strips) {
  std::vector<BlueprintPiece> pieces;
  std::map<Index, std::size_t> label_of;  // arc -> label number, in order of first use
  std::set<Index> tabbed;
  for (std::size_t s = 0; s < strips.strips.size(); ++s) {
    const Strip& strip = strips.strips[s];
    BlueprintPiece piece;
    piece.id = s;
    for (Index v : strip.outline) piece.outline.push_back(strip.flat[v]);
    for (const auto& r : strip.rulings) piece.scores.push_back({strip.flat[r[0]], strip.flat[r[1]]});
    const std::size_t n = strip.outline.size();
    // Runs of outline edges on one arc; a run that wraps past the end starts where the arc changes.
    std::size_t start = 0;
    while (start < n && strip.outline_arc[start] == strip.outline_arc[(start + n - 1) % n]) ++start;
    if (start == n) start = 0;
    for (std::size_t k = 0; k < n;) {
      const std::size_t first = (start + k) % n;
      const Index arc = strip.outline_arc[first];
      std::size_t length = 1;
      while (k + length < n && strip.outline_arc[(first + length) % n] == arc) ++length;
      k += length;
      if (arc == invalid_index) continue;
      const auto found = label_of.emplace(arc, label_of.size()).first;
      const bool tab = tabbed.insert(arc).second;
      if (length == n) {
        // One arc all round (a closed seam): two halves with one label, the tab on the first.
        piece.seams.push_back({first, (first + n / 2) % n, seam_label(found->second), tab});
        piece.seams.push_back({(first + n / 2) % n, first, seam_label(found->second), false});
        continue;
      }
      piece.seams.push_back({first, (first + length) % n, seam_label(found->second), tab});
    }
    pieces.push_back(std::move(piece));
  }
  return pieces;
}

// Replaces `folder` by `staging` (complete), so that a run killed at any moment leaves the
// previous complete result or the new one, never a mixture: the two are swapped in one step
// (Linux's renameat2 with RENAME_EXCHANGE), then the previous one is removed; where the file
// system cannot swap, the previous one is moved aside first, which leaves an instant with
// `folder` absent (the previous result then in `folder`.old).
void replace_folder(const std::filesystem::path& staging, const std::filesystem::path& folder) {
  std::error_code error;
  if (std::filesystem::exists(folder)) {
    if (renameat2(AT_FDCWD, staging.c_str(), AT_FDCWD, folder.c_str(), RENAME_EXCHANGE) == 0) {
      std::filesystem::remove_all(staging, error);  // the previous result, now in `staging`
      return;
    }
  }
  const std::filesystem::path old = folder.string() + ".old";
  std::filesystem::remove_all(old, error);
  if (std::filesystem::exists(folder)) {
    std::filesystem::rename(folder, old, error);
    if (error) throw fabcore::InputError(folder.string() + ": cannot move the previous result aside (" + error.message() + ")");
  }
  std::filesystem::rename(staging, folder, error);
  if (error) throw fabcore::InputError(folder.string() + ": cannot move the finished result in place (" + error.message() + ")");
  std::filesystem::remove_all(old, error);
}

// Everything devfab run computes before it writes.
struct Fabrication {
  fabcore::Clock::time_point start;
  LayoutRun run;
  StripSet strips;
  SurfaceDistance distance;  // in mesh units
  std::size_t refinements = 0;
  std::size_t resumed = 0;   // layouts resumed with the patches that missed emax held tighter
  double tight_emax = 0.0;   // the tighter bound of the last of them
  StripChecks checks;
  Blueprint blueprint;
};

Fabrication compute_fabrication(const LayoutArguments& arguments, std::ostream& err) {
  const fabcore::Clock::time_point start = fabcore::Clock::now();
  const bool show_progress = !arguments.quiet && isatty(2) != 0;
  auto progress = [&](const std::string& line) {
    if (show_progress) err << "devfab run: " << line << "\n" << std::flush;
  };
  // The layout's morph gets part of emax and the strips' chords the rest: the layout runs
  // at layout_share * emax, and again at a smaller share when its strips cannot be refined
  // to within emax.
  const double emax = arguments.layout.emax;
  const double shares[] = {0.8, 0.6, 0.4};
  LayoutRun run;
  StripSet strips;
  SurfaceDistance distance;
  std::size_t refinements = 0;
  double diagonal = 0.0, bound = 0.0;
  std::string failure_before;  // why the attempt before did not do
  std::vector<std::uint8_t> tight_faces;  // of the loop's surface, held tighter when resumed
  std::size_t resumed = 0;
  double tight_emax = 0.0;
  double read_seconds = 0.0;
  const fabcore::MeshData data = read_input(arguments, read_seconds);
  for (std::size_t attempt = 0;; ++attempt) {
    LayoutArguments layout_arguments = arguments;
    layout_arguments.layout.emax = shares[attempt] * emax;
    layout_arguments.result_emax = emax;
    // The time cap counts from this command's start, through every attempt.
    layout_arguments.layout.time_origin = start;
    if (arguments.layout.max_seconds > 0.0 && fabcore::seconds_since(start) >= arguments.layout.max_seconds)
      throw fabcore::NumericalError((failure_before.empty() ? "reading the mesh" : failure_before) + "; the time cap of " +
                                    format("%.4g", arguments.layout.max_seconds) + " s is reached");
    if (attempt == 0 || run.axis >= 0) {
      progress("preparing, field, paths and layout (morph within " + format("%.4g", layout_arguments.layout.emax) +
               " of the diagonal)");
      run = compute_layout(layout_arguments, data, attempt == 0 ? read_seconds : 0.0, err, true);
    } else {
      // The loop resumed from its paths, the patches whose strips missed emax held within a
      // tighter bound (thesis: the layout loop goes on with those patches marked failing).
      LayoutOptions options = run.options;
      options.start_paths = run.layout.inserted;
      options.tight_faces = tight_faces;
      options.tight_emax = shares[attempt] * emax;
      if (show_progress) options.progress = [&err](const std::string& line) { err << "  " << line << "\n" << std::flush; };
      progress("layout resumed from its " + std::to_string(options.start_paths.size()) + " paths, the patches over " +
               std::to_string(std::count(tight_faces.begin(), tight_faces.end(), 1)) + " faces within " +
               format("%.4g", options.tight_emax) + " of the diagonal");
      const fabcore::StageTimer timer(run.stages.slot("layout"));
      run.layout = build_layout(run.inputs->surface, run.inputs->curvature, *run.inputs->graph, run.layout.paths, options);
      ++resumed;
      tight_emax = options.tight_emax;
    }
    diagonal = run.data_box.diagonal();
    bound = emax * diagonal;
    const TriangleSoup& input = run.report.repaired;
    const Layout& layout = run.layout;

    // Strips, refined where they are farther from the input than emax.
    StripOptions strip_options;
    refinements = 0;
    std::string failure;
    for (;;) {
      const fabcore::Clock::time_point pass_start = fabcore::Clock::now();
      progress("strips (" + std::to_string(layout.result.reports.size()) + " patches)" +
               (refinements > 0 ? ", refinement " + std::to_string(refinements) : ""));
      {
        const fabcore::StageTimer timer(run.stages.slot("strips"));
        strips = build_strips(layout.result, strip_options);
      }
      // The distance is measured to within 2 % of the bound, and must stay under the bound
      // by that much: a delivered result is within emax.
      const double tolerance = 0.02 * bound;
      std::vector<TriangleSoup> parts;
      for (const Strip& strip : strips.strips) parts.push_back(strip_soup(strips, strip));
      std::vector<double> away;
      {
        const fabcore::StageTimer timer(run.stages.slot("distance"));
        PartDistances measured = part_distances(parts, input, bound, tolerance);
        distance = measured.total;
        away = std::move(measured.away);
      }
      if (distance.hausdorff + tolerance <= bound) break;
      // The patches over the bound: those whose strips are farther than emax from the
      // input; all of them when it is the input that is farther from the strips.
      std::string failing;
      std::vector<std::size_t> patches;
      for (std::size_t s = 0; s < strips.strips.size(); ++s)
        if (away[s] + tolerance > bound) {
          patches.push_back(strips.strips[s].patch);
          if (failing.size() < 200)
            failing += (failing.empty() ? "" : ", ") + std::to_string(strips.strips[s].patch) + " (" +
                       format("%.4g", away[s] / diagonal) + ")";
        }
      if (patches.empty())
        for (std::size_t p = 0; p < layout.result.reports.size(); ++p) patches.push_back(p);
      // A symmetric layout refines a patch's mirror image with it (the measured distances are
      // within a tolerance, so the two may fall either side of the bound).
      const auto& mirror = layout.result.patch_mirror;
      for (std::size_t k = 0, count = patches.size(); k < count; ++k)
        if (patches[k] < mirror.size() && mirror[patches[k]] != invalid_index &&
            std::find(patches.begin(), patches.end(), mirror[patches[k]]) == patches.end())
          patches.push_back(mirror[patches[k]]);
      // Another pass, as long as this one, would end past the time cap.
      const bool out_of_time = arguments.layout.max_seconds > 0.0 &&
                               fabcore::seconds_since(start) + fabcore::seconds_since(pass_start) >
                                   arguments.layout.max_seconds;
      if (refinements >= arguments.refinements || out_of_time) {
        // The faces a resumed layout holds tighter: those of the patches over the bound.
        tight_faces.resize(run.inputs->surface.num_faces(), 0);
        for (std::size_t p : patches)
          for (Index f : layout.result.patches.patches[p].faces) {
            const Index origin = layout.result.embedding.face_origin[f];
            if (origin < tight_faces.size()) tight_faces[origin] = 1;
          }
        failure = "the strips are " + format("%.4g", distance.hausdorff / diagonal) +
                  " of the diagonal from the input, more than emax " + format("%.4g", emax) + " after " +
                  std::to_string(refinements) + " refinements" +
                  (out_of_time ? " (the time cap of " + format("%.4g", arguments.layout.max_seconds) + " s is reached)"
                               : std::string()) +
                  ", with the layout's morph within " +
                  format("%.4g", layout_arguments.layout.emax) +
                  (failing.empty() ? std::string(" (the input is farther from the strips than they are from it)")
                                   : "; patches over the bound (distance): " + failing);
        break;
      }
      // A patch refined once stays refined: each round refines the failing ones further.
      strip_options.refine.resize(layout.result.reports.size(), 0);
      for (std::size_t p : patches) ++strip_options.refine[p];
      ++refinements;
    }
    if (failure.empty()) break;
    if (attempt + 1 == std::size(shares)) throw fabcore::NumericalError(failure + "; try more --refinements or a larger --emax");
    failure_before = failure;
    progress(failure + (run.axis >= 0 ? "; laying out again with a tighter morph"
                                      : "; resuming the layout with a tighter morph for those patches"));
  }
  const StripChecks checks = check_strips(strips);
  if (!checks.developable || !checks.bijective || !checks.watertight || checks.isometric_error > 1e-9)
    throw fabcore::NumericalError(std::string("the strips fail their own checks: ") +
                                  (checks.developable ? "" : "not all developable; ") +
                                  (checks.bijective ? "" : "a flattening overlaps; ") +
                                  (checks.watertight ? "" : "a seam is open; ") + "isometric error " +
                                  format("%.3g", checks.isometric_error));
  progress("blueprint (" + std::to_string(strips.strips.size()) + " strips)");
  BlueprintOptions blueprint_options = arguments.blueprint;
  blueprint_options.object_extent = run.data_box.extent().maxCoeff();
  const Blueprint blueprint = [&] {
    const fabcore::StageTimer timer(run.stages.slot("blueprint"));
    return make_blueprint(blueprint_pieces(strips), blueprint_options);
  }();
  Fabrication result;
  result.start = start;
  result.run = std::move(run);
  result.strips = std::move(strips);
  result.distance = distance;
  result.refinements = refinements;
  result.resumed = resumed;
  result.tight_emax = tight_emax;
  result.checks = checks;
  result.blueprint = blueprint;
  return result;
}

int run_fabrication(const LayoutArguments& arguments, std::ostream& out, std::ostream& err) {
  const Fabrication fabrication = compute_fabrication(arguments, err);
  const LayoutRun& run = fabrication.run;
  const Layout& layout = run.layout;
  const StripSet& strips = fabrication.strips;
  const StripChecks& checks = fabrication.checks;
  const Blueprint& blueprint = fabrication.blueprint;
  const double emax = arguments.layout.emax, diagonal = run.data_box.diagonal();
  const SurfaceDistance& distance = fabrication.distance;
  const std::size_t refinements = fabrication.refinements;
  const fabcore::Clock::time_point start = fabrication.start;
  FabricationSummary summary;
  summary.layout = summarise(arguments, run);
  summary.layout.emax = emax;
  summary.layout_emax = run.options.emax;
  summary.checks = checks;
  summary.distance = {distance.hausdorff / diagonal, distance.mean / diagonal};
  summary.refinements = refinements;
  summary.resumed = fabrication.resumed;
  summary.tight_emax = fabrication.tight_emax;
  summary.pages = blueprint.pages;
  summary.scale = blueprint.scale;
  const std::string patches_text = patches_obj(strips);
  const std::string layout_text = layout_obj(layout.result);
  const std::string preview = strips_preview_svg(strips);
  summary.layout.seconds = fabcore::seconds_since(start);
  const std::string json = fabrication_json(summary, layout, strips);

  const std::filesystem::path folder(arguments.out);
  const std::filesystem::path staging = folder.string() + ".tmp";
  std::error_code error;
  std::filesystem::remove_all(staging, error);
  create_folder((staging / "patches").string());
  fabcore::write_file_atomic((staging / "patches.obj").string(), patches_text);
  fabcore::write_file_atomic((staging / "layout.obj").string(), layout_text);
  fabcore::write_file_atomic((staging / "preview.svg").string(), preview);
  fabcore::write_file_atomic((staging / "blueprint.svg").string(), blueprint.svg);
  for (std::size_t k = 0; k < blueprint.pieces.size(); ++k)
    fabcore::write_file_atomic((staging / "patches" / format("patch_%03zu.svg", k)).string(), blueprint.pieces[k]);
  fabcore::write_file_atomic((staging / "report.json").string(), json);
  replace_folder(staging, folder);
  if (!arguments.quiet) {
    print_layout(arguments, run, out);
    out << strips.strips.size() << " strips (" << strips.splits << " split to flatten without overlap, " << refinements
        << " refinements); Hausdorff distance " << format("%.4g", summary.distance.hausdorff) << " of the diagonal (mean "
        << format("%.4g", summary.distance.mean) << ", emax " << format("%.4g", arguments.layout.emax)
        << "); isometric error " << format("%.2g", checks.isometric_error) << "; seams " << format("%.4g", checks.seam_length)
        << "; blueprint " << blueprint.pages << " page(s) at " << format("%.4g", blueprint.scale) << " mm per unit; "
        << format("%.2f", summary.layout.seconds) << " s\n";
    out << "wrote " << arguments.out << "/{patches.obj,layout.obj,preview.svg,blueprint.svg,patches/,report.json}\n";
  }
  return 0;
}

// devfab sweep: devfab run at each emax of a list, the error and patch count against the
// seconds each took (thesis figure 3.1's trade-off).
int run_sweep(const SweepArguments& arguments, std::ostream& out, std::ostream& err) {
  const std::vector<double>& bounds = arguments.bounds;
  LayoutArguments parsed = arguments.run;
  const bool quiet = parsed.quiet;
  parsed.quiet = true;
  std::vector<SweepRow> rows;
  for (double e : bounds) {
    parsed.layout.emax = e;
    SweepRow row;
    row.emax = e;
    const fabcore::Clock::time_point start = fabcore::Clock::now();
    try {
      const Fabrication f = compute_fabrication(parsed, err);
      row.patches = f.strips.strips.size();
      row.hausdorff_max = f.distance.hausdorff / f.run.data_box.diagonal();
      row.hausdorff_mean = f.distance.mean / f.run.data_box.diagonal();
      row.seam_length = f.checks.seam_length;
      row.status = "ok";
    } catch (const fabcore::NumericalError& error) {
      row.status = std::string("refused: ") + error.what();
    }
    row.seconds = fabcore::seconds_since(start);
    if (!quiet)
      out << "emax " << format("%.4g", e) << ": "
          << (row.status == "ok" ? std::to_string(row.patches) + " patches, Hausdorff " + format("%.4g", row.hausdorff_max) +
                                       " (mean " + format("%.4g", row.hausdorff_mean) + ")"
                                 : row.status)
          << ", " << format("%.2f", row.seconds) << " s\n" << std::flush;
    rows.push_back(row);
  }
  const std::string csv = sweep_csv(rows), svg = sweep_svg(rows);
  create_folder(parsed.out);
  const std::filesystem::path folder(parsed.out);
  fabcore::write_file_atomic((folder / "sweep.csv").string(), csv);
  fabcore::write_file_atomic((folder / "sweep.svg").string(), svg);
  if (!quiet) out << "wrote " << parsed.out << "/{sweep.csv,sweep.svg}\n";
  return 0;
}

// devfab compare: devfab run beside CGAL's Variational Shape Approximation with as many
// proxies as devfab has strips (thesis figures 7.6 and 7.7).
int run_compare(const LayoutArguments& parsed, std::ostream& out, std::ostream& err) {
  const Fabrication f = compute_fabrication(parsed, err);
  const double diagonal = f.run.data_box.diagonal();
  const TriangleSoup& input = f.run.report.repaired;
  const fabcore::Clock::time_point vsa_start = fabcore::Clock::now();
  const VsaResult vsa = approximate_vsa(f.run.surface, f.strips.strips.size());
  const SurfaceDistance vsa_distance = surface_distance(vsa.approximation, input, 1e-3 * diagonal);
  const double vsa_seconds = fabcore::seconds_since(vsa_start);
  std::size_t disks = 0, simple = 0;
  double strain_max = 0.0, strain_total = 0.0;
  std::size_t faces = 0;
  for (const VsaRegion& r : vsa.regions) {
    disks += r.disk ? 1 : 0;
    simple += r.simple ? 1 : 0;
    if (!r.disk) continue;
    strain_max = std::max(strain_max, r.strain_max);
    strain_total += r.strain_mean * static_cast<double>(r.faces.size());
    faces += r.faces.size();
  }
  const double strain_mean = faces > 0 ? strain_total / static_cast<double>(faces) : 0.0;
  const double ours_seconds = fabcore::seconds_since(f.start) - vsa_seconds;
  std::string csv = "method,patches,hausdorff_max,hausdorff_mean,strain_max,strain_mean,disks,simple,seconds\n";
  csv += format("devfab,%zu,%.6g,%.6g,%.3g,%.3g,%zu,%zu,%.3f\n", f.strips.strips.size(), f.distance.hausdorff / diagonal,
                f.distance.mean / diagonal, f.checks.isometric_error, f.checks.isometric_error, f.strips.strips.size(),
                f.strips.strips.size(), ours_seconds);
  csv += format("vsa,%zu,%.6g,%.6g,%.6g,%.6g,%zu,%zu,%.3f\n", vsa.regions.size(), vsa_distance.hausdorff / diagonal,
                vsa_distance.mean / diagonal, strain_max, strain_mean, disks, simple, vsa_seconds);
  // The prepared surface grouped by VSA region, to look at beside layout.obj.
  std::vector<std::vector<Index>> region_faces;
  for (const VsaRegion& r : vsa.regions) region_faces.push_back(r.faces);
  const std::string regions = surface_obj(f.run.surface, "the prepared surface, one group per region of the shape approximation",
                                          region_faces, "region_");
  create_folder(parsed.out);
  const std::filesystem::path folder(parsed.out);
  fabcore::write_file_atomic((folder / "compare.csv").string(), csv);
  fabcore::write_file_atomic((folder / "vsa_regions.obj").string(), regions);
  if (!parsed.quiet) {
    out << format("%-8s %8s %14s %14s %12s %12s %12s %10s\n", "method", "patches", "hausdorff_max", "hausdorff_mean",
                  "strain_max", "strain_mean", "disks", "seconds");
    out << format("%-8s %8zu %14.4g %14.4g %12.2g %12.2g %12s %10.2f\n", "devfab", f.strips.strips.size(),
                  f.distance.hausdorff / diagonal, f.distance.mean / diagonal, f.checks.isometric_error,
                  f.checks.isometric_error, "all", ours_seconds);
    out << format("%-8s %8zu %14.4g %14.4g %12.4g %12.4g %12s %10.2f\n", "vsa", vsa.regions.size(),
                  vsa_distance.hausdorff / diagonal, vsa_distance.mean / diagonal, strain_max, strain_mean,
                  (std::to_string(disks) + " of " + std::to_string(vsa.regions.size())).c_str(), vsa_seconds);
    if (disks < vsa.regions.size())
      out << (vsa.regions.size() - disks) << " VSA regions are not disks and cannot be flattened as one piece\n";
    out << "(Hausdorff distances are fractions of the diagonal, from the repaired input; strain is the relative change of\n"
           " an edge's length when flattened: devfab's strips unfold exactly, VSA's regions are curved)\n";
    out << "wrote " << parsed.out << "/{compare.csv,vsa_regions.obj}\n";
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

int run_generate(const GenerateArguments& arguments) {
  const std::string& shape = arguments.shape;
  const std::size_t faces = arguments.faces;
  fabcore::MeshData mesh;
  if (faces > 0) mesh = make_torus_with_faces(faces);
  else if (shape == "cylinder") mesh = make_cylinder(1.0, 3.0, 48, 28);
  else if (shape == "cone") mesh = make_cone(1.5, 0.5, 3.0, 48, 30);
  else if (shape == "torus") mesh = make_torus(3.0, 1.0, 96, 32);
  else if (shape == "disk") mesh = make_disk(1.0, 20);
  else if (shape == "ellipsoid") mesh = make_ellipsoid(1.5, 1.0, 0.7, 4);
  else if (shape == "square") mesh = make_square(2.0, 40);
  else if (shape == "saddle") mesh = make_saddle(2.0, 0.5, 40);
  else if (shape == "helicoid") mesh = make_helicoid_band(1.0, 1.6, 2.0, 0.5, 9, 60);
  else if (shape == "capsule") mesh = make_capsule(1.0, 2.0, 0.1);
  else throw fabcore::InputError("unknown shape '" + shape + "' (" + internal::command_help + ")");
  fabcore::write_mesh(arguments.file, mesh);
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
         "      --reshape           then choose the rulings again on the morphed patches and morph again,\n"
         "                          kept when within emax (the thesis' final patch-shape optimisation)\n"
         "      --symmetry x|y|z    lay out one half of a mirror-symmetric mesh and mirror it\n"
         "      --max-insertions N  the iteration cap (default 80)\n"
         "      --max-seconds S     the time cap on the whole command (default none): an insertion or a\n"
         "                          refinement that would end past it is status 3; no more paths are\n"
         "                          tested for removal then\n"
         "      --threads N         threads (default: all); the result does not depend on it\n"
         "      and --paths (default 200), --alignment, --smoothing-length, --target-edge, --remesh,\n"
         "      --no-remesh, --quiet as for devfab field\n"
         "  devfab run [MESH] --out DIR [options]   the whole pipeline: the layout, every patch remeshed as a\n"
         "      strip of flat triangles, unfolded exactly, within emax of the input (Hausdorff, both ways) or\n"
         "      refused with status 3; with no MESH, the built-in ellipsoid (examples/meshes/ellipsoid.obj).\n"
         "      Writes DIR/patches.obj (strips, vt = flattening), layout.obj, preview.svg, blueprint.svg,\n"
         "      patches/patch_NNN.svg and report.json, through DIR.tmp, so that DIR is always whole\n"
         "      --emax E            fraction of the bounding-box diagonal (default 0.02)\n"
         "      --page A4|A3|letter|WxHmm   blueprint page (default A4)\n"
         "      --size MM           the real object's largest extent, in millimetres\n"
         "      --scale S           or millimetres per unit of the mesh (default: the largest that fits a page)\n"
         "      --tabs              glue tabs on one side of every seam\n"
         "      --refinements N     rounds of added rulings where strips exceed emax (default 4)\n"
         "      and every option of devfab layout\n"
         "  devfab sweep [MESH] --out DIR [--emax E,E,...] [options of devfab run]   devfab run at each\n"
         "      emax (default 0.005,0.01,0.02,0.05): DIR/sweep.csv (emax,patches,hausdorff_max,hausdorff_mean,\n"
         "      seam_length,seconds,status) and DIR/sweep.svg, the error and patches against the seconds\n"
         "  devfab compare [MESH] --out DIR [options of devfab run]   devfab run beside CGAL's Variational\n"
         "      Shape Approximation with as many proxies as devfab has strips: Hausdorff error, flattening\n"
         "      strain of each region, seconds; DIR/compare.csv and DIR/vsa_regions.obj\n"
         "  devfab generate SHAPE FILE [--faces N]   write a procedural surface: cylinder, cone, torus, disk,\n"
         "      ellipsoid, square, saddle, helicoid, capsule (--faces: a torus of about N faces, for benchmarks)\n"
         "  devfab --help | --version\n"
         "exit status: 0 success, 2 bad input or arguments, 3 numerical failure\n";
}

int devfab_main(const std::vector<std::string>& arguments, std::ostream& out, std::ostream& err) {
  try {
    using Kind = internal::Command::Kind;
    const internal::Command command = internal::parse_command(arguments);
    switch (command.kind) {
      case Kind::Usage: break;
      case Kind::Help: out << usage(); return 0;
      case Kind::Version: out << "devfab " << version() << "\n"; return 0;
      case Kind::Field: return command.field.bench ? run_bench(command.field, out) : run_field(command.field, out);
      case Kind::Layout: return run_layout(command.layout, out, err);
      case Kind::Run: return run_fabrication(command.layout, out, err);
      case Kind::Sweep: return run_sweep(command.sweep, out, err);
      case Kind::Compare: return run_compare(command.layout, out, err);
      case Kind::Generate: return run_generate(command.generate);
    }
    err << usage();
    return 2;
  } catch (const fabcore::Error& error) {
    err << "devfab: " << error.what() << "\n";
    return fabcore::exit_status(error);
  } catch (const std::exception& error) {
    err << "devfab: unexpected failure: " << error.what() << "\n";
    return 3;
  }
}

}  // namespace devfab
