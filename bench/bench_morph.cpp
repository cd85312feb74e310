// Benchmark: the paper's Table 1 columns plus seconds per step, for generated disk pairs, the
// real head pair, and the real closed pairs end to end (`metamorph morph` as a library call,
// writing binary PLY frames). Sizes come from argv (default 1000 10000 50000 100000), seeds are
// fixed, and every result is checked (end frames exact, vertex bounds) before it is printed.
//
// usage: bench_morph [--frames N] [--threads T] [--closed-only] [SIZE...]

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

#include "frames/frame_sequence.h"
#include "mesh/generate.h"
#include "mesh/mesh_io.h"
#include "pipeline/morph_job.h"
#include "pipeline/morph_pipeline.h"

using namespace metamorph;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

struct Row {
  std::string name;
  int sv, se, tv, te, matched_v, matched_e, vro, vso, eso_vro, eso_first, eso_second;
  double embed, match, prioritize, schedule, frames;
  int min_v, max_v;
};

bool same_mesh(const TriangleMesh& a, const TriangleMesh& b) {
  if (a.positions != b.positions || a.faces.size() != b.faces.size()) return false;
  auto canon = [](std::vector<Face> f) {
    for (Face& x : f) {
      const int m = static_cast<int>(std::min_element(x.begin(), x.end()) - x.begin());
      x = {x[m], x[(m + 1) % 3], x[(m + 2) % 3]};
    }
    std::sort(f.begin(), f.end());
    return f;
  };
  return canon(a.faces) == canon(b.faces);
}

Row run(const std::string& name, const InputMesh& source, const InputMesh& target, int frame_count,
        int threads) {
  Row r{};
  r.name = name;
  auto t0 = Clock::now();
  const DiskPatchPair pair = embed_disk_pair(source, target, std::nullopt);
  r.embed = since(t0);
  t0 = Clock::now();
  const VertexMatching matching = match_disk_pair(source, target, pair);
  r.match = since(t0);
  t0 = Clock::now();
  const MorphProblem problem =
      make_morph_problem(source, target, pair, matching, priority_control_preset("ease"));
  r.prioritize = since(t0);
  t0 = Clock::now();
  const Transformation tr = build_transformation(problem);
  r.schedule = since(t0);
  t0 = Clock::now();
  std::vector<double> times;
  for (int i = 0; i <= frame_count; ++i)
    times.push_back(i == frame_count ? 1.0 : static_cast<double>(i) / frame_count);
  r.min_v = 1 << 30;
  r.max_v = 0;
  const int m = source.mesh.num_vertices(), n = target.mesh.num_vertices(),
            k = problem.matched_vertices;
  std::mutex mutex;
  bool exact_ends = true;
  for_each_frame(problem, tr.log, times, {}, threads, [&](std::size_t i, Frame&& f) {
    const std::lock_guard lock(mutex);
    r.eso_second += f.second_pass_swaps;
    r.min_v = std::min(r.min_v, f.mesh.num_vertices());
    r.max_v = std::max(r.max_v, f.mesh.num_vertices());
    if ((i == 0 && !same_mesh(f.mesh, source.mesh)) ||
        (i + 1 == times.size() && !same_mesh(f.mesh, target.mesh)))
      exact_ends = false;
  });
  if (!exact_ends) {
    std::fprintf(stderr, "%s: end frame is not exact\n", name.c_str());
    std::exit(1);
  }
  r.frames = since(t0);
  if (r.min_v < std::min(m, n) || r.max_v > m + n - k) {
    std::fprintf(stderr, "%s: vertex count outside [min(m,n), m+n-k]\n", name.c_str());
    std::exit(1);
  }
  r.sv = m;
  r.se = source.topology.edges;
  r.tv = n;
  r.te = target.topology.edges;
  r.matched_v = k;
  r.matched_e = tr.stats.matched_edges;
  r.vro = tr.stats.vro;
  r.vso = tr.stats.vso;
  r.eso_vro = tr.stats.eso_vro;
  r.eso_first = tr.stats.eso_first_pass;
  return r;
}

struct ClosedRow {
  std::string name;
  nlohmann::json stats;
  double wall;
};

/// One `metamorph morph` run into a scratch folder; checks the written end frames.
ClosedRow run_closed(const std::string& name, const std::filesystem::path& source,
                     const std::filesystem::path& target,
                     const std::optional<std::filesystem::path>& pairs, int frames, int threads) {
  MorphJob job;
  job.source = source;
  job.target = target;
  job.pairs = pairs;
  job.frames = frames;
  job.threads = threads;
  job.output =
      std::filesystem::temp_directory_path() / ("metamorph_bench_" + std::to_string(::getpid()));
  const auto t0 = Clock::now();
  ClosedRow row{name, run_morph_job(job), 0.0};
  row.wall = since(t0);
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
  std::filesystem::remove_all(job.output);
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 50;
  int threads = 0;
  bool closed_only = false;
  std::vector<int> sizes;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--frames" && i + 1 < argc)
      frames = std::atoi(argv[++i]);
    else if (a == "--threads" && i + 1 < argc)
      threads = std::atoi(argv[++i]);
    else if (a == "--closed-only")
      closed_only = true;
    else
      sizes.push_back(std::atoi(argv[i]));
  }
  if (sizes.empty() && !closed_only) sizes = {1000, 10000, 50000, 100000};
  std::vector<Row> rows;
  for (int size : sizes) {
    // Same size, different random connectivity (seeds 42 and 43).
    const InputMesh s = make_input_mesh(make_random_disk(size, 42), "generated");
    const InputMesh t = make_input_mesh(make_random_disk(size, 43), "generated");
    rows.push_back(run("disk " + std::to_string(size) + " <-> " + std::to_string(size), s, t,
                       frames, threads));
    std::fprintf(stderr, "done %s\n", rows.back().name.c_str());
  }
  const std::filesystem::path models(METAMORPH_SHARED_MODELS);
  if (!closed_only && std::filesystem::exists(models / "face.obj") &&
      std::filesystem::exists(models / "mannequin-devil.off"))
    rows.push_back(run("face -> mannequin-devil", load_input_mesh(models / "face.obj"),
                       load_input_mesh(models / "mannequin-devil.off"), frames, threads));

  std::printf(
      "\n%d frames, %d frame threads (0 = one per core); log+frames is the transformation "
      "(building the "
      "operation log) plus all frames in memory.\n\n",
      frames, threads);
  std::printf(
      "| pair | source V / E | target V / E | matched V | matched E | VRO | VSO | ESO VRO | ESO "
      "1st | "
      "ESO 2nd | V range | embed s | match s | prioritize s | log s | frames s | log+frames s |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Row& r : rows)
    std::printf(
        "| %s | %d / %d | %d / %d | %d | %d | %d | %d | %d | %d | %d | %d-%d | %.3f | %.3f | %.3f "
        "| %.3f | %.3f | %.3f |\n",
        r.name.c_str(), r.sv, r.se, r.tv, r.te, r.matched_v, r.matched_e, r.vro, r.vso, r.eso_vro,
        r.eso_first, r.eso_second, r.min_v, r.max_v, r.embed, r.match, r.prioritize, r.schedule,
        r.frames, r.schedule + r.frames);

  // Closed pairs, end to end as `metamorph morph` runs them (load, layout, embed, schedule, and
  // all frames written as binary PLY), with automatic features and with examples/ pairs.
  const std::filesystem::path examples(METAMORPH_EXAMPLES);
  struct ClosedCase {
    const char *source, *target, *pairs;
  };
  const ClosedCase cases[] = {{"cow.off", "horse.off", "cow-horse.pairs"},
                              {"pig.off", "triceratops.off", "pig-triceratops.pairs"},
                              {"bunny.off", "horse.off", "bunny-horse.pairs"},
                              {"max-planck.obj", "venus.off", "max-planck-venus.pairs"},
                              {"sphere.off", "bunny.off", "sphere-bunny.pairs"}};
  std::vector<ClosedRow> closed;
  for (const ClosedCase& c : cases) {
    if (!std::filesystem::exists(models / c.source) || !std::filesystem::exists(models / c.target))
      continue;
    const std::string base = std::filesystem::path(c.source).stem().string() + " -> " +
                             std::filesystem::path(c.target).stem().string();
    closed.push_back(
        run_closed(base + " (auto)", models / c.source, models / c.target, {}, frames, threads));
    if (c.pairs)
      closed.push_back(run_closed(base + " (pairs)", models / c.source, models / c.target,
                                  examples / c.pairs, frames, threads));
    std::fprintf(stderr, "done %s\n", closed.back().name.c_str());
  }
  if (closed.empty()) return 0;
  std::printf(
      "\nClosed pairs, end to end: %d frames written as binary PLY (the time a user waits).\n\n",
      frames);
  std::printf(
      "| pair | source V / E | target V / E | features | Steiner | matched V | matched E | VRO | "
      "VSO | ESO VRO | ESO 1st | ESO 2nd | V range | load s | layout s | embed s | schedule s | "
      "frames s | total s |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const ClosedRow& r : closed) {
    const auto& st = r.stats;
    int lo = 1 << 30, hi = 0;
    for (const auto& f : st["frames"]) {
      lo = std::min(lo, f["vertices"].get<int>());
      hi = std::max(hi, f["vertices"].get<int>());
    }
    const auto& sec = st["seconds"];
    std::printf(
        "| %s | %d / %d | %d / %d | %zu | %d | %d | %d | %d | %d | %d | %d | %lld | %d-%d | %.3f | "
        "%.3f | %.3f | %.3f | %.3f | %.3f |\n",
        r.name.c_str(), st["source"]["vertices"].get<int>(), st["source"]["edges"].get<int>(),
        st["target"]["vertices"].get<int>(), st["target"]["edges"].get<int>(), st["corners"].size(),
        st["steiner_vertices"]["source"].get<int>() + st["steiner_vertices"]["target"].get<int>(),
        st["matched_vertices"].get<int>(), st["matched_edges"].get<int>(), st["vro"].get<int>(),
        st["vso"].get<int>(), st["eso_vro"].get<int>(), st["eso_first_pass"].get<int>(),
        st["eso_second_pass"].get<long long>(), lo, hi, sec["load"].get<double>(),
        sec["layout"].get<double>(), sec["embed"].get<double>(), sec["schedule"].get<double>(),
        sec["frames"].get<double>(), r.wall);
  }
  return 0;
}
