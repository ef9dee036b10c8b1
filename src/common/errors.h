#pragma once
#include <stdexcept>
#include <string>

namespace plcbc {

/// Bad user input: a malformed file, a missing or mis-sized field, a problem that cannot be
/// solved as posed. The message names the field or the cause; the CLI prints it and exits 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A numerical failure inside a solver that the input did not obviously cause.
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace plcbc
