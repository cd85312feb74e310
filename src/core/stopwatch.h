#pragma once
// Wall-clock seconds for the stages' timings (stats.json `seconds`).

#include <chrono>

namespace metamorph {

using SteadyClock = std::chrono::steady_clock;

/// Seconds elapsed since `start` on the steady clock.
inline double seconds_since(SteadyClock::time_point start) {
  return std::chrono::duration<double>(SteadyClock::now() - start).count();
}

}  // namespace metamorph
