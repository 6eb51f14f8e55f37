// Benchmarks of the explicit step per model and size, and of each force term alone, on the
// scenes shared/tools/sph-compare/ times against SPlisHSPlasH (fusion_pair.json and
// fusion_surface_tension.json, two spheroids, outputs off), one thread:
//   Step/solid/N/K   Simulation::step of the solid pair (Lennard-Jones, attraction, adhesion;
//                    dt 0.005), N particles a spheroid, K rest neighbours
//   Step/fluid/N/K   the same for the fluid pair with surface tension (dt 0.001)
//   Term/<term>/K    one term at 2 x 5 000 particles on the pairs of the step: the solid's
//                    elasticity (stresses and forces, with and without the hourglass
//                    penalty), the fluid's densities, surface-tension normals and its
//                    pressure, viscosity and surface-tension forces, Lennard-Jones and contact
//   Pairs/verlet_filter/N  the step's pairs taken from the fluid's list with its skin
// particle-steps/s (or particles/s for a term) is the figure the README and compare.sh report.
#include "biofab/scene.h"
#include "biofab/simulation.h"
#include "forces/fluid_internal.h"
#include "forces/interactions_internal.h"
#include "forces/solid_internal.h"
#include "particles/neighbours_internal.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <map>
#include <string>
#include <tuple>
#include <vector>

namespace {

using biofab::detail::NeighbourTable;
using biofab::detail::Vectors;

biofab::Scene pair_scene(bool fluid, int per_spheroid, int neighbours) {
  const std::string count = std::to_string(per_spheroid);
  const std::string spheroids = R"("spheroids": [{"center": [-1, 0, 0], "radius": 1, "particles": )" + count +
                                R"(}, {"center": [1, 0, 0], "radius": 1, "particles": )" + count + "}]";
  const std::string common = R"("neighbours": )" + std::to_string(neighbours) + ", " + spheroids +
                             R"(, "output": {"particles": false, "metrics": false}, "seed": 1)";
  if (!fluid) {
    return biofab::parse_scene(
        R"({"model": "solid", "material": {"young_modulus": 1, "poisson_ratio": 0.45, "volume_constant": 1.4,
            "plastic_limit": 0.1}, "interactions": {"lennard_jones": true, "attraction": {"strength": 0.3},
            "adhesion": true}, "medium": {"damping": 0.01}, "time": {"dt": 0.005, "frames": 1}, )" +
            common + "}",
        "solid benchmark scene");
  }
  return biofab::parse_scene(
      R"({"model": "fluid", "material": {"young_modulus": 0.0001, "poisson_ratio": 0, "volume_constant": 0,
          "plastic_creep": 0, "stiffness": 20, "rest_density": 0.9554, "viscosity": 0.3, "surface_tension": 0.15},
          "medium": {"damping": 0.01}, "time": {"dt": 0.001, "frames": 1}, )" +
          common + "}",
      "fluid benchmark scene");
}

void report(benchmark::State& state, std::size_t particles) {
  state.counters["particle-steps/s"] =
      benchmark::Counter(static_cast<double>(particles), benchmark::Counter::kIsIterationInvariantRate);
}

void step(benchmark::State& state, bool fluid) {
  const biofab::Scene scene = pair_scene(fluid, static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  biofab::EngineSettings settings = scene.engine;
  settings.threads = 1;
  biofab::Simulation simulation(biofab::build_particles(scene), settings);
  for (int warm = 0; warm < 3; ++warm) simulation.step(scene.time.dt);  // the first pair search
  for (auto _ : state) simulation.step(scene.time.dt);
  report(state, simulation.particles().size());
}

void step_solid(benchmark::State& state) { step(state, false); }
void step_fluid(benchmark::State& state) { step(state, true); }

// The particles of a scene a little deformed (so that every term has work, strains of 0.2 %
// below the default yield of 1 % as in most of a fusion), with its rest neighbourhoods and
// the pairs of its step.
struct Setup {
  biofab::Scene scene;
  biofab::ParticleSystem particles;
  biofab::detail::SolidElasticity solid;
  NeighbourTable pairs;
  std::vector<double> densities;
  biofab::detail::InteractionParticles known;
};

const Setup& setup(bool fluid, int neighbours, double hourglass = 16.0) {
  static std::map<std::tuple<bool, int, double>, Setup> cache;
  const auto key = std::make_tuple(fluid, neighbours, hourglass);
  auto found = cache.find(key);
  if (found != cache.end()) return found->second;
  Setup s;
  s.scene = pair_scene(fluid, 5000, neighbours);
  s.particles = biofab::build_particles(s.scene);
  for (Eigen::Vector3d& x : s.particles.positions) x = Eigen::Vector3d(1.002 * x.x(), x.y(), 0.999 * x.z());
  s.solid.build(s.particles, neighbours, biofab::RestVolumes::Sampled, hourglass, 2);
  s.particles.rest_volumes = s.solid.rest_volumes();
  const std::vector<double>& h = s.solid.support_radii();
  const double largest = *std::max_element(h.begin(), h.end());
  const double range = fluid ? largest : s.scene.engine.interactions.lennard_jones->cutoff;
  s.pairs = biofab::detail::find_pairs(s.particles.positions, s.particles.spheroid, s.particles.num_spheroids(),
                                       fluid ? largest : 0.0, range, 1, fluid ? &h : nullptr,
                                       biofab::detail::SameRule::MeanSupport);
  if (fluid) biofab::detail::fluid_densities(s.particles, h, s.pairs, 1, s.densities);
  s.known = biofab::detail::InteractionParticles(s.particles, h);
  return cache.emplace(key, std::move(s)).first->second;
}

void term_elasticity(benchmark::State& state, double hourglass) {
  const Setup& s = setup(false, static_cast<int>(state.range(0)), hourglass);
  biofab::detail::SolidElasticity solid = s.solid;
  Vectors forces(s.particles.size(), Eigen::Vector3d::Zero());
  for (auto _ : state) {
    solid.compute_stresses(s.particles.positions, biofab::detail::Plasticity::Flow, 1, nullptr);
    solid.add_forces(forces, 1);
    benchmark::DoNotOptimize(forces.data());
  }
  report(state, s.particles.size());
}

void term_elasticity_hourglass(benchmark::State& state) { term_elasticity(state, 16.0); }
void term_elasticity_plain(benchmark::State& state) { term_elasticity(state, 0.0); }

void term_densities(benchmark::State& state) {
  const Setup& s = setup(true, static_cast<int>(state.range(0)));
  std::vector<double> densities;
  for (auto _ : state) {
    biofab::detail::fluid_densities(s.particles, s.solid.support_radii(), s.pairs, 1, densities);
    benchmark::DoNotOptimize(densities.data());
  }
  report(state, s.particles.size());
}

void term_normals(benchmark::State& state) {
  const Setup& s = setup(true, static_cast<int>(state.range(0)));
  for (auto _ : state) {
    const Vectors normals = biofab::detail::surface_normals(s.particles, s.solid.support_radii(), s.pairs, s.densities, 1);
    benchmark::DoNotOptimize(normals.data());
  }
  report(state, s.particles.size());
}

void term_fluid_forces(benchmark::State& state) {
  const Setup& s = setup(true, static_cast<int>(state.range(0)));
  const Vectors normals = biofab::detail::surface_normals(s.particles, s.solid.support_radii(), s.pairs, s.densities, 1);
  Vectors forces(s.particles.size(), Eigen::Vector3d::Zero());
  for (auto _ : state) {
    biofab::detail::add_fluid_forces(s.particles, s.solid.support_radii(), s.pairs, s.densities, false, &normals, 1,
                                     forces);
    benchmark::DoNotOptimize(forces.data());
  }
  report(state, s.particles.size());
}

void term_lennard_jones(benchmark::State& state) {
  const Setup& s = setup(false, static_cast<int>(state.range(0)));
  Vectors forces(s.particles.size(), Eigen::Vector3d::Zero());
  for (auto _ : state) {
    biofab::detail::add_lennard_jones(*s.scene.engine.interactions.lennard_jones, s.particles, s.known,
                                      s.particles.positions, s.pairs, 1, &forces, biofab::detail::Energy::Skip);
    benchmark::DoNotOptimize(forces.data());
  }
  report(state, s.particles.size());
}

void term_contact(benchmark::State& state) {
  const Setup& s = setup(false, static_cast<int>(state.range(0)));
  const biofab::Contact contact;
  Vectors forces(s.particles.size(), Eigen::Vector3d::Zero());
  std::vector<double> depth;
  for (auto _ : state) {
    biofab::detail::add_contact(contact, s.particles, s.known, s.particles.positions, s.pairs, 1, &forces,
                                biofab::detail::Energy::Skip, depth);
    benchmark::DoNotOptimize(forces.data());
  }
  report(state, s.particles.size());
}

// The step's pairs from the fluid's list with its skin, after every particle has moved a
// quarter of the skin.
void verlet_filter(benchmark::State& state) {
  const Setup& s = setup(true, static_cast<int>(state.range(0)));
  const std::vector<double>& h = s.solid.support_radii();
  const double largest = *std::max_element(h.begin(), h.end());
  const double skin = biofab::detail::pair_skin_fraction * *std::min_element(h.begin(), h.end());
  const auto& p = s.particles;
  const NeighbourTable list = biofab::detail::find_pairs(p.positions, p.spheroid, p.num_spheroids(), largest, largest,
                                                         1, &h, biofab::detail::SameRule::MeanSupport, skin);
  Vectors moved = p.positions;
  for (std::size_t i = 0; i < moved.size(); ++i) moved[i].x() += (i % 2 == 0 ? 0.25 : -0.25) * skin;
  std::size_t kept = 0;
  for (auto _ : state) {
    const NeighbourTable table = biofab::detail::within_ranges(list, moved, p.spheroid, largest, largest, 1, &h,
                                                               biofab::detail::SameRule::MeanSupport);
    kept = table.indices.size();
    benchmark::DoNotOptimize(kept);
  }
  state.counters["listed"] = static_cast<double>(list.indices.size()) / static_cast<double>(p.size());
  state.counters["kept"] = static_cast<double>(kept) / static_cast<double>(p.size());
  report(state, p.size());
}

BENCHMARK(step_solid)->Name("Step/solid")->Args({5000, 15})->Args({5000, 28})->Args({50000, 15})->Unit(benchmark::kMillisecond);
BENCHMARK(step_fluid)->Name("Step/fluid")->Args({5000, 15})->Args({5000, 28})->Args({50000, 15})->Unit(benchmark::kMillisecond);
BENCHMARK(term_elasticity_hourglass)->Name("Term/elasticity")->Arg(15)->Arg(28)->Unit(benchmark::kMillisecond);
BENCHMARK(term_elasticity_plain)->Name("Term/elasticity_without_hourglass")->Arg(15)->Arg(28)->Unit(benchmark::kMillisecond);
BENCHMARK(term_densities)->Name("Term/fluid_densities")->Arg(15)->Arg(28)->Unit(benchmark::kMillisecond);
BENCHMARK(term_normals)->Name("Term/surface_normals")->Arg(15)->Arg(28)->Unit(benchmark::kMillisecond);
BENCHMARK(term_fluid_forces)->Name("Term/fluid_forces")->Arg(15)->Arg(28)->Unit(benchmark::kMillisecond);
BENCHMARK(term_lennard_jones)->Name("Term/lennard_jones")->Arg(15)->Arg(28)->Unit(benchmark::kMillisecond);
BENCHMARK(term_contact)->Name("Term/contact")->Arg(15)->Arg(28)->Unit(benchmark::kMillisecond);
BENCHMARK(verlet_filter)->Name("Pairs/verlet_filter")->Arg(15)->Arg(28)->Unit(benchmark::kMillisecond);

}  // namespace
