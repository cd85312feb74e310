#include "frames/frame_sequence.h"

#include <algorithm>
#include <exception>
#include <mutex>
#include <numeric>
#include <thread>

namespace metamorph {

namespace {

/// Runs `frames(begin, end, order)` on contiguous runs of the time-sorted frame order.
void split_frames(
    const std::vector<double>& times, int threads,
    const std::function<void(const std::vector<std::size_t>&, std::size_t, std::size_t)>& run) {
  std::vector<std::size_t> order(times.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return times[a] < times[b]; });
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads =
      static_cast<int>(std::min<std::size_t>(threads, std::max<std::size_t>(1, order.size() / 2)));

  // Equal runs of the sorted times; a later run first replays the log up to its start, which
  // costs far less than building its frames.
  std::vector<std::size_t> bounds{0};
  for (int k = 1; k < threads; ++k) bounds.push_back(order.size() * k / threads);
  bounds.push_back(order.size());

  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto work = [&](std::size_t begin, std::size_t end) {
    try {
      run(order, begin, end);
    } catch (...) {
      const std::lock_guard lock(failure_mutex);
      if (!failure) failure = std::current_exception();
    }
  };
  if (threads == 1) {
    work(0, order.size());
  } else {
    std::vector<std::thread> pool;
    for (int k = 0; k < threads; ++k) pool.emplace_back(work, bounds[k], bounds[k + 1]);
    for (std::thread& t : pool) t.join();
  }
  if (failure) std::rethrow_exception(failure);
}

}  // namespace

void for_each_frame(const MorphProblem& problem, const OperationLog& log,
                    const std::vector<double>& times, const FrameOptions& options, int threads,
                    const std::function<void(std::size_t, Frame&&)>& consume) {
  split_frames(times, threads,
               [&](const std::vector<std::size_t>& order, std::size_t begin, std::size_t end) {
                 FrameBuilder builder(problem, log, options);
                 for (std::size_t k = begin; k < end; ++k)
                   consume(order[k], builder.frame_at(times[order[k]]));
               });
}

void for_each_frame(const SurfaceMorph& morph, const std::vector<double>& times,
                    const FrameOptions& options, int threads,
                    const std::function<void(std::size_t, Frame&&)>& consume) {
  split_frames(times, threads,
               [&](const std::vector<std::size_t>& order, std::size_t begin, std::size_t end) {
                 SurfaceFrameBuilder builder(morph, options);
                 for (std::size_t k = begin; k < end; ++k)
                   consume(order[k], builder.frame_at(times[order[k]]));
               });
}

}  // namespace metamorph
