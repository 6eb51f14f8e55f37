// A `devfab run` killed with SIGKILL at any moment leaves in its output folder the previous
// complete result or the new complete one, never a mixture and never a half-written file.
#include "command_test_support.h"

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <spawn.h>
#include <string>
#include <sys/wait.h>
#include <thread>
#include <vector>

extern char** environ;

namespace {

using devfab_test::CommandTest;
using devfab_test::json_number;
using devfab_test::read;
namespace fs = std::filesystem;

#ifdef DEVFAB_EXECUTABLE
pid_t spawn(std::vector<std::string> arguments) {
  std::vector<char*> argv;
  for (std::string& argument : arguments) argv.push_back(argument.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  return posix_spawn(&pid, argv.front(), nullptr, nullptr, argv.data(), environ) == 0 ? pid : -1;
}
#endif

// Every file the report lists is there, and the report is whole JSON of the given emax.
void expect_complete(const fs::path& folder, double emax) {
  const std::string report = read(folder / "report.json");
  ASSERT_FALSE(report.empty()) << folder;
  EXPECT_EQ(report.back() == '\n' ? report[report.size() - 2] : report.back(), '}') << "report.json cut short";
  EXPECT_DOUBLE_EQ(json_number(report, "emax"), emax);
  for (const char* name : {"patches.obj", "layout.obj", "blueprint.svg", "preview.svg"})
    EXPECT_GT(fs::file_size(folder / name), 0u) << name;
  const std::string blueprint = read(folder / "blueprint.svg");
  EXPECT_NE(blueprint.find("</svg>"), std::string::npos) << "blueprint.svg cut short";
}

TEST_F(CommandTest, KilledRunLeavesThePreviousResultOrTheNewOne) {
#ifndef DEVFAB_EXECUTABLE
  GTEST_SKIP() << "the devfab command is not built here";
#else
  const std::string mesh = generated("torus");
  const fs::path out = path("result");
  ASSERT_EQ(run({"run", mesh, "--emax", "0.05", "--out", out.string(), "--quiet"}).status, 0);
  expect_complete(out, 0.05);
  // The same run at a tighter bound, killed after a growing delay: before, during and after
  // its writes (the last try, delay -1, is left to finish).
  int killed = 0, finished = 0;
  for (int delay : {50, 200, 500, 1000, 2000, 4000, 8000, -1}) {
    SCOPED_TRACE("killed after " + std::to_string(delay) + " ms");
    const pid_t pid = spawn({DEVFAB_EXECUTABLE, "run", mesh, "--emax", "0.02", "--out", out.string(), "--quiet"});
    ASSERT_GT(pid, 0);
    int status = 0;
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(delay);
    while (waitpid(pid, &status, WNOHANG) == 0) {
      if (delay >= 0 && std::chrono::steady_clock::now() >= until) {
        kill(pid, SIGKILL);
        waitpid(pid, &status, 0);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    const bool was_killed = WIFSIGNALED(status);
    (was_killed ? killed : finished) += 1;
    ASSERT_TRUE(fs::exists(out / "report.json"));
    const double emax = json_number(read(out / "report.json"), "emax");
    EXPECT_TRUE(emax == 0.05 || emax == 0.02) << emax;
    expect_complete(out, emax);
    if (!was_killed) {
      EXPECT_EQ(emax, 0.02);
    }
    // Back to the first result for the next try.
    if (emax == 0.02) {
      ASSERT_EQ(run({"run", mesh, "--emax", "0.05", "--out", out.string(), "--quiet"}).status, 0);
    }
  }
  EXPECT_GT(killed, 0);
  EXPECT_GT(finished, 0);
#endif
}

}  // namespace
