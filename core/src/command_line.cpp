#include "fabcore/command_line.h"

#include "fabcore/error.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <utility>

namespace fabcore {

CommandLine::CommandLine(std::vector<std::string> arguments, std::string help, std::size_t first)
    : arguments_(std::move(arguments)), help_(std::move(help)), position_(first) {}

bool CommandLine::next() {
  if (position_ >= arguments_.size()) return false;
  option_ = arguments_[position_++];
  return true;
}

const std::string& CommandLine::current() const { return arguments_[position_ - 1]; }

bool CommandLine::is_option() const {
  const std::string& argument = current();
  return argument.size() > 1 && argument[0] == '-';
}

bool CommandLine::contains(const char* name) const {
  for (const std::string& argument : arguments_)
    if (argument == name) return true;
  return false;
}

const std::string& CommandLine::value() {
  if (position_ >= arguments_.size()) fail(option_ + " needs a value");
  return arguments_[position_++];
}

double CommandLine::number() {
  const std::string& text = value();
  char* end = nullptr;
  const double result = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(result))
    fail(option_ + " expects a number, got '" + text + "'");
  return result;
}

long CommandLine::integer(long minimum, long maximum) {
  const std::string& text = value();
  char* end = nullptr;
  const long result = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || end != text.c_str() + text.size() || result < minimum || result > maximum)
    fail(option_ + " " + text + ": must be an integer in " + std::to_string(minimum) + ".." + std::to_string(maximum));
  return result;
}

std::vector<double> CommandLine::numbers() {
  const std::string list = value();
  std::vector<double> result;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    const std::string item = list.substr(start, comma - start);
    char* end = nullptr;
    const double number = std::strtod(item.c_str(), &end);
    if (item.empty() || end != item.c_str() + item.size() || !std::isfinite(number))
      fail(option_ + " expects comma-separated numbers, got '" + list + "'");
    result.push_back(number);
    start = comma + 1;
  }
  return result;
}

void CommandLine::fail(const std::string& message) const { throw InputError(message + " (" + help_ + ")"); }

void CommandLine::unknown_option(const std::string& command) const {
  fail("unknown option '" + current() + "' for " + command);
}

}  // namespace fabcore
