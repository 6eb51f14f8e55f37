// Benchmarks of the implicit (backward Euler) integrator against explicit sub-stepping on
// two thesis fusion scenes: two spheroids of radius 1 with 100 particles each (thesis 4.1),
// Lennard-Jones, attraction and adhesion, damping 0.01, 100 frames of 0.01:
//   Fusion/soft/...   thesis material (YM 3, PR 0.45, VolC 1.4, PL 0.1)
//   Fusion/stiff/...  the same a thousand times stiffer and nearly incompressible (YM 3000, PR 0.499)
// each run
//   .../explicit   symplectic Euler sub-stepped at the stable time step (advance())
//   .../implicit/K backward Euler at dt = 0.01 with at most K Newton iterations
// The implicit runs report the final-frame difference to the explicit run of the same scene:
// max_difference and rms_difference are particle position differences divided by the spheroid
// radius. steps counts time steps (sub-steps explicitly).
#include "biofab/scene.h"
#include "biofab/simulation.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace {

using biofab::Integrator;
using Vectors = std::vector<Eigen::Vector3d>;

constexpr double frame_time = 0.01;
constexpr int frames = 100;
constexpr double spheroid_radius = 1.0;

std::string scene_text(bool stiff) {
  const std::string material = stiff ? R"("young_modulus": 3000, "poisson_ratio": 0.499)"
                                     : R"("young_modulus": 3, "poisson_ratio": 0.45)";
  return R"({"model": "solid",
    "material": {)" + material + R"(, "volume_constant": 1.4, "plastic_limit": 0.1},
    "spheroids": [{"center": [-1.05, 0, 0], "radius": 1, "particles": 100},
                  {"center": [1.05, 0, 0], "radius": 1, "particles": 100}],
    "interactions": {"lennard_jones": true, "attraction": true, "adhesion": true},
    "medium": {"damping": 0.01},
    "time": {"dt": 0.01, "frames": 100},
    "seed": 1})";
}

struct Run {
  Vectors positions;
  std::size_t steps = 0;
  double implicit_seconds = 0.0;
};

Run simulate(bool stiff, Integrator integrator, int newton_iterations) {
  const biofab::Scene scene = biofab::parse_scene(scene_text(stiff), stiff ? "stiff scene" : "soft scene");
  biofab::EngineSettings settings = scene.engine;
  settings.integrator = integrator;
  settings.newton_iterations = newton_iterations;
  biofab::Simulation simulation(biofab::build_particles(scene), settings);
  Run run;
  for (int frame = 0; frame < frames; ++frame) {
    if (integrator == Integrator::Implicit) {
      simulation.step(frame_time);
      ++run.steps;
    } else {
      run.steps += simulation.advance(frame_time, frame_time);
    }
  }
  run.positions = simulation.particles().positions;
  for (const auto& [name, seconds] : simulation.stage_seconds()) {
    if (name == "implicit_solve") run.implicit_seconds = seconds;
  }
  return run;
}

// The explicit run of each scene, kept by its benchmark as the reference of the implicit
// ones (and run here only when the explicit benchmark was filtered out).
std::map<bool, Run>& explicit_runs() {
  static std::map<bool, Run> runs;
  return runs;
}

const Run& reference(bool stiff) {
  auto found = explicit_runs().find(stiff);
  if (found == explicit_runs().end()) found = explicit_runs().emplace(stiff, simulate(stiff, Integrator::Explicit, 1)).first;
  return found->second;
}

void explicit_run(benchmark::State& state, bool stiff) {
  Run run;
  for (auto _ : state) {
    run = simulate(stiff, Integrator::Explicit, 1);
    benchmark::DoNotOptimize(run.positions.data());
  }
  state.counters["steps"] = static_cast<double>(run.steps);
  explicit_runs()[stiff] = std::move(run);
}

void implicit_run(benchmark::State& state, bool stiff) {
  const Run& explicit_result = reference(stiff);
  const int iterations = static_cast<int>(state.range(0));
  Run run;
  for (auto _ : state) {
    run = simulate(stiff, Integrator::Implicit, iterations);
    benchmark::DoNotOptimize(run.positions.data());
  }
  double largest = 0.0, squares = 0.0;
  for (std::size_t i = 0; i < run.positions.size(); ++i) {
    const double difference = (run.positions[i] - explicit_result.positions[i]).norm() / spheroid_radius;
    largest = std::max(largest, difference);
    squares += difference * difference;
  }
  state.counters["steps"] = static_cast<double>(run.steps);
  state.counters["max_difference"] = largest;
  state.counters["rms_difference"] = std::sqrt(squares / static_cast<double>(run.positions.size()));
  state.counters["solve_seconds"] = run.implicit_seconds;
}

void soft_explicit(benchmark::State& state) { explicit_run(state, false); }
void stiff_explicit(benchmark::State& state) { explicit_run(state, true); }
void soft_implicit(benchmark::State& state) { implicit_run(state, false); }
void stiff_implicit(benchmark::State& state) { implicit_run(state, true); }

}  // namespace

BENCHMARK(soft_explicit)->Name("Fusion/soft/explicit")->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(soft_implicit)->Name("Fusion/soft/implicit")->Arg(1)->Arg(3)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(stiff_explicit)->Name("Fusion/stiff/explicit")->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(stiff_implicit)->Name("Fusion/stiff/implicit")->Arg(1)->Arg(3)->Unit(benchmark::kMillisecond)->Iterations(1);
