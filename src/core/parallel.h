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

/// The same for items of very different cost (patches of a layout): they start in decreasing
/// order of `costs[i]`, so a big item does not run last on one core while the others idle.
/// Every item runs; the exception of the lowest failing index i is rethrown, so a failure reads
/// the same whatever the thread count and timing.
inline void parallel_for_largest_first(const std::vector<double>& costs, int threads,
                                       const std::function<void(std::size_t)>& work) {
  std::vector<std::size_t> order(costs.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return costs[a] > costs[b]; });
  std::vector<std::exception_ptr> failures(costs.size());
  parallel_for(order.size(), threads, [&](std::size_t k) {
    try {
      work(order[k]);
    } catch (...) {
      failures[order[k]] = std::current_exception();
    }
  });
  for (const std::exception_ptr& failure : failures)
    if (failure) std::rethrow_exception(failure);
}

}  // namespace metamorph
