#pragma once
// Independent work items on a few threads, with deterministic errors: every item runs (or is
// skipped once an earlier one failed), and the exception of the lowest failing index is
// rethrown, so a failure reads the same whatever the thread count.

#include <algorithm>
#include <atomic>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace metamorph {

/// Calls work(i) for every i in [0, count) from up to `threads` threads (0: one per core).
inline void parallel_for(std::size_t count, int threads,
                         const std::function<void(std::size_t)>& work) {
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(threads), count));
  std::atomic<std::size_t> next{0};
  std::mutex failure_mutex;
  std::size_t failed_at = count;
  std::exception_ptr failure;
  auto run = [&] {
    for (std::size_t i; (i = next++) < count;) {
      {
        const std::lock_guard lock(failure_mutex);
        if (failed_at < i) return;  // an earlier item failed: its error is the one to report
      }
      try {
        work(i);
      } catch (...) {
        const std::lock_guard lock(failure_mutex);
        if (i < failed_at) failed_at = i, failure = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  for (int k = 1; k < threads; ++k) pool.emplace_back(run);
  run();
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace metamorph
