// Error types of the toolkit. Every failure a user can act on is one of these, with a
// message that names the input (file, line, field) and the fix. Command-line front ends
// catch them, print one line, and exit with status 2 (InputError) or 3 (NumericalError).
#pragma once

#include <stdexcept>
#include <string>

namespace fabcore {

class Error : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

// Bad input: a file, a field, an argument or a mesh the method cannot take.
class InputError : public Error {
public:
  using Error::Error;
};

// A numerical failure: a matrix that is not positive definite, a quantity that diverged.
class NumericalError : public Error {
public:
  using Error::Error;
};

// Exit status a command-line front end returns for each error kind.
inline int exit_status(const Error& error) {
  return dynamic_cast<const NumericalError*>(&error) != nullptr ? 3 : 2;
}

}  // namespace fabcore
