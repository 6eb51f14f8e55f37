// printf-style formatting of one number, for the tables and messages of the command-line
// front ends (run, check, verify), and the escaping of text in their SVG pictures.
#pragma once

#include <cstdio>
#include <string>

namespace biofab::detail {

inline std::string format(const char* pattern, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, pattern, value);
  return buffer;
}

// `text` with &, <, > and " escaped for SVG (XML) text and attribute values.
inline std::string xml_escaped(const std::string& text) {
  std::string result;
  for (char c : text) {
    if (c == '&') result += "&amp;";
    else if (c == '<') result += "&lt;";
    else if (c == '>') result += "&gt;";
    else if (c == '"') result += "&quot;";
    else result += c;
  }
  return result;
}

}  // namespace biofab::detail
