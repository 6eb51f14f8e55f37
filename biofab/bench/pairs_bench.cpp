// Benchmarks of the per-step pair search on the scene sampling of fusion_pair.json at
// 2 x 5 000 and 2 x 50 000 particles (15 rest neighbours), against the search it replaced
// in the same run:
//   Pairs/kdtree_all/N   one fabcore::KdTree over all particles, a radius search per particle
//                        at the largest range, every pair kept (the former search)
//   Pairs/solid/N        the cell grids, pairs between spheroids within the Lennard-Jones
//                        cutoff only (what the solid's step uses)
//   Pairs/fluid/N        the cell grids, pairs within a spheroid where the kernels end and
//                        between spheroids within the largest support (the fluid's step)
// `pairs` counts the pairs kept per particle; one thread, so the figures compare the work.
#include "biofab/scene.h"
#include "biofab/simulation.h"
#include "particles/neighbours_internal.h"

#include "fabcore/kd_tree.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <map>
#include <string>
#include <vector>

namespace {

struct Sampling {
  biofab::ParticleSystem particles;
  std::vector<double> supports;
  double largest_support = 0.0;
  double cutoff = 0.0;
};

const Sampling& sampling(int per_spheroid) {
  static std::map<int, Sampling> cache;
  auto found = cache.find(per_spheroid);
  if (found != cache.end()) return found->second;
  const std::string count = std::to_string(per_spheroid);
  const biofab::Scene scene = biofab::parse_scene(
      R"({"model": "solid", "neighbours": 15,
          "spheroids": [{"center": [-1, 0, 0], "radius": 1, "particles": )" + count + R"(},
                        {"center": [1, 0, 0], "radius": 1, "particles": )" + count + R"(}],
          "interactions": {"lennard_jones": true, "attraction": {"strength": 0.3}, "adhesion": true}})",
      "pairs benchmark scene");
  Sampling result;
  result.particles = biofab::build_particles(scene);
  const biofab::Simulation simulation(result.particles, scene.engine);
  result.supports = simulation.support_radii();
  result.largest_support = *std::max_element(result.supports.begin(), result.supports.end());
  result.cutoff = scene.engine.interactions.lennard_jones->cutoff;
  return cache.emplace(per_spheroid, std::move(result)).first->second;
}

void report(benchmark::State& state, std::size_t pairs, std::size_t particles) {
  state.counters["pairs"] = static_cast<double>(pairs) / static_cast<double>(particles);
  state.counters["particles/s"] =
      benchmark::Counter(static_cast<double>(particles), benchmark::Counter::kIsIterationInvariantRate);
}

void kdtree_all(benchmark::State& state) {
  const Sampling& s = sampling(static_cast<int>(state.range(0)));
  const auto& x = s.particles.positions;
  std::size_t pairs = 0;
  std::vector<fabcore::Neighbour> found;
  for (auto _ : state) {
    const fabcore::KdTree tree(x);
    pairs = 0;
    for (const Eigen::Vector3d& point : x) {
      tree.radius_search(point, s.cutoff, found);
      pairs += found.size() - 1;
    }
    benchmark::DoNotOptimize(pairs);
  }
  report(state, pairs, x.size());
}

// The cell-grid search as the solid (same_radius 0, pairs between spheroids within the
// cutoff) or the fluid (within a spheroid where the kernels end, between them within the
// largest support) calls it.
void grid(benchmark::State& state, bool fluid) {
  const Sampling& s = sampling(static_cast<int>(state.range(0)));
  const biofab::ParticleSystem& p = s.particles;
  const double same = fluid ? s.largest_support : 0.0, cross = fluid ? s.largest_support : s.cutoff;
  std::size_t pairs = 0;
  for (auto _ : state) {
    const auto table = biofab::detail::find_pairs(p.positions, p.spheroid, p.num_spheroids(), same, cross, 1,
                                                  fluid ? &s.supports : nullptr, biofab::detail::SameRule::MeanSupport);
    pairs = table.indices.size();
    benchmark::DoNotOptimize(pairs);
  }
  report(state, pairs, p.size());
}

void solid(benchmark::State& state) { grid(state, false); }
void fluid(benchmark::State& state) { grid(state, true); }

BENCHMARK(kdtree_all)->Name("Pairs/kdtree_all")->Arg(5000)->Arg(50000)->Unit(benchmark::kMillisecond);
BENCHMARK(solid)->Name("Pairs/solid")->Arg(5000)->Arg(50000)->Unit(benchmark::kMillisecond);
BENCHMARK(fluid)->Name("Pairs/fluid")->Arg(5000)->Arg(50000)->Unit(benchmark::kMillisecond);

}  // namespace
