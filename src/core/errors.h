#pragma once
// The small exception hierarchy of metamorph (modelled on pmp-library's exceptions.h).
// Every failure that a user can cause is an InputError (exit code 1) or a UsageError (exit
// code 2); an InternalError means metamorph itself broke an invariant and is a bug.

#include <filesystem>
#include <stdexcept>
#include <string>

namespace metamorph {

/// A problem with an input file or the data in it. what() is one line: "FILE: problem".
class InputError : public std::runtime_error {
 public:
  InputError(const std::filesystem::path& file, const std::string& problem)
      : std::runtime_error(file.empty() ? problem : file.string() + ": " + problem),
        file_(file),
        problem_(problem) {}
  explicit InputError(const std::string& problem) : InputError(std::filesystem::path(), problem) {}
  const std::filesystem::path& file() const { return file_; }
  const std::string& problem() const { return problem_; }

 private:
  std::filesystem::path file_;
  std::string problem_;
};

/// Valid input that this version cannot handle yet (for example a closed mesh).
class NotSupportedError : public InputError {
 public:
  using InputError::InputError;
};

/// A bad option or option value (command line or options struct).
class UsageError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// A broken internal invariant: always a bug in metamorph, never the user's fault.
class InternalError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

}  // namespace metamorph
