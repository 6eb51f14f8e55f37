// Shared pieces of the devfab command tests: the command driven as a user drives it, in a
// fresh folder per test, and small readers of what it writes.
#pragma once

#include "devfab/command.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace devfab_test {

namespace fs = std::filesystem;

inline std::string read(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

inline std::size_t count_lines_starting(const std::string& text, const std::string& start) {
  std::size_t count = 0;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(start, 0) == 0) ++count;
  return count;
}

// The number after "key": in a JSON text (the first occurrence), -1 when absent.
inline double json_number(const std::string& text, const std::string& key) {
  const std::string quoted = "\"" + key + "\": ";
  const std::size_t at = text.find(quoted);
  if (at == std::string::npos) return -1.0;
  const std::size_t start = at + quoted.size();
  const std::size_t end = text.find_first_not_of("-+.0123456789eE", start);
  if (end == start) return -1.0;
  return std::stod(text.substr(start, end - start));
}

// A fresh folder per test, removed after it.
class CommandTest : public ::testing::Test {
protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    folder_ = fs::temp_directory_path() /
              ("devfab_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" + std::to_string(getpid()));
    fs::remove_all(folder_);
    fs::create_directories(folder_);
  }
  void TearDown() override { fs::remove_all(folder_); }
  std::string path(const std::string& name) const { return (folder_ / name).string(); }

  struct Result {
    int status;
    std::string out, err;
  };
  static Result run(const std::vector<std::string>& arguments) {
    std::ostringstream out, err;
    const int status = devfab::devfab_main(arguments, out, err);
    return {status, out.str(), err.str()};
  }
  std::string generated(const std::string& shape) const {
    const std::string file = path(shape + ".obj");
    const Result result = run({"generate", shape, file});
    EXPECT_EQ(result.status, 0) << result.err;
    return file;
  }
  static void expect_one_line_error(const Result& result, int status, const std::string& part) {
    EXPECT_EQ(result.status, status);
    EXPECT_EQ(result.err.rfind("devfab: ", 0), 0u) << result.err;
    EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1) << result.err;
    EXPECT_NE(result.err.find(part), std::string::npos) << result.err;
  }

  fs::path folder_;
};

}  // namespace devfab_test
