#pragma once
// The I/O floor of a morph job (issue 20): what any program that morphs these two files into
// binary PLY frames must do at least — parse both inputs and write frame_count + 1 frames of
// the larger mesh — timed the way `metamorph morph` does it (frames written from the same
// number of threads). The job's time divided by this floor, measured in the same run on the
// same machine, is a ratio that does not depend on how loaded the machine is (much).

#include <filesystem>
#include <string>

namespace metamorph {

struct IoFloor {
  double seconds = 0.0;            ///< parse both inputs + write every frame
  double cpu_seconds = 0.0;        ///< the same, user + system time of all threads
  std::uintmax_t frame_bytes = 0;  ///< all frame files together
  int vertices = 0;                ///< of the larger mesh (the one written)
};

/// Measures the floor into `folder` (created, emptied afterwards) and checks what it wrote:
/// every frame file has the same size and the first and last re-read equal to the mesh.
/// \pre frame_count >= 1
/// \throw std::runtime_error when a written frame does not read back equal (the measure would
///        be of something else)
IoFloor measure_io_floor(const std::filesystem::path& source, const std::filesystem::path& target,
                         int frame_count, int threads, const std::filesystem::path& folder);

/// User + system time this process has used so far, all threads (getrusage).
double process_cpu_seconds();

/// The machine's load averages (1, 5, 15 min) as "a b c", from /proc/loadavg.
std::string load_average();

}  // namespace metamorph
