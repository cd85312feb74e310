#pragma once
// One closed pair morphed end to end as `metamorph morph` runs it (a library call writing
// binary PLY frames into a scratch folder), with the I/O floor of the same pair measured just
// before it, and the results checked (end frames exact, vertex counts within bounds) before
// anything is reported: a failed check exits the benchmark with status 1. Also times what
// `metamorph extract --at t` does for the middle frame (read the morph file, build the frame,
// write it) and checks that it wrote the job's frame byte for byte.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "io_floor.h"

namespace metamorph {

struct ClosedRow {
  std::string name;
  nlohmann::json stats;  ///< the job's stats.json
  double wall = 0.0;     ///< the job's wall time, s
  double cpu = 0.0;      ///< the job's user + system time, all threads, s
  double extract = 0.0;  ///< one middle frame from the job's morph file, as `metamorph extract`
  IoFloor floor;         ///< measured right before the job
  std::string load;      ///< load averages when the job ended
};

ClosedRow run_closed(const std::string& name, const std::filesystem::path& source,
                     const std::filesystem::path& target,
                     const std::optional<std::filesystem::path>& pairs, int frames, int threads);

}  // namespace metamorph
