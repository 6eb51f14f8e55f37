#include "fabcore/command_line.h"
#include "fabcore/error.h"
#include "fabcore/stage_timer.h"

#include <gtest/gtest.h>

#include <string>
#include <thread>

namespace {

std::string error_of(void (*body)(fabcore::CommandLine&), std::vector<std::string> arguments) {
  fabcore::CommandLine line(std::move(arguments), "see tool --help");
  try {
    body(line);
  } catch (const fabcore::InputError& error) {
    return error.what();
  }
  return "";
}

}  // namespace

TEST(CommandLine, ReadsOptionsValuesAndPositionals) {
  fabcore::CommandLine line({"run", "scene.json", "--threads", "4", "--scale", "0.5", "--sizes", "1,2.5,3", "--quiet"},
                            "see tool --help", 1);
  std::string positional;
  long threads = 0;
  double scale = 0.0;
  std::vector<double> sizes;
  bool quiet = false;
  while (line.next()) {
    if (line.is("--threads")) threads = line.integer(1);
    else if (line.is("--scale")) scale = line.number();
    else if (line.is("--sizes")) sizes = line.numbers();
    else if (line.is("--quiet")) quiet = true;
    else if (!line.is_option()) positional = line.current();
    else line.unknown_option("tool run");
  }
  EXPECT_EQ(positional, "scene.json");
  EXPECT_EQ(threads, 4);
  EXPECT_DOUBLE_EQ(scale, 0.5);
  ASSERT_EQ(sizes.size(), 3u);
  EXPECT_DOUBLE_EQ(sizes[1], 2.5);
  EXPECT_TRUE(quiet);
  EXPECT_TRUE(line.contains("--quiet"));
  EXPECT_FALSE(line.contains("--help"));
}

TEST(CommandLine, ErrorsNameTheArgumentAndTheHelp) {
  EXPECT_EQ(error_of([](fabcore::CommandLine& l) { l.next(); l.value(); }, {"--out"}),
            "--out needs a value (see tool --help)");
  EXPECT_EQ(error_of([](fabcore::CommandLine& l) { l.next(); l.integer(1); }, {"--threads", "0"}),
            "--threads 0: must be an integer in 1..100000000 (see tool --help)");
  EXPECT_EQ(error_of([](fabcore::CommandLine& l) { l.next(); l.integer(1); }, {"--threads", "2x"}),
            "--threads 2x: must be an integer in 1..100000000 (see tool --help)");
  EXPECT_EQ(error_of([](fabcore::CommandLine& l) { l.next(); l.number(); }, {"--scale", "inf"}),
            "--scale expects a number, got 'inf' (see tool --help)");
  EXPECT_EQ(error_of([](fabcore::CommandLine& l) { l.next(); l.numbers(); }, {"--sizes", "1,,2"}),
            "--sizes expects comma-separated numbers, got '1,,2' (see tool --help)");
  EXPECT_EQ(error_of([](fabcore::CommandLine& l) { l.next(); l.unknown_option("tool run"); }, {"--frob"}),
            "unknown option '--frob' for tool run (see tool --help)");
}

TEST(StageTimer, AddsItsScopeOnceToItsStage) {
  fabcore::StageSeconds stages;
  stages.add("first", 1.0);
  double after_stop = 0.0, outer = 0.0;
  {
    const fabcore::Clock::time_point before = fabcore::Clock::now();
    fabcore::StageTimer timer(stages.slot("first"));
    stages.add("second", 1.5);  // a later stage leaves the running timer's counter in place
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    timer.stop();
    outer = fabcore::seconds_since(before);
    after_stop = stages.list()[0].second;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const auto list = stages.list();
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list[0].first, "first");
  // The sleep before stop() counted, within the time measured around it; nothing after.
  EXPECT_GE(after_stop, 1.0 + 0.020);
  EXPECT_LE(after_stop, 1.0 + outer);
  EXPECT_EQ(list[0].second, after_stop);
  EXPECT_EQ(list[1].second, 1.5);
  EXPECT_EQ(stages.total(), list[0].second + 1.5);
}
