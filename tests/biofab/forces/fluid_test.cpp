// The fluid model at rest: a lone spheroid of the thesis fluid (figure 5.2's material) on
// the scene sampling, with the engine's defaults, stays where it was sampled (issue:
// "a lone fluid spheroid moves less than 1 % of its radius in 500 frames"), at two
// resolutions.
#include "biofab/scene.h"
#include "biofab/simulation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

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

}  // namespace
}  // namespace biofab
