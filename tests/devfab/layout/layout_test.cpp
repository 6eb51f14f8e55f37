// The layout loop on procedural surfaces with known answers: developable surfaces and a
// ruled helicoid band end as one or two patches, a plane as one, closed surfaces as disks
// of at most six sides within emax; T-junctions never add patches; the cap is reported; the
// result does not depend on the thread count.
#include "devfab/layout.h"
#include "devfab_test_support.h"

#include "fabcore/error.h"
#include "fabcore/kd_tree.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <set>

namespace {

struct Run {
  devfab::TriangleSurface surface;
  devfab::Curvature curvature;
  devfab::CrossField field;
  std::unique_ptr<devfab::FieldGraph> graph;
  std::vector<devfab::TracedPath> candidates;
  devfab::Layout layout;
};

std::unique_ptr<Run> run_layout(const fabcore::MeshData& mesh, const devfab::LayoutOptions& options,
                                std::size_t paths = 120) {
  auto run = std::make_unique<Run>();
  devfab::PrepareOptions prepare;
  prepare.allow_remesh = false;
  run->surface = devfab::prepare_surface(mesh, "test", prepare);
  run->curvature = devfab::compute_curvature(run->surface);
  run->field = devfab::compute_cross_field(run->surface, run->curvature);
  run->graph = std::make_unique<devfab::FieldGraph>(run->surface, run->field);
  // As devfab layout does: the traced candidates, filtered.
  run->candidates = devfab::filter_candidates(
      *run->graph, devfab::trace_candidates(*run->graph, paths, 4.0 * run->surface.bounding_box_diagonal()));
  run->layout = devfab::build_layout(run->surface, run->curvature, *run->graph, run->candidates, options);
  return run;
}

devfab::LayoutOptions with_emax(double emax) {
  devfab::LayoutOptions options;
  options.emax = emax;
  return options;
}

// What every delivered layout guarantees: each patch a disk (one boundary loop, Euler
// characteristic 1) with at most max_arcs sides, flattening without overlap, and no vertex
// of the morph moved by more than emax.
void expect_viable(const Run& run, const devfab::LayoutOptions& options) {
  const devfab::LayoutEvaluation& result = run.layout.result;
  ASSERT_TRUE(result.viable);
  ASSERT_EQ(result.reports.size(), result.patches.patches.size());
  const double limit = options.emax * run.surface.bounding_box_diagonal();
  for (std::size_t p = 0; p < result.reports.size(); ++p) {
    const devfab::Patch& patch = result.patches.patches[p];
    EXPECT_EQ(patch.boundary_loops.size(), 1u) << p;
    EXPECT_EQ(patch.euler_characteristic, 1) << p;
    EXPECT_LE(patch.arcs, options.max_arcs) << p;
    ASSERT_NE(result.models[p], nullptr) << p;
    EXPECT_TRUE(result.models[p]->simple) << p;
    EXPECT_LE(result.morph.patch_displacement[p], limit) << p;
  }
  EXPECT_LE(result.max_displacement, options.emax);
}

TEST(DevfabLayout, DevelopableAndRuledSurfacesEndAsOneOrTwoPatches) {
  const devfab::LayoutOptions options = with_emax(0.01);
  const fabcore::MeshData meshes[] = {devfab::make_cylinder(1.0, 3.0, 40, 24), devfab::make_cone(1.5, 0.5, 3.0, 40, 24),
                                      devfab::make_helicoid_band(1.0, 1.6, 2.0, 0.5, 9, 60)};
  for (const auto& mesh : meshes) {
    const auto run = run_layout(mesh, options);
    expect_viable(*run, options);
    EXPECT_GE(run->layout.result.reports.size(), 1u);
    EXPECT_LE(run->layout.result.reports.size(), 2u);
  }
}

TEST(DevfabLayout, PlaneStaysOnePatch) {
  const devfab::LayoutOptions options = with_emax(0.01);
  const auto run = run_layout(devfab::make_square(2.0, 20), options);
  expect_viable(*run, options);
  EXPECT_EQ(run->layout.result.reports.size(), 1u);
  EXPECT_TRUE(run->layout.inserted.empty());
  EXPECT_EQ(run->layout.result.patches.patches[0].arcs, 4u);
}

// A cube's creases are its feature lines and in every layout: its six faces are flat
// squares, so the first evaluation is viable, with no path inserted.
TEST(DevfabLayout, CubeEndsAsItsSixFaces) {
  fabcore::MeshData cube;
  for (int i = 0; i < 8; ++i) cube.positions.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  const devfab::Index quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  cube.face_offsets.push_back(0);
  for (const auto& q : quads) {
    cube.face_vertices.insert(cube.face_vertices.end(), q, q + 4);
    cube.face_offsets.push_back(static_cast<devfab::Index>(cube.face_vertices.size()));
  }
  devfab::PrepareOptions prepare;
  prepare.target_edge_fraction = 0.04;
  const devfab::TriangleSurface surface = devfab::prepare_surface(cube, "cube", prepare);
  const devfab::Curvature curvature = devfab::compute_curvature(surface);
  const devfab::CrossField field = devfab::compute_cross_field(surface, curvature);
  const devfab::FieldGraph graph(surface, field);
  devfab::LayoutOptions options = with_emax(0.01);
  options.features = devfab::feature_lines(surface, prepare);
  ASSERT_EQ(options.features.size(), 12u);
  const auto candidates =
      devfab::filter_candidates(graph, devfab::trace_candidates(graph, 60, 4.0 * surface.bounding_box_diagonal()));
  const devfab::Layout layout = devfab::build_layout(surface, curvature, graph, candidates, options);
  ASSERT_TRUE(layout.result.viable);
  EXPECT_EQ(layout.features, 12u);
  EXPECT_TRUE(layout.inserted.empty());
  EXPECT_EQ(layout.evaluations, 1u);
  ASSERT_EQ(layout.result.reports.size(), 6u);
  for (const auto& report : layout.result.reports) {
    EXPECT_TRUE(report.disk);
    EXPECT_EQ(report.arcs, 4u);
    EXPECT_LE(report.max_displacement, options.emax);
  }
}

TEST(DevfabLayout, ClosedSurfacesEndAsSmallDisks) {
  const devfab::LayoutOptions options = with_emax(0.02);
  const fabcore::MeshData meshes[] = {devfab::make_torus(3.0, 1.0, 64, 20), devfab::make_capsule(1.0, 2.0, 0.15)};
  for (const auto& mesh : meshes) {
    const auto run = run_layout(mesh, options);
    expect_viable(*run, options);
    // A closed surface is no disk: it takes paths, and more than one patch.
    EXPECT_GE(run->layout.result.reports.size(), 2u);
  }
}

// --max-arcs is a bound every delivered patch keeps, and a layout that cannot keep it is
// refused: at 4 the capsule's patches have at most 4 sides; at 3 the loop finds no layout of
// a torus within 10 insertions and says which patch has more sides.
TEST(DevfabLayout, MaxArcsBoundsEveryPatch) {
  devfab::LayoutOptions options = with_emax(0.02);
  options.max_arcs = 4;
  const auto run = run_layout(devfab::make_capsule(1.0, 2.0, 0.15), options);
  expect_viable(*run, options);
  options.max_arcs = 3;
  options.max_insertions = 10;
  try {
    run_layout(devfab::make_torus(3.0, 1.0, 64, 20), options);
    FAIL() << "a torus laid out in patches of at most 3 sides";
  } catch (const fabcore::NumericalError& error) {
    EXPECT_NE(std::string(error.what()).find("more than 3"), std::string::npos) << error.what();
  }
}

TEST(DevfabLayout, TJunctionsNeverGiveMorePatches) {
  devfab::LayoutOptions conforming = with_emax(0.02);
  devfab::LayoutOptions tjunctions = conforming;
  tjunctions.tjunctions = true;
  const fabcore::MeshData mesh = devfab::make_capsule(1.0, 2.0, 0.15);
  const auto plain = run_layout(mesh, conforming);
  const auto with = run_layout(mesh, tjunctions);
  expect_viable(*with, tjunctions);
  EXPECT_LE(with->layout.result.reports.size(), plain->layout.result.reports.size());
  // The arc removals start from the conforming layout, so they see the same paths.
  EXPECT_EQ(with->layout.inserted, plain->layout.inserted);
}

// A trial (what a removal asks) stops at a patch that fails before the morph; it must judge
// every layout as the full evaluation does. The layouts: the loop's paths with one of them
// left out, and with one of the paths it removed put back.
TEST(DevfabLayout, ATrialJudgesEveryLayoutAsTheFullEvaluation) {
  const devfab::LayoutOptions options = with_emax(0.02);
  const auto run = run_layout(devfab::make_capsule(1.0, 2.0, 0.15), options);
  const std::vector<devfab::SurfaceCurve> curves = devfab::path_curves(run->surface, run->candidates);
  auto curves_of = [&](const std::vector<devfab::Index>& ids) {
    std::vector<devfab::SurfaceCurve> chosen;
    for (devfab::Index id : ids)
      if (id < curves.size()) chosen.push_back(curves[id]);
    return chosen;
  };
  std::vector<std::vector<devfab::Index>> layouts;
  const std::vector<devfab::Index>& kept = run->layout.inserted;
  for (std::size_t k = 0; k < kept.size(); ++k) {
    layouts.push_back(kept);
    layouts.back().erase(layouts.back().begin() + static_cast<long>(k));
  }
  for (devfab::Index id : run->layout.removed) {
    layouts.push_back(kept);
    layouts.back().push_back(id);
  }
  devfab::LayoutEvaluator evaluator(run->surface, run->curvature, options);
  std::size_t failing_before_the_morph = 0, viable = 0;
  for (const auto& ids : layouts) {
    const devfab::LayoutEvaluation full = evaluator.evaluate(curves_of(ids));
    const devfab::LayoutEvaluation trial = evaluator.evaluate(curves_of(ids), true);
    EXPECT_EQ(trial.viable, full.viable) << ids.size() << " paths";
    bool early = false;
    for (std::size_t p = 0; p < full.reports.size(); ++p)
      early = early || (!full.reports[p].failure.empty() && full.reports[p].failure.find("morph") == std::string::npos);
    failing_before_the_morph += early ? 1 : 0;
    viable += full.viable ? 1 : 0;
    if (trial.viable) {
      // A viable trial is the full evaluation: the same morph.
      ASSERT_EQ(trial.morph.positions.size(), full.morph.positions.size());
      EXPECT_EQ(trial.max_displacement, full.max_displacement);
    }
  }
  std::printf("%zu layouts, %zu failing before the morph, %zu viable\n", layouts.size(), failing_before_the_morph, viable);
  EXPECT_GT(failing_before_the_morph, 0u);
}

// The final patch-shape optimisation (thesis 4.2.5, figure 4.15) on a closed surface of
// positive curvature, where no ruling family fits without a morph: the reshaped layout keeps
// every guarantee (its second morph within emax of the input), each model's targets are the
// input's vertices and its rulings are new ones.
TEST(DevfabLayout, ReshapedLayoutKeepsItsGuaranteesAndTargetsTheInput) {
  devfab::LayoutOptions options = with_emax(0.02);
  options.reshape = true;
  const auto run = run_layout(devfab::make_ellipsoid(1.5, 1.0, 0.7, 4), options);
  options.reshape = false;
  const auto plain = run_layout(devfab::make_ellipsoid(1.5, 1.0, 0.7, 4), options);
  const devfab::Layout& layout = run->layout;
  ASSERT_TRUE(layout.reshaped);
  EXPECT_FALSE(plain->layout.reshaped);
  expect_viable(*run, options);
  const devfab::LayoutEvaluation& result = layout.result;
  std::printf("largest displacement: first morph %.5f, reshaped %.5f of the diagonal\n", result.max_displacement,
              layout.reshape_displacement);
  EXPECT_GT(layout.reshape_displacement, 0.0);
  EXPECT_LE(layout.reshape_displacement, options.emax);
  // The same loop, and so the same patches and first morph, with and without the reshape.
  ASSERT_EQ(result.patches.patches.size(), plain->layout.result.patches.patches.size());
  EXPECT_EQ(result.max_displacement, plain->layout.result.max_displacement);
  std::size_t changed = 0;
  for (std::size_t p = 0; p < result.patches.patches.size(); ++p) {
    const devfab::Patch& patch = result.patches.patches[p];
    const devfab::PatchModel& model = *result.models[p];
    for (std::size_t v = 0; v < patch.vertex_origin.size(); ++v)
      ASSERT_EQ(model.positions[v], result.embedding.surface.positions[patch.vertex_origin[v]]) << p << " " << v;
    changed += model.positions.size() != plain->layout.result.models[p]->positions.size() ? 1 : 0;
  }
  EXPECT_GT(changed, 0u);  // rulings chosen on the morphed patches split other edges
  // The reshape keeps the bounds the layout is judged by: with every face held within a
  // tenth of the second morph's displacement it is refused and the layout left as it was;
  // held within emax it is made.
  devfab::LayoutOptions held = options;
  held.tight_faces.assign(run->surface.num_faces(), 1);
  held.tight_emax = 0.1 * layout.reshape_displacement;
  devfab::LayoutEvaluator evaluator(run->surface, run->curvature, held);
  devfab::LayoutEvaluation first = plain->layout.result;
  EXPECT_LT(evaluator.reshape(first), 0.0);
  EXPECT_EQ(first.models, plain->layout.result.models);
  held.tight_emax = options.emax;
  devfab::LayoutEvaluator loose(run->surface, run->curvature, held);
  EXPECT_EQ(loose.reshape(first), layout.reshape_displacement);
}

// Resuming (what devfab run does when strips miss emax): a patch over a face marked tight is
// judged against the tighter bound and only it; the loop resumed from a viable layout's own
// paths inserts nothing (and keeps a subset of them); resumed with one patch's faces held at a fraction of the
// displacement it had, it inserts paths until every patch over them is within that bound.
TEST(DevfabLayout, ResumedLoopHoldsTheMarkedPatchesWithinTheTighterBound) {
  devfab::LayoutOptions options = with_emax(0.02);
  const auto run = run_layout(devfab::make_capsule(1.0, 2.0, 0.15), options);
  expect_viable(*run, options);
  const devfab::LayoutEvaluation& viable = run->layout.result;
  // The patch that moves most, and the faces of the surface under it.
  std::size_t worst = 0;
  for (std::size_t p = 0; p < viable.reports.size(); ++p)
    if (viable.reports[p].max_displacement > viable.reports[worst].max_displacement) worst = p;
  const double moved = viable.reports[worst].max_displacement;
  ASSERT_GT(moved, 0.0);
  std::vector<std::uint8_t> tight(run->surface.num_faces(), 0);
  for (devfab::Index f : viable.patches.patches[worst].faces) tight[viable.embedding.face_origin[f]] = 1;

  const std::vector<devfab::SurfaceCurve> curves = devfab::path_curves(run->surface, run->layout.paths);
  std::vector<devfab::SurfaceCurve> kept;
  for (devfab::Index id : run->layout.inserted) kept.push_back(curves[id]);
  devfab::LayoutOptions held = options;
  held.tight_faces = tight;
  held.tight_emax = 0.5 * moved;
  devfab::LayoutEvaluator evaluator(run->surface, run->curvature, held);
  const devfab::LayoutEvaluation judged = evaluator.evaluate(kept);
  ASSERT_EQ(judged.reports.size(), viable.reports.size());
  EXPECT_FALSE(judged.viable);
  for (std::size_t p = 0; p < judged.reports.size(); ++p) {
    bool over_tight = false;
    for (devfab::Index f : judged.patches.patches[p].faces) over_tight = over_tight || tight[judged.embedding.face_origin[f]];
    const bool within = judged.reports[p].max_displacement <= (over_tight ? held.tight_emax : options.emax);
    EXPECT_EQ(judged.reports[p].viable, within) << p << ": " << judged.reports[p].failure;
    if (!within) {
      EXPECT_NE(judged.reports[p].failure.find("tighter bound"), std::string::npos) << judged.reports[p].failure;
    }
  }

  devfab::LayoutOptions resume = options;
  resume.start_paths = run->layout.inserted;
  const devfab::Layout same = devfab::build_layout(run->surface, run->curvature, *run->graph, run->layout.paths, resume);
  // Nothing to insert; the removals, now all tested with the final paths, may drop more.
  EXPECT_TRUE(same.result.viable);
  EXPECT_EQ(same.insertions, 0u);
  for (devfab::Index id : same.inserted)
    EXPECT_NE(std::find(run->layout.inserted.begin(), run->layout.inserted.end(), id), run->layout.inserted.end()) << id;

  resume.tight_faces = tight;
  resume.tight_emax = 0.5 * moved;
  const devfab::Layout tighter = devfab::build_layout(run->surface, run->curvature, *run->graph, run->layout.paths, resume);
  ASSERT_TRUE(tighter.result.viable);
  EXPECT_GT(tighter.insertions, 0u);
  for (std::size_t p = 0; p < tighter.result.reports.size(); ++p) {
    bool over_tight = false;
    for (devfab::Index f : tighter.result.patches.patches[p].faces)
      over_tight = over_tight || tight[tighter.result.embedding.face_origin[f]];
    EXPECT_LE(tighter.result.reports[p].max_displacement, over_tight ? resume.tight_emax : options.emax) << p;
  }
}

// Past the time cap no more paths are tested for removal: a loop resumed from the paths it
// kept and those it removed, with a cap already spent, keeps them all (the layout is viable
// with them); without the cap it removes some of them again. The cap is spent as well when
// it counts from an hour ago, or when the caller keeps all of it for after the loop.
TEST(DevfabLayout, TimeCapStopsTheRemovalsWithAViableLayout) {
  devfab::LayoutOptions options = with_emax(0.02);
  const auto run = run_layout(devfab::make_capsule(1.0, 2.0, 0.15), options);
  ASSERT_FALSE(run->layout.removed.empty());
  std::vector<devfab::Index> all = run->layout.inserted;
  all.insert(all.end(), run->layout.removed.begin(), run->layout.removed.end());
  devfab::LayoutOptions resume = options;
  resume.start_paths = all;
  const devfab::Layout free = devfab::build_layout(run->surface, run->curvature, *run->graph, run->layout.paths, resume);
  EXPECT_FALSE(free.removals_stopped);
  EXPECT_LT(free.inserted.size(), all.size());
  resume.max_seconds = 1e-9;
  const devfab::Layout capped = devfab::build_layout(run->surface, run->curvature, *run->graph, run->layout.paths, resume);
  EXPECT_TRUE(capped.removals_stopped);
  EXPECT_TRUE(capped.result.viable);
  EXPECT_EQ(capped.insertions, 0u);
  EXPECT_EQ(capped.inserted, all);
  EXPECT_TRUE(capped.removed.empty());

  resume.max_seconds = 600.0;
  resume.time_origin = fabcore::Clock::now() - std::chrono::hours(1);
  const devfab::Layout late = devfab::build_layout(run->surface, run->curvature, *run->graph, run->layout.paths, resume);
  EXPECT_TRUE(late.removals_stopped);
  EXPECT_EQ(late.inserted, all);
  resume.time_origin = fabcore::Clock::now();
  resume.reserve_seconds = 600.0;
  const devfab::Layout reserved =
      devfab::build_layout(run->surface, run->curvature, *run->graph, run->layout.paths, resume);
  EXPECT_TRUE(reserved.removals_stopped);
  EXPECT_EQ(reserved.inserted, all);
  resume.reserve_seconds = 0.0;
  const devfab::Layout in_time = devfab::build_layout(run->surface, run->curvature, *run->graph, run->layout.paths, resume);
  EXPECT_FALSE(in_time.removals_stopped);
  EXPECT_EQ(in_time.inserted, free.inserted);
}

TEST(DevfabLayout, IterationCapIsReported) {
  devfab::LayoutOptions options = with_emax(0.005);
  options.max_insertions = 1;
  try {
    run_layout(devfab::make_torus(3.0, 1.0, 64, 20), options);
    FAIL() << "a torus is not laid out within 0.5 % by one path";
  } catch (const fabcore::NumericalError& error) {
    EXPECT_NE(std::string(error.what()).find("cap of 1 path insertions"), std::string::npos) << error.what();
  }
}

TEST(DevfabLayout, ResultDoesNotDependOnTheThreadCount) {
  const devfab::LayoutOptions options = with_emax(0.02);
  const fabcore::MeshData mesh = devfab::make_torus(3.0, 1.0, 64, 20);
  const int previous = omp_get_max_threads();
  omp_set_num_threads(1);
  const auto one = run_layout(mesh, options);
  omp_set_num_threads(2);
  const auto two = run_layout(mesh, options);
  omp_set_num_threads(previous);
  EXPECT_EQ(one->layout.inserted, two->layout.inserted);
  EXPECT_EQ(one->layout.removed, two->layout.removed);
  EXPECT_EQ(one->layout.evaluations, two->layout.evaluations);
  const auto& a = one->layout.result;
  const auto& b = two->layout.result;
  ASSERT_EQ(a.reports.size(), b.reports.size());
  EXPECT_EQ(a.embedding.surface.positions, b.embedding.surface.positions);
  EXPECT_EQ(a.patches.face_patch, b.patches.face_patch);
  for (std::size_t p = 0; p < a.reports.size(); ++p) {
    EXPECT_EQ(a.morph.positions[p], b.morph.positions[p]) << p;
    EXPECT_EQ(a.reports[p].ruling_family, b.reports[p].ruling_family) << p;
  }
}

// A torus is mirror-symmetric in x = 0: laid out with symmetry, its layout is its own mirror
// image within 1e-6 (each refined vertex has its image among the vertices, each patch's
// vertices are another patch's images), and so is its morph (each model vertex, the rulings'
// splits included, has its image in the image patch's model, and they are morphed to each
// other's images), and it is viable.
TEST(DevfabLayout, SymmetricInputGivesASymmetricLayout) {
  const devfab::LayoutOptions options = with_emax(0.02);
  devfab::PrepareOptions prepare;
  prepare.allow_remesh = false;
  const devfab::TriangleSurface full = devfab::prepare_surface(devfab::make_torus(3.0, 1.0, 64, 20), "torus", prepare);
  const devfab::TriangleSurface half = devfab::clip_surface(full, 0, 0.0, "torus");
  for (const auto& p : half.positions) EXPECT_LE(p.x(), 0.0);
  const devfab::Curvature curvature = devfab::compute_curvature(half);
  const devfab::CrossField field = devfab::compute_cross_field(half, curvature);
  const devfab::FieldGraph graph(half, field);
  const auto candidates =
      devfab::filter_candidates(graph, devfab::trace_candidates(graph, 120, 4.0 * half.bounding_box_diagonal()));
  devfab::LayoutOptions half_options = options;
  half_options.diagonal = full.bounding_box_diagonal();
  const devfab::Layout layout = devfab::build_layout(half, curvature, graph, candidates, half_options);
  const devfab::MirroredLayout mirrored = devfab::mirror_layout(half, curvature, layout, 0, 0.0, half_options);
  const devfab::LayoutEvaluation& result = mirrored.layout.result;
  ASSERT_TRUE(result.viable);
  EXPECT_GE(mirrored.plane_arcs, 2u);  // the plane crosses the tube twice
  EXPECT_GE(mirrored.merged, 1u);      // so that some patch is its own image
  auto mirror = [](const Eigen::Vector3d& p) { return Eigen::Vector3d(-p.x(), p.y(), p.z()); };
  // The nearest of `points` to the image of each of `of`, and how far the farthest is.
  auto images = [&](const std::vector<Eigen::Vector3d>& of, const std::vector<Eigen::Vector3d>& points, double& farthest) {
    const fabcore::KdTree tree(points);
    std::vector<devfab::Index> result(of.size());
    for (std::size_t v = 0; v < of.size(); ++v) {
      const auto nearest = tree.knn(mirror(of[v]), 1);
      result[v] = nearest.front().index;
      farthest = std::max(farthest, std::sqrt(nearest.front().squared_distance));
    }
    return result;
  };
  const auto& positions = result.embedding.surface.positions;
  double surface_asymmetry = 0.0;
  const std::vector<devfab::Index> image = images(positions, positions, surface_asymmetry);
  EXPECT_LE(surface_asymmetry, 1e-6);
  std::vector<std::set<devfab::Index>> patch_vertices(result.patches.patches.size());
  for (std::size_t p = 0; p < result.patches.patches.size(); ++p)
    for (devfab::Index v : result.patches.patches[p].vertex_origin) patch_vertices[p].insert(v);
  std::size_t unmatched_patches = 0, self_images = 0;
  double model_asymmetry = 0.0, morph_asymmetry = 0.0;
  std::size_t compared = 0;
  for (std::size_t p = 0; p < patch_vertices.size(); ++p) {
    std::set<devfab::Index> vertex_images;
    for (devfab::Index v : patch_vertices[p]) vertex_images.insert(image[v]);
    const auto found = std::find(patch_vertices.begin(), patch_vertices.end(), vertex_images);
    if (found == patch_vertices.end()) {
      ++unmatched_patches;
      continue;
    }
    const std::size_t q = static_cast<std::size_t>(found - patch_vertices.begin());
    self_images += q == p ? 1 : 0;
    ASSERT_NE(result.models[p], nullptr);
    ASSERT_NE(result.models[q], nullptr);
    const devfab::PatchModel& model = *result.models[p];
    EXPECT_EQ(model.rulings.size(), result.models[q]->rulings.size()) << p;
    // A vertex where the patch's boundary meets itself has several copies at one position;
    // its image is the nearest copy at the image position.
    const fabcore::KdTree tree(result.models[q]->positions);
    for (std::size_t w = 0; w < model.positions.size(); ++w) {
      const std::vector<fabcore::Neighbour> nearest = tree.knn(mirror(model.positions[w]), 8);
      model_asymmetry = std::max(model_asymmetry, std::sqrt(nearest.front().squared_distance));
      double closest = std::numeric_limits<double>::infinity();
      for (const fabcore::Neighbour& n : nearest)
        if (n.squared_distance <= nearest.front().squared_distance + 1e-18)
          closest = std::min(closest, (mirror(result.morph.positions[p][w]) - result.morph.positions[q][n.index]).norm());
      morph_asymmetry = std::max(morph_asymmetry, closest);
      ++compared;
    }
  }
  EXPECT_EQ(unmatched_patches, 0u);
  EXPECT_GE(self_images, 1u);
  EXPECT_LE(model_asymmetry, 1e-6);
  EXPECT_GT(compared, positions.size());
  EXPECT_LE(morph_asymmetry, 1e-6);
  EXPECT_LE(result.max_displacement, options.emax);
}

}  // namespace
