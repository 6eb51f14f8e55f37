// Small shared pieces of the command-line front ends (run, check, verify): wall-clock
// timing and printf-style formatting of one number.
#pragma once

#include <chrono>
#include <cstdio>
#include <string>

namespace biofab::detail {

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

inline std::string format(const char* pattern, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, pattern, value);
  return buffer;
}

}  // namespace biofab::detail
