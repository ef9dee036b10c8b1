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

/// A piece of the user's input quoted in a message: at most `max` characters (then "..."), so
/// that a 200 KB token does not become a 200 KB message.
inline std::string excerpt(const std::string& text, std::size_t max = 80) {
  return text.size() <= max ? text : text.substr(0, max) + "...";
}

}  // namespace plcbc
