// The command-line reader both tools parse their arguments with: options and their
// values, flags and positional arguments, read left to right. Every error is a
// fabcore::InputError naming the argument, the rule and where help is, e.g.
// "--threads 0: must be an integer in 1..100000000 (see biofab --help)".
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace fabcore {

class CommandLine {
public:
  // `arguments` without the program name; reading starts at `first` (past the command word).
  // `help` completes every message, e.g. "see biofab --help".
  CommandLine(std::vector<std::string> arguments, std::string help, std::size_t first = 0);

  // Moves to the next argument; false at the end.
  bool next();
  const std::string& current() const;
  bool is(const char* name) const { return current() == name; }
  // The current argument looks like an option (starts with '-').
  bool is_option() const;
  // Any of the remaining (or already read) arguments equals `name`.
  bool contains(const char* name) const;

  // The value after the current option (consumed). Error when there is none.
  const std::string& value();
  // The value as a finite number, as an integer in [minimum, maximum], or as a
  // comma-separated list of finite numbers.
  double number();
  long integer(long minimum, long maximum = 100000000);
  std::vector<double> numbers();

  // Throws InputError(message + " (" + help + ")").
  [[noreturn]] void fail(const std::string& message) const;
  // "unknown option '<current>' for <command>".
  [[noreturn]] void unknown_option(const std::string& command) const;

private:
  std::vector<std::string> arguments_;
  std::string help_;
  std::size_t position_;  // one past the current argument
  std::string option_;    // the option whose value is being read
};

}  // namespace fabcore
