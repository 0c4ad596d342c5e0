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

/// A request the device cannot honour (a size over a limit, a missing feature).
class DeviceLimitError : public Error {
 public:
  using Error::Error;
};

}  // namespace strata
