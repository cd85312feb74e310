#pragma once
// Many frames at once. Frames are independent once the operation log exists, so the times are
// split into contiguous runs, one per thread, each with its own FrameBuilder replaying the log
// forward. The frames do not depend on the thread count (each depends on t alone).

#include <functional>
#include <vector>

#include "frames/frame_builder.h"

namespace metamorph {

/// Calls `consume(index, frame)` for the frame at every `times[index]`, from up to `threads`
/// worker threads at once (0: one per core). `consume` must be thread-safe. An exception from
/// any worker is rethrown after all workers stopped.
void for_each_frame(const MorphProblem& problem, const OperationLog& log,
                    const std::vector<double>& times, const FrameOptions& options, int threads,
                    const std::function<void(std::size_t, Frame&&)>& consume);

/// The same for a patched surface (SurfaceFrameBuilder per worker).
void for_each_frame(const SurfaceMorph& morph, const std::vector<double>& times,
                    const FrameOptions& options, int threads,
                    const std::function<void(std::size_t, Frame&&)>& consume);

}  // namespace metamorph
