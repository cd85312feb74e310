#include "closed_run.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "frames/morph_file.h"
#include "io/mesh_io.h"
#include "mesh/mesh_topology.h"
#include "pipeline/morph_job.h"

namespace metamorph {
namespace {

std::string file_bytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

}  // namespace

ClosedRow run_closed(const std::string& name, const std::filesystem::path& source,
                     const std::filesystem::path& target,
                     const std::optional<std::filesystem::path>& pairs, int frames, int threads) {
  MorphJob job;
  job.source = source;
  job.target = target;
  job.pairs = pairs;
  job.frames = frames;
  job.threads = threads;
  const std::filesystem::path scratch =
      std::filesystem::temp_directory_path() / ("metamorph_bench_" + std::to_string(::getpid()));
  job.output = scratch / "job";
  ClosedRow row{name, {}, 0.0, 0.0, 0.0, {}, {}};
  row.floor = measure_io_floor(source, target, frames, threads, scratch / "floor");
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = process_cpu_seconds();
  row.stats = run_morph_job(job);
  row.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  row.cpu = process_cpu_seconds() - cpu0;
  row.load = load_average();
  char last[32];
  std::snprintf(last, sizeof last, "frame_%04d.ply", frames);
  if (!same_mesh(read_mesh(job.output / "frame_0000.ply"), read_mesh(source)) ||
      !same_mesh(read_mesh(job.output / last), read_mesh(target))) {
    std::fprintf(stderr, "%s: end frame is not exact\n", name.c_str());
    std::exit(1);
  }
  const int m = row.stats["source"]["vertices"], n = row.stats["target"]["vertices"];
  const int k = row.stats["matched_vertices"];
  int steiner = row.stats["steiner_vertices"]["source"].get<int>() +
                row.stats["steiner_vertices"]["target"].get<int>();
  for (const auto& f : row.stats["frames"]) {
    const int v = f["vertices"];
    if (v < std::min(m, n) || v > m + n + steiner - k) {
      std::fprintf(stderr, "%s: vertex count %d outside the bounds\n", name.c_str(), v);
      std::exit(1);
    }
  }
  {
    const int middle = frames / 2;
    const double t = static_cast<double>(middle) / frames;  // as regular_frame_times
    const auto t1 = std::chrono::steady_clock::now();
    write_mesh(scratch / "extract.ply",
               read_morph_file(job.output / "morph.morph").frame_at(t).mesh);
    row.extract = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    char frame[32];
    std::snprintf(frame, sizeof frame, "frame_%04d.ply", middle);
    if (file_bytes(scratch / "extract.ply") != file_bytes(job.output / frame)) {
      std::fprintf(stderr, "%s: the extracted frame differs from the job's\n", name.c_str());
      std::exit(1);
    }
  }
  // The same number of frame files, the floor's of the larger input.
  if (row.stats["frames"].size() != static_cast<std::size_t>(frames) + 1 ||
      row.floor.vertices != std::max(m, n)) {
    std::fprintf(stderr, "%s: the floor and the job wrote different things\n", name.c_str());
    std::exit(1);
  }
  std::filesystem::remove_all(scratch);
  return row;
}

}  // namespace metamorph
