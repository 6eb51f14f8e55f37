// printf-style formatting of one number, for the tables and messages of the command-line
// front ends (run, check, verify).
#pragma once

#include <cstdio>
#include <string>

namespace biofab::detail {

inline std::string format(const char* pattern, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, pattern, value);
  return buffer;
}

}  // namespace biofab::detail
