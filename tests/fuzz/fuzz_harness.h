#pragma once
// What every harness does with an exception: a user's bad input (InputError, UsageError) is the
// expected answer to garbage; anything else (InternalError, std::bad_alloc, a standard library
// exception) is a finding, so the harness aborts and libFuzzer saves the input.

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>

#include "core/errors.h"

namespace metamorph::fuzz {

template <class Body>
void expect_clean_failure_or_success(Body&& body) {
  try {
    body();
  } catch (const InputError& e) {
    const std::string what = e.what();
    if (what.find('\n') != std::string::npos) {
      std::fprintf(stderr, "a message of more than one line: %s\n", what.c_str());
      std::abort();
    }
  } catch (const UsageError&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "finding: %s\n", e.what());
    std::abort();
  }
}

/// A folder of this process for the files a harness must write (readers take paths), under
/// $TMPDIR (scripts/fuzz points it at a RAM folder it removes afterwards).
inline const std::filesystem::path& scratch_folder() {
  static const std::filesystem::path folder = [] {
    std::filesystem::path p =
        std::filesystem::temp_directory_path() / ("metamorph-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(p);
    return p;
  }();
  return folder;
}

}  // namespace metamorph::fuzz
