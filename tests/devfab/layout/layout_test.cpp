// The layout loop on procedural surfaces with known answers: developable surfaces and a
// ruled helicoid band end as one or two patches, a plane as one, closed surfaces as disks
// of at most six sides within emax; T-junctions never add patches; the cap is reported; the
// result does not depend on the thread count.
#include "devfab/layout.h"
#include "devfab_test_support.h"

#include "fabcore/error.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <memory>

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
  run->candidates = devfab::trace_candidates(*run->graph, paths, 4.0 * run->surface.bounding_box_diagonal());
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

}  // namespace
