#include "core/interrupt_cleanup.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstring>

namespace metamorph {
namespace {

constexpr int kSlots = 16;
constexpr std::size_t kPathBytes = 4096;

// Plain static storage the handler can read without allocating or locking.
char g_paths[kSlots][kPathBytes];
char g_moved_paths[kSlots][kPathBytes + 16];  // where the handler moves the path before removing it
std::atomic<bool> g_claimed[kSlots];          // a RemoveOnInterrupt owns the slot
std::atomic<bool> g_used[kSlots];             // its path is complete: the handler may use it
std::atomic<bool> g_installed{false};

void on_interrupt(int sig) {
  for (int i = 0; i < kSlots; ++i) {
    if (!g_used[i].load()) continue;
    // Other threads may still be writing files into the folder by its path: moved away first,
    // it gets no new entries while rm empties it (rm would otherwise fail on "Directory not
    // empty" and leave it behind).
    const char* doomed = rename(g_paths[i], g_moved_paths[i]) == 0 ? g_moved_paths[i] : g_paths[i];
    const pid_t child = fork();
    if (child == 0) {
      execl("/bin/rm", "rm", "-rf", "--", doomed, static_cast<char*>(nullptr));
      _exit(127);
    }
    if (child > 0) {
      int status = 0;
      waitpid(child, &status, 0);
    }
  }
  signal(sig, SIG_DFL);
  raise(sig);
}

sigset_t interrupt_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  return set;
}

}  // namespace

void install_interrupt_cleanup() {
  if (g_installed.exchange(true)) return;
  struct sigaction action {};
  action.sa_handler = on_interrupt;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

RemoveOnInterrupt::RemoveOnInterrupt(const std::filesystem::path& path) {
  const std::string text = std::filesystem::absolute(path).string();
  if (text.size() >= kPathBytes) return;
  for (int i = 0; i < kSlots; ++i) {
    bool expected = false;
    // Claim a free slot, then write the path, then publish it to the handler.
    if (!g_claimed[i].compare_exchange_strong(expected, true)) continue;
    std::memcpy(g_paths[i], text.c_str(), text.size() + 1);
    std::memcpy(g_moved_paths[i], text.c_str(), text.size());
    std::memcpy(g_moved_paths[i] + text.size(), ".interrupted", sizeof ".interrupted");
    g_used[i].store(true);
    slot_ = i;
    return;
  }
}

RemoveOnInterrupt::~RemoveOnInterrupt() {
  if (slot_ < 0) return;
  g_used[slot_].store(false);
  g_claimed[slot_].store(false);
}

DeferInterrupts::DeferInterrupts() {
  const sigset_t set = interrupt_signals();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

DeferInterrupts::~DeferInterrupts() {
  const sigset_t set = interrupt_signals();
  pthread_sigmask(SIG_UNBLOCK, &set, nullptr);
}

}  // namespace metamorph
