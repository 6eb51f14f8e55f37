// The curvature, the cross-field, its singularities, the traced and the smoothed paths are
// the same bit for bit whether they are computed with one OpenMP thread or with two: every
// parallel loop writes its own slots and the results are merged in a fixed order.
#include "devfab/paths.h"
#include "devfab_test_support.h"

#include <gtest/gtest.h>
#include <omp.h>

namespace {

struct Outcome {
  devfab_test::Pipeline pipeline;
  std::vector<devfab::TracedPath> paths;
  std::vector<std::vector<Eigen::Vector3d>> smoothed;
};

Outcome run_with_threads(const fabcore::MeshData& mesh, int threads, std::size_t path_count) {
  const int previous = omp_get_max_threads();
  const int previous_dynamic = omp_get_dynamic();
  omp_set_dynamic(0);
  omp_set_num_threads(threads);
  Outcome outcome;
  int used = 0;
#pragma omp parallel
  {
#pragma omp single
    used = omp_get_num_threads();
  }
  outcome.pipeline = devfab_test::run_pipeline(mesh);
  const devfab::FieldGraph graph(outcome.pipeline.surface, outcome.pipeline.field);
  outcome.paths =
      devfab::trace_candidates(graph, path_count, 4.0 * outcome.pipeline.surface.bounding_box_diagonal());
  const devfab::SurfaceProjector projector(outcome.pipeline.surface);
  outcome.smoothed = devfab::smooth_paths(outcome.pipeline.surface, projector, outcome.paths);
  omp_set_num_threads(previous);
  omp_set_dynamic(previous_dynamic);
  EXPECT_EQ(used, threads) << "the parallel regions did not get the requested thread count";
  return outcome;
}

// Exact comparison: == on doubles, no tolerance.
void expect_identical(const Outcome& one, const Outcome& two) {
  const devfab::Curvature& c1 = one.pipeline.curvature;
  const devfab::Curvature& c2 = two.pipeline.curvature;
  ASSERT_EQ(c1.face_anisotropy.size(), c2.face_anisotropy.size());
  std::size_t curvature_differences = 0;
  for (std::size_t f = 0; f < c1.face_anisotropy.size(); ++f)
    if (c1.face_anisotropy[f] != c2.face_anisotropy[f] || c1.face_major_direction[f] != c2.face_major_direction[f] ||
        c1.face_major_curvature[f] != c2.face_major_curvature[f])
      ++curvature_differences;
  EXPECT_EQ(curvature_differences, 0u);

  const devfab::CrossField& f1 = one.pipeline.field;
  const devfab::CrossField& f2 = two.pipeline.field;
  ASSERT_EQ(f1.face_direction.size(), f2.face_direction.size());
  std::size_t face_differences = 0, vertex_differences = 0;
  for (std::size_t f = 0; f < f1.face_direction.size(); ++f)
    if (f1.face_direction[f] != f2.face_direction[f]) ++face_differences;
  for (std::size_t v = 0; v < f1.vertex_direction.size(); ++v)
    if (f1.vertex_direction[v] != f2.vertex_direction[v]) ++vertex_differences;
  EXPECT_EQ(face_differences, 0u);
  EXPECT_EQ(vertex_differences, 0u);

  ASSERT_EQ(f1.singularities.size(), f2.singularities.size());
  for (std::size_t i = 0; i < f1.singularities.size(); ++i) {
    EXPECT_EQ(f1.singularities[i].vertex, f2.singularities[i].vertex);
    EXPECT_EQ(f1.singularities[i].index, f2.singularities[i].index);
  }

  ASSERT_EQ(one.paths.size(), two.paths.size());
  for (std::size_t i = 0; i < one.paths.size(); ++i) {
    EXPECT_EQ(one.paths[i].nodes, two.paths[i].nodes) << "path " << i;
    EXPECT_EQ(one.paths[i].cost, two.paths[i].cost) << "path " << i;
    EXPECT_EQ(one.paths[i].loop, two.paths[i].loop) << "path " << i;
  }
  ASSERT_EQ(one.smoothed.size(), two.smoothed.size());
  for (std::size_t i = 0; i < one.smoothed.size(); ++i) EXPECT_EQ(one.smoothed[i], two.smoothed[i]) << "path " << i;
}

TEST(DevfabThreads, ClosedSurfaceWithSingularitiesIsThreadIndependent) {
  const fabcore::MeshData mesh = devfab::make_ellipsoid(1.5, 1.0, 0.7, 3);
  const Outcome one = run_with_threads(mesh, 1, 64);
  const Outcome two = run_with_threads(mesh, 2, 64);
  // The comparison means something only with singularities and paths to compare.
  EXPECT_EQ(one.pipeline.field.index_sum(), 8);
  EXPECT_GE(one.paths.size(), 32u);
  expect_identical(one, two);
}

TEST(DevfabThreads, SurfaceWithBoundaryIsThreadIndependent) {
  const fabcore::MeshData mesh = devfab::make_cone(1.5, 0.5, 3.0, 32, 20);
  const Outcome one = run_with_threads(mesh, 1, 64);
  const Outcome two = run_with_threads(mesh, 2, 64);
  std::size_t loops = 0, border_paths = 0;
  for (const auto& path : one.paths) (path.loop ? loops : border_paths) += 1;
  EXPECT_GT(loops, 0u);
  EXPECT_GT(border_paths, 0u);
  expect_identical(one, two);
}

}  // namespace
