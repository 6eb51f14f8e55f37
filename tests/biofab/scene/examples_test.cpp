// Every shipped example scene loads, names its source, samples its particle counts and
// sets up the engine with a positive, finite stable time step (above a fixed dt), at rest.
#include "biofab_test_support.h"
#include "biofab/scene.h"
#include "biofab/simulation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace {

TEST(AppExamples, EveryShippedSceneLoadsAndSetsUp) {
  std::vector<std::filesystem::path> scenes;
  for (const auto& entry : std::filesystem::directory_iterator(biofab::testing::source_dir() + "/examples/scenes"))
    if (entry.path().extension() == ".json") scenes.push_back(entry.path());
  ASSERT_GE(scenes.size(), 20u) << "the thesis figures and tables 6.1-6.3 are shipped";
  for (const auto& path : scenes) {
    SCOPED_TRACE(path.string());
    const biofab::Scene scene = biofab::load_scene(path.string());
    EXPECT_NE(scene.description.find("hesis"), std::string::npos) << "names its source";
    const biofab::ParticleSystem particles = biofab::build_particles(scene);
    std::size_t expected = 0;
    for (const auto& spheroid : scene.spheroids) expected += spheroid.particles;
    EXPECT_EQ(particles.size(), expected);
    const biofab::Simulation simulation(particles, scene.engine);
    const double stable = simulation.stable_time_step();
    EXPECT_TRUE(stable > 0.0 && std::isfinite(stable));
    // `biofab check` and `biofab run` refuse a fixed step above the limit.
    if (!scene.time.automatic) {
      EXPECT_LE(scene.time.dt, stable) << "use \"dt\": \"auto\"";
    }
    EXPECT_EQ(simulation.kinetic_energy(), 0.0) << "every example starts at rest";
  }
}

}  // namespace
