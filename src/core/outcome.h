#pragma once
// A step's result, or why there is none, for the steps a caller answers by trying differently
// (fewer automatic features, another feature choice, another base, one disk or several
// patches): the failure is a value the caller looks at, not an exception it steers by. A
// caller with nothing else to try raises it as the InputError it describes (take()).

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <variant>

#include "core/errors.h"

namespace metamorph {

/// What an InputError would say: the file the problem concerns (may be empty) and the problem.
struct Failure {
  std::filesystem::path file;
  std::string problem;

  /// The one-line message ("file: problem"), as InputError::what() reads.
  std::string message() const { return InputError(file, problem).what(); }
  [[noreturn]] void raise() const { throw InputError(file, problem); }
};

template <class T>
class [[nodiscard]] Outcome {
 public:
  Outcome(T value) : state_(std::move(value)) {}            // NOLINT: implicit, as a result
  Outcome(Failure failure) : state_(std::move(failure)) {}  // NOLINT: implicit, as a result

  bool ok() const { return state_.index() == 0; }
  /// \pre ok()
  T& operator*() { return std::get<0>(state_); }
  const T& operator*() const { return std::get<0>(state_); }
  T* operator->() { return &std::get<0>(state_); }
  /// \pre !ok()
  const Failure& failure() const { return std::get<1>(state_); }

  /// The value.
  /// \throw InputError (the failure) when there is none
  T take() && {
    if (!ok()) failure().raise();
    return std::move(std::get<0>(state_));
  }

 private:
  std::variant<T, Failure> state_;
};

/// A step that makes nothing but may fail: no value, or the Failure.
using Status = std::optional<Failure>;

}  // namespace metamorph
