// Errors of the engine. Everything a user can get wrong (a file, a parameter, a size over a
// device limit) is reported as one of these, with a message that names the thing and the
// problem. Tools catch them at the top level, print the message and exit non-zero.
#pragma once

#include <stdexcept>
#include <string>

namespace strata {

/// Base of every error the engine throws on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Malformed or unusable input: a file, a scene entry, a command-line value.
/// what() is "<source>: <problem>".
class InputError : public Error {
 public:
  InputError(const std::string& source, const std::string& problem)
      : Error(source + ": " + problem), source_(source), problem_(problem) {}
  const std::string& source() const { return source_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string source_;
  std::string problem_;
};

/// A malformed command line: an unknown option, an option without its value, a value that
/// does not parse or is out of the option's range. Tools exit with code 2 for it (1 for
/// every other InputError and DeviceLimitError: see README "Exit codes").
class UsageError : public InputError {
 public:
  using InputError::InputError;
};

/// A request the device cannot honour (a size over a limit, a missing feature).
class DeviceLimitError : public Error {
 public:
  using Error::Error;
};

}  // namespace strata
