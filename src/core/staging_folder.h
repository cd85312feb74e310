#pragma once
// Atomic output folders: everything is written into a temporary sibling folder, which replaces
// the real one only when the whole output is complete, so a failed or interrupted run never
// leaves a half-written folder behind.

#include <unistd.h>

#include <filesystem>
#include <optional>
#include <string>
#include <system_error>

#include "core/errors.h"
#include "core/interrupt_cleanup.h"

namespace metamorph {

/// The temporary sibling in which `output` is staged by this process.
inline std::filesystem::path staging_path_for(const std::filesystem::path& output) {
  const std::filesystem::path absolute = std::filesystem::absolute(output);
  return absolute.parent_path() /
         (absolute.filename().string() + ".tmp-" + std::to_string(::getpid()));
}

/// `error` with a file inside the staging folder of `output` named as the file it becomes, so a
/// message names the user's output and not a temporary that no longer exists.
inline InputError named_by_output(const InputError& error, const std::filesystem::path& output) {
  const std::string staged = staging_path_for(output).string(), file = error.file().string();
  if (file.rfind(staged, 0) != 0) return error;
  return InputError(output.string() + file.substr(staged.size()), error.problem());
}

/// A temporary folder beside the output that is removed unless committed.
class StagingFolder {
 public:
  explicit StagingFolder(const std::filesystem::path& output)
      : output_(std::filesystem::absolute(output)) {
    namespace fs = std::filesystem;
    path_ = staging_path_for(output);
    std::error_code ec;
    fs::remove_all(path_, ec);
    if (!fs::create_directories(path_, ec) || ec)
      throw InputError(output, "cannot create the output folder (" + ec.message() + ")");
    remove_on_interrupt_.emplace(path_);
  }
  ~StagingFolder() {
    if (!committed_) {
      std::error_code ec;
      std::filesystem::remove_all(path_, ec);
    }
  }
  const std::filesystem::path& path() const { return path_; }
  void commit() {
    namespace fs = std::filesystem;
    const DeferInterrupts defer;  // the swap below is not interrupted halfway
    std::error_code ec;
    fs::path old;
    if (fs::exists(output_, ec)) {
      old = output_.parent_path() /
            (output_.filename().string() + ".old-" + std::to_string(::getpid()));
      fs::rename(output_, old, ec);
      if (ec)
        throw InputError(output_,
                         "cannot replace the existing output folder (" + ec.message() + ")");
    }
    fs::rename(path_, output_, ec);
    if (ec) {
      std::error_code restore;
      if (!old.empty()) fs::rename(old, output_, restore);  // the previous output survives
      throw InputError(output_,
                       "cannot move the finished output into place (" + ec.message() + ")");
    }
    committed_ = true;
    remove_on_interrupt_.reset();
    if (!old.empty()) fs::remove_all(old, ec);
  }

 private:
  std::filesystem::path output_;
  std::filesystem::path path_;
  bool committed_ = false;
  std::optional<RemoveOnInterrupt> remove_on_interrupt_;
};

}  // namespace metamorph
