// Resource limits of `biofab run` and `check`: a scene that would not fit in memory is refused
// before anything is sampled or written, naming the scene and what to change; the estimate
// behind it bounds the pair table a run builds.
#include "biofab_test_support.h"
#include "biofab/command.h"
#include "command/command_internal.h"

#include "fabcore/error.h"
#include "fabcore/memory.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;

std::string doublet(const std::string& particles) {
  return R"({"spheroids": [{"center": [-1.05, 0, 0], "radius": 1, "particles": )" + particles +
         R"(}, {"center": [1.05, 0, 0], "radius": 1, "particles": )" + particles +
         R"(}], "interactions": {"lennard_jones": true, "attraction": true, "adhesion": true}, "time": {"frames": 2}})";
}

// Sets FAB_MEMORY_LIMIT for one scope.
class MemoryLimit {
public:
  explicit MemoryLimit(const char* value) { setenv("FAB_MEMORY_LIMIT", value, 1); }
  ~MemoryLimit() { unsetenv("FAB_MEMORY_LIMIT"); }
};

TEST(ResourceLimits, SceneBeyondTheMachinesMemoryIsRefusedBeforeSampling) {
  const fs::path out = fs::temp_directory_path() / ("biofab_memory_" + std::to_string(getpid()));
  fs::remove_all(out);
  const std::string scene = (fs::temp_directory_path() / ("biofab_memory_" + std::to_string(getpid()) + ".json")).string();
  {
    std::ofstream file(scene);
    file << doublet("1000000000000");
  }
  std::ostringstream stdout_text, err;
  const auto start = std::chrono::steady_clock::now();
  const int status = biofab::biofab_main({"run", scene, "--out", out.string(), "--quiet"}, stdout_text, err);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));  // nothing sampled
  EXPECT_EQ(status, 2);
  const std::string message = err.str();
  EXPECT_NE(message.find(scene + ": a run of 2e+12 particles needs about"), std::string::npos) << message;
  EXPECT_NE(message.find("use fewer particles per spheroid"), std::string::npos) << message;
  EXPECT_EQ(std::count(message.begin(), message.end(), '\n'), 1) << message;
  EXPECT_FALSE(fs::exists(out));
  std::ostringstream check_out, check_err;
  EXPECT_EQ(biofab::biofab_main({"check", scene}, check_out, check_err), 2);
  fs::remove(scene);
}

TEST(ResourceLimits, TheLimitCanBeSetForAJob) {
  const biofab::Scene scene = biofab::parse_scene(doublet("100"), "pair.json");
  const double needed = biofab::detail::expected_memory(scene).total();
  {
    const MemoryLimit limit("100K");
    ASSERT_LT(100.0 * 1024.0, needed);
    EXPECT_EQ(fabcore::available_memory_bytes(), 100u * 1024u);
    try {
      biofab::detail::require_memory_for(scene);
      FAIL() << "accepted";
    } catch (const fabcore::InputError& error) {
      EXPECT_NE(std::string(error.what()).find("more than the 100 KiB this machine has free"), std::string::npos)
          << error.what();
    }
  }
  const MemoryLimit limit("1G");
  EXPECT_NO_THROW(biofab::detail::require_memory_for(scene));
}

// The estimate's pair table against the pairs the run's search finds (counted by brute force
// over the sampled particles): the solid pairs particles of different spheroids only, so at
// least as many as those (each particle within the range of the surface is given half a
// ball), and fewer than all pairs within the cutoff (the table the search kept before; the
// estimate gives half a ball to 7/8 of the particles, where a ball of half the radius
// averages 72 % inside the sphere).
TEST(ResourceLimits, PairEstimateBoundsThePairsOfTheRun) {
  const biofab::Scene scene = biofab::parse_scene(doublet("1000"), "pair.json");
  const biofab::ParticleSystem particles = biofab::build_particles(scene);
  const double cutoff = scene.engine.interactions.lennard_jones->cutoff;
  ASSERT_DOUBLE_EQ(cutoff, 0.5);
  double cross = 0.0, all = 0.0;  // ordered pairs, as the table stores them
  for (std::size_t i = 0; i < particles.size(); ++i)
    for (std::size_t j = 0; j < particles.size(); ++j)
      if (j != i && (particles.positions[i] - particles.positions[j]).norm() < cutoff) {
        all += 1.0;
        if (particles.spheroid[i] != particles.spheroid[j]) cross += 1.0;
      }
  const double estimated = biofab::detail::expected_memory(scene).pair_count;
  EXPECT_GE(estimated, cross);
  EXPECT_LT(estimated, all);
}

TEST(ResourceLimits, CheckPrintsTheMemoryItExpects) {
  const biofab::Scene scene = biofab::parse_scene(doublet("100"), "pair.json");
  const std::string text = biofab::check_scene(scene);
  EXPECT_NE(text.find("memory: about "), std::string::npos) << text;
  EXPECT_NE(text.find(" free\n"), std::string::npos) << text;
}

}  // namespace
