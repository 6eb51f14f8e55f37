// The fluid model at rest: a lone spheroid of the thesis fluid (figure 5.2's material) on
// the scene sampling, with the engine's defaults, stays where it was sampled (issue:
// "a lone fluid spheroid moves less than 1 % of its radius in 500 frames"), at two
// resolutions. The step's pairs, taken from a list kept across steps, against brute force
// on the shipped scene in fast motion; the step's kernels against forces.h's.
#include "biofab/forces.h"
#include "biofab/scene.h"
#include "biofab/simulation.h"
#include "biofab_test_support.h"
#include "forces/fluid_internal.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

namespace biofab {
namespace {

std::string lone_fluid_scene(int particles) {
  return R"({"model": "fluid",
    "material": {"young_modulus": 3, "poisson_ratio": 0.4, "volume_constant": 1.4, "plastic_limit": 0.1,
                 "stiffness": 1, "rest_density": 1, "viscosity": 1},
    "spheroids": [{"center": [0, 0, 0], "radius": 1, "particles": )" +
         std::to_string(particles) + R"(}],
    "medium": {"damping": 0.01},
    "time": {"dt": "auto", "frame_time": 0.01, "frames": 500}})";
}

// The largest displacement of a particle over 500 frames of 0.01, over the radius 1.
double largest_motion(int particles) {
  const Scene scene = parse_scene(lone_fluid_scene(particles), "lone fluid spheroid");
  Simulation simulation(build_particles(scene), scene.engine);
  const std::vector<Eigen::Vector3d> start = simulation.particles().positions;
  const double frame = 0.01;
  const int sub_steps = static_cast<int>(std::ceil(frame / simulation.stable_time_step()));
  for (int k = 0; k < 500 * sub_steps; ++k) simulation.step(frame / sub_steps);
  double largest = 0.0;
  for (std::size_t i = 0; i < start.size(); ++i) {
    largest = std::max(largest, (simulation.particles().positions[i] - start[i]).norm());
  }
  return largest;
}

TEST(Fluid, ALoneSpheroidMovesLessThanOnePercentOfItsRadiusIn500Frames) {
  // Without the clamp of the equation of state the surface, whose summation density misses
  // the neighbours beyond it, read as under tension and shrank: the largest displacement was
  // 9.0 % and 5.0 % of the radius at 100 and 400 particles.
  EXPECT_LT(largest_motion(100), 0.01);
  EXPECT_LT(largest_motion(400), 0.01);
}

// The shipped fusion_surface_tension.json at its own resolution and defaults, every
// particle given a random velocity that moves it 0.3 of the pairs' skin (0.1 of the
// smallest support) a step, so the list kept across steps is searched again every few
// steps and reused in between: after each step the densities, which sum the kernel over
// the step's pairs, equal the brute-force sum over all particles. A list reused after a
// particle has moved more than half the skin misses pairs that came into range.
TEST(Fluid, PairsKeptAcrossStepsMissNoneInFastMotion) {
  const Scene scene = load_scene(testing::source_dir() + "/examples/scenes/fusion_surface_tension.json");
  Simulation simulation(build_particles(scene), scene.engine);
  const std::vector<double> h = simulation.support_radii();
  const double skin = 0.1 * *std::min_element(h.begin(), h.end());
  const double dt = 0.25 * simulation.stable_time_step();
  std::mt19937 random(3);
  std::normal_distribution<double> normal;
  std::vector<Eigen::Vector3d> velocities(h.size());
  for (Eigen::Vector3d& v : velocities) {
    v = (0.3 * skin / dt) * Eigen::Vector3d(normal(random), normal(random), normal(random)).normalized();
  }
  simulation.set_velocities(velocities);
  const ParticleSystem& p = simulation.particles();
  const std::vector<Eigen::Vector3d> start = p.positions;
  double worst = 0.0;
  for (int step = 0; step < 40; ++step) {
    simulation.step(dt);
    const std::vector<double> densities = simulation.particle_densities();
    for (std::size_t i = 0; i < p.size(); ++i) {
      double exact = p.masses[i] * poly6(0.0, h[i]);
      for (std::size_t j = 0; j < p.size(); ++j) {
        if (j != i) exact += p.masses[j] * poly6((p.positions[i] - p.positions[j]).squaredNorm(), 0.5 * (h[i] + h[j]));
      }
      worst = std::max(worst, std::abs(densities[i] - exact) / exact);
    }
  }
  double moved = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) moved = std::max(moved, (p.positions[i] - start[i]).norm());
  std::printf("largest move %.4g (%.1f skins), worst relative density error %.3g\n", moved, moved / skin, worst);
  EXPECT_GT(moved, 4.0 * skin);  // the list had to be searched again several times
  EXPECT_LT(worst, 1e-12);
}

// The step's kernels of one pair (fluid_internal.h) against forces.h's and Akinci et al.
// 2013's cohesion spline, inside the support on both sides of h / 2.
TEST(Fluid, PairKernelsAreTheSmoothingKernels) {
  const double h = 0.7;
  for (double r : {0.05, 0.2, 0.34, 0.36, 0.5, 0.69}) {
    const Eigen::Vector3d offset = r * Eigen::Vector3d(0.48, -0.6, 0.64);
    const detail::PairKernels kernels(r, h, 1.0 / r);
    EXPECT_LT((kernels.spiky_factor() * offset - spiky_gradient(offset, h)).norm(), 1e-12 * spiky_gradient(offset, h).norm())
        << "r " << r;
    EXPECT_NEAR(kernels.viscosity_laplacian(), viscosity_laplacian(r, h), 1e-12 * viscosity_laplacian(r, h)) << "r " << r;
    const double cube = std::pow(h - r, 3) * std::pow(r, 3);
    const double spline = 32.0 / (pi * std::pow(h, 9)) * (2.0 * r > h ? cube : 2.0 * cube - std::pow(h, 6) / 64.0);
    EXPECT_NEAR(kernels.cohesion_over_r() * r, spline, 1e-12 * std::abs(spline)) << "r " << r;
  }
}

}  // namespace
}  // namespace biofab
