// Checkpoints of `biofab run` (--checkpoint-every, --resume): the engine's state restores bit
// for bit, a run killed with SIGKILL resumes to the frames of a run never stopped, a complete
// run runs on to more frames, and what is no checkpoint of the scene is refused.
#include "biofab_test_support.h"
#include "command_test_support.h"
#include "biofab/command.h"
#include "biofab/scene.h"
#include "biofab/simulation.h"
#include "biofab/surfaces.h"

#include "fabcore/error.h"

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <spawn.h>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

extern char** environ;

namespace {

namespace fs = std::filesystem;

using biofab_test::read;

// The command's exit status, its error text in `err`.
class Checkpoint : public biofab_test::CommandFixture {
protected:
  static int run(const std::vector<std::string>& arguments, std::string* err = nullptr) {
    const Result result = CommandFixture::run(arguments);
    if (err) *err = result.err;
    return result.status;
  }
};

// A doublet that exercises every state a step carries: plastic flow, adhesion links made and
// broken, Lennard-Jones and the pull.
biofab::Scene doublet_scene(const std::string& model) {
  return biofab::parse_scene(R"({"model": ")" + model + R"(",
    "material": {"young_modulus": 1, "poisson_ratio": 0.45, "volume_constant": 1.4, "plastic_limit": 0.1, "elastic_limit": 0.002},
    "spheroids": [{"center": [-1.0, 0, 0], "radius": 1, "particles": 60}, {"center": [1.0, 0, 0], "radius": 1, "particles": 60}],
    "neighbours": 20,
    "interactions": {"lennard_jones": true, "attraction": true, "adhesion": true},
    "medium": {"damping": 0.01}, "time": {"dt": 0.005, "frames": 10}})",
                             "doublet.json");
}

void expect_restores_bit_for_bit(const std::string& model) {
  SCOPED_TRACE(model);
  const biofab::Scene scene = doublet_scene(model);
  biofab::EngineSettings settings = scene.engine;
  settings.threads = 1;
  biofab::Simulation first(biofab::build_particles(scene), settings);
  for (int n = 0; n < 40; ++n) first.step(scene.time.dt);
  const std::string state = first.save_state();
  for (int n = 0; n < 40; ++n) first.step(scene.time.dt);
  // The run must have something to restore.
  double plastic = 0.0;
  for (double norm : first.plastic_strain_norms()) plastic = std::max(plastic, norm);
  EXPECT_GT(plastic, 0.0);
  EXPECT_GT(first.adhesion_links(), 0u);

  settings.threads = 2;
  biofab::Simulation second(biofab::build_particles(scene), settings);
  second.restore_state(state, "state");
  EXPECT_EQ(second.steps(), 40u);
  for (int n = 0; n < 40; ++n) second.step(scene.time.dt);
  EXPECT_EQ(second.time(), first.time());
  EXPECT_EQ(second.particles().positions, first.particles().positions);
  EXPECT_EQ(second.particles().velocities, first.particles().velocities);
  EXPECT_EQ(second.plastic_strain_norms(), first.plastic_strain_norms());
  EXPECT_EQ(second.adhesion_links(), first.adhesion_links());
}

TEST_F(Checkpoint, EngineStateRestoresBitForBit) {
  expect_restores_bit_for_bit("solid");
  expect_restores_bit_for_bit("fluid");
}

TEST_F(Checkpoint, StateOfOtherParticlesIsRefused) {
  const biofab::Scene scene = doublet_scene("solid");
  biofab::Simulation source(biofab::build_particles(scene), scene.engine);
  biofab::Scene other_scene = scene;
  other_scene.spheroids[1].particles = 70;
  biofab::Simulation other(biofab::build_particles(other_scene), other_scene.engine);
  const std::string state = source.save_state();
  for (const std::string& bytes : {state, state.substr(0, state.size() / 2), std::string("garbage")}) {
    try {
      other.restore_state(bytes, "x/checkpoint.bin");
      FAIL() << "accepted";
    } catch (const fabcore::InputError& error) {
      EXPECT_NE(std::string(error.what()).find("x/checkpoint.bin: not a checkpoint"), std::string::npos) << error.what();
    }
  }
}

// The biofab command as a process, so that it can be killed.
pid_t spawn(const std::vector<std::string>& arguments) {
  std::vector<char*> argv;
  std::vector<std::string> strings = arguments;
  for (std::string& argument : strings) argv.push_back(argument.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, argv.front(), nullptr, nullptr, argv.data(), environ) != 0) return -1;
  return pid;
}

int wait_for(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return status;
}

TEST_F(Checkpoint, KilledRunResumesToTheFramesOfAnUnstoppedRun) {
#ifndef BIOFAB_EXECUTABLE
  GTEST_SKIP() << "the biofab command is not built here";
#else
  const std::string scene = biofab::testing::source_dir() + "/examples/scenes/figure_5_4.json";
  const std::string frames = "300";
  ASSERT_EQ(run({"run", scene, "--out", path("whole"), "--frames", frames, "--quiet", "--threads", "1"}), 0);

  const fs::path killed = folder_ / "killed";
  const pid_t pid = spawn({BIOFAB_EXECUTABLE, "run", scene, "--out", killed.string(), "--frames", frames,
                           "--checkpoint-every", "20", "--quiet", "--threads", "2"});
  ASSERT_GT(pid, 0);
  // Killed once the first checkpoint is there (about a tenth of the run).
  const auto start = std::chrono::steady_clock::now();
  while (!fs::exists(killed / "checkpoint.bin") && std::chrono::steady_clock::now() - start < std::chrono::seconds(120))
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  kill(pid, SIGKILL);
  const int status = wait_for(pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run ended before it could be killed";
  ASSERT_TRUE(fs::exists(killed / "checkpoint.bin"));
  ASSERT_FALSE(fs::exists(killed / "particles" / "frame_00300.ply"));

  std::string err;
  ASSERT_EQ(run({"run", "--resume", killed.string(), "--quiet", "--threads", "1"}, &err), 0) << err;
  EXPECT_EQ(read(killed / "particles" / "frame_00300.ply"), read(folder_ / "whole" / "particles" / "frame_00300.ply"));
  EXPECT_EQ(read(killed / "particles" / "frame_00150.ply"), read(folder_ / "whole" / "particles" / "frame_00150.ply"));
  EXPECT_EQ(read(killed / "metrics.csv"), read(folder_ / "whole" / "metrics.csv"));
  EXPECT_NE(read(killed / "report.json").find("\"resumed_from_frame\""), std::string::npos);
#endif
}

// A complete run with checkpoints runs on to more frames as if it had been asked for them.
TEST_F(Checkpoint, CompleteRunRunsOnToMoreFrames) {
  const std::string scene = biofab::testing::source_dir() + "/examples/scenes/figure_5_4.json";
  ASSERT_EQ(run({"run", scene, "--out", path("whole"), "--frames", "12", "--quiet"}), 0);
  ASSERT_EQ(run({"run", scene, "--out", path("parts"), "--frames", "5", "--checkpoint-every", "3", "--quiet"}), 0);
  std::string err;
  EXPECT_EQ(run({"run", "--resume", path("parts"), "--quiet"}, &err), 2);  // at its last frame
  EXPECT_NE(err.find("give --frames above 5"), std::string::npos) << err;
  ASSERT_EQ(run({"run", "--resume", path("parts"), "--frames", "12", "--quiet"}, &err), 0) << err;
  EXPECT_EQ(read(folder_ / "parts" / "particles" / "frame_00012.ply"),
            read(folder_ / "whole" / "particles" / "frame_00012.ply"));
  EXPECT_EQ(read(folder_ / "parts" / "metrics.csv"), read(folder_ / "whole" / "metrics.csv"));
}

// The same with surfaces: the advected level sets continue from the checkpoint.
TEST_F(Checkpoint, SurfacesContinueFromTheCheckpoint) {
  if (!biofab::surfaces_available()) GTEST_SKIP() << "built without OpenVDB";
  const std::string scene = biofab::testing::source_dir() + "/examples/scenes/figure_5_4_surfaces.json";
  ASSERT_EQ(run({"run", scene, "--out", path("whole"), "--frames", "6", "--quiet"}), 0);
  ASSERT_EQ(run({"run", scene, "--out", path("parts"), "--frames", "3", "--checkpoint-every", "3", "--quiet"}), 0);
  std::string err;
  ASSERT_EQ(run({"run", "--resume", path("parts"), "--frames", "6", "--quiet"}, &err), 0) << err;
  EXPECT_EQ(read(folder_ / "parts" / "metrics.csv"), read(folder_ / "whole" / "metrics.csv"));
  for (const fs::directory_entry& entry : fs::directory_iterator(folder_ / "whole" / "surface"))
    EXPECT_EQ(read(folder_ / "parts" / "surface" / entry.path().filename()), read(entry.path())) << entry.path();
}

TEST_F(Checkpoint, ResumeWithoutACheckpointOrWithASceneIsRefused) {
  std::string err;
  EXPECT_EQ(run({"run", "--resume", path("nothing"), "--quiet"}, &err), 2);
  EXPECT_NE(err.find("checkpoint.bin: no checkpoint to resume from"), std::string::npos) << err;
  EXPECT_EQ(run({"run", "scene.json", "--resume", path("nothing")}, &err), 2);
  EXPECT_NE(err.find("takes the scene from the checkpoint"), std::string::npos) << err;
  fs::create_directories(folder_ / "broken");
  std::ofstream(folder_ / "broken" / "checkpoint.bin") << "biofab checkpoint\nbut not really";
  EXPECT_EQ(run({"run", "--resume", path("broken"), "--quiet"}, &err), 2);
  EXPECT_NE(err.find("not a checkpoint of this biofab"), std::string::npos) << err;
}

}  // namespace
