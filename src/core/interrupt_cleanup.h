#pragma once
// Atomic outputs also under SIGINT and SIGTERM: a process that is interrupted does not unwind,
// so temporary output folders would stay behind. Folders registered here are removed by the
// signal handler (with fork + exec of rm, which is async-signal-safe, unlike the filesystem
// library), and then the signal takes its default course, so the exit status says "interrupted".

#include <filesystem>

namespace metamorph {

/// Installs the SIGINT/SIGTERM handler (idempotent). Without it, registration does nothing.
void install_interrupt_cleanup();

/// While alive, `path` is removed if the process is interrupted.
class RemoveOnInterrupt {
 public:
  explicit RemoveOnInterrupt(const std::filesystem::path& path);
  ~RemoveOnInterrupt();
  RemoveOnInterrupt(const RemoveOnInterrupt&) = delete;
  RemoveOnInterrupt& operator=(const RemoveOnInterrupt&) = delete;

 private:
  int slot_ = -1;
};

/// Defers SIGINT/SIGTERM while alive (for the few renames that put a finished output in place).
class DeferInterrupts {
 public:
  DeferInterrupts();
  ~DeferInterrupts();
  DeferInterrupts(const DeferInterrupts&) = delete;
  DeferInterrupts& operator=(const DeferInterrupts&) = delete;
};

}  // namespace metamorph
