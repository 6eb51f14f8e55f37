// Benchmarks of the surface stage (surfaces.h) beside the engine, per frame, on the thesis
// fusion pair (two solid spheroids of radius 1, 0.1 apart, Lennard-Jones, attraction and
// adhesion), at 2 x 10 000 and 2 x 100 000 particles:
//   Surface/engine/N             one frame of the engine (dt 0.01): the baseline
//   Surface/advect/N/V           one frame of mode advect: velocity grid, advection, meshing,
//                                and the direct surface its drift is measured against
//   Surface/particles/N/V        one frame of mode particles: the direct surface and its meshing
// N particles per spheroid, V voxels per spheroid diameter. Each surface iteration moves the
// particles by one engine frame first (outside the timing), so the advection has work to do.
#include "biofab/scene.h"
#include "biofab/simulation.h"
#include "biofab/surfaces.h"

#include <benchmark/benchmark.h>

#include <string>

namespace {

biofab::Scene fusion_scene(long particles, const std::string& mode, long voxels) {
  return biofab::parse_scene(R"({"model": "solid",
    "material": {"young_modulus": 1, "poisson_ratio": 0.45, "volume_constant": 1.4, "plastic_limit": 0.1},
    "spheroids": [{"center": [-1.05, 0, 0], "radius": 1, "particles": )" + std::to_string(particles) + R"(},
                  {"center": [1.05, 0, 0], "radius": 1, "particles": )" + std::to_string(particles) + R"(}],
    "interactions": {"lennard_jones": true, "attraction": true, "adhesion": true},
    "medium": {"damping": 0.01}, "time": {"dt": 0.01, "frames": 10},
    "output": {"surface": {"mode": ")" + mode + R"(", "voxels_per_diameter": )" + std::to_string(voxels) + R"(}}})",
                             "surface benchmark scene");
}

void engine(benchmark::State& state) {
  const biofab::Scene scene = fusion_scene(state.range(0), "advect", 32);
  biofab::Simulation simulation(biofab::build_particles(scene), scene.engine);
  for (auto _ : state) simulation.step(0.01);
  state.counters["particles"] = static_cast<double>(simulation.particles().size());
}

void surfaces(benchmark::State& state, const std::string& mode) {
  const biofab::Scene scene = fusion_scene(state.range(0), mode, state.range(1));
  biofab::Simulation simulation(biofab::build_particles(scene), scene.engine);
  biofab::SurfaceTracker tracker(scene, simulation.particles(), 0);
  double faces = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    simulation.step(0.01);
    state.ResumeTiming();
    tracker.advance(simulation.particles(), 0.01);
    const biofab::FrameSurface frame = tracker.extract(simulation.particles());
    faces = static_cast<double>(frame.mesh.num_faces());
    benchmark::DoNotOptimize(frame.measures.volume);
  }
  state.counters["faces"] = faces;
  state.counters["voxel"] = tracker.voxel_size();
}

void advect(benchmark::State& state) { surfaces(state, "advect"); }
void particles(benchmark::State& state) { surfaces(state, "particles"); }

BENCHMARK(engine)->Name("Surface/engine")->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(advect)->Name("Surface/advect")->ArgsProduct({{10000, 100000}, {32, 64}})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(particles)->Name("Surface/particles")->ArgsProduct({{10000, 100000}, {32, 64}})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
