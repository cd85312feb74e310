// Benchmark: the paper's Table 1 columns plus seconds per step, for generated disk pairs, the
// real head pair, and the real closed pairs end to end (`metamorph morph` as a library call,
// writing binary PLY frames). Sizes come from argv (default 1000 10000 50000 100000), seeds are
// fixed, and every result is checked (end frames exact, vertex bounds) before it is printed.
//
// Also: the kernel limit (the transformation step against inserting the same target vertices and
// edges with CGAL's constrained triangulation, kernel_limit.h) on the real closed pairs, and with
// --series a generated closed pair from 5k to 500k vertices end to end, each size in its own
// process so that its peak memory is its own.
//
// usage: bench_morph [--frames N] [--threads T] [--closed-only] [--series]
//                    [--series-sizes N,N,...] [--max-rss-mib M] [--floor [--repeat R]] [SIZE...]
// --floor runs only max-planck -> venus (pairs file and no flags) R times (default 5) against
// its I/O floor (io_floor.h) and prints the ratio.
// --series-sizes replaces the series' sizes (e.g. 1000000 for the million-vertex pair);
// --max-rss-mib fails the run when a series child's peak memory exceeds M MiB.
//
// Over 500 lines: one program for the four tables (disk pairs, closed pairs, the kernel limit,
// the series), each run and checked by its own function here, the runs beside them.

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "closed_run.h"
#include "core/stopwatch.h"
#include "frames/frame_sequence.h"
#include "io/mesh_io.h"
#include "io/pairs_file.h"
#include "io_floor.h"
#include "kernel_limit.h"
#include "mesh/generate.h"
#include "mesh/mesh_topology.h"
#include "pipeline/closed_preparation.h"
#include "pipeline/disk_pair.h"
#include "pipeline/input_mesh.h"
#include "pipeline/morph_job.h"
#include "pipeline/patch_pipeline.h"

using namespace metamorph;
using Clock = std::chrono::steady_clock;

namespace {

struct Row {
  std::string name;
  int sv, se, tv, te, matched_v, matched_e, vro, vso, eso_vro, eso_first, eso_second;
  double embed, match, prioritize, schedule, frames;
  int min_v, max_v;
};

Row run(const std::string& name, const InputMesh& source, const InputMesh& target, int frame_count,
        int threads) {
  Row r{};
  r.name = name;
  auto t0 = Clock::now();
  SurfacePair pair = embed_disk_pair(source, target, std::nullopt);
  r.embed = seconds_since(t0);
  t0 = Clock::now();
  match_patches(pair);
  r.match = seconds_since(t0);
  t0 = Clock::now();
  const SurfaceMorph morph = make_surface_morph(pair, priority_control_preset("ease"));
  const MorphProblem& problem = morph.patches[0].problem;
  r.prioritize = seconds_since(t0);
  t0 = Clock::now();
  const Transformation tr = build_transformation(problem);
  r.schedule = seconds_since(t0);
  t0 = Clock::now();
  std::vector<double> times;
  for (int i = 0; i <= frame_count; ++i)
    times.push_back(i == frame_count ? 1.0 : static_cast<double>(i) / frame_count);
  r.min_v = 1 << 30;
  r.max_v = 0;
  // The problem's meshes are the inputs with dividing edges split (Steiner vertices); its
  // frames at 0 and 1 are those, the morph job's are the inputs (SurfaceMorph::source_mesh).
  const int m = pair.source.mesh.num_vertices(), n = pair.target.mesh.num_vertices(),
            k = problem.matched_vertices;
  std::mutex mutex;
  bool exact_ends = true;
  for_each_frame(problem, tr.log, times, {}, threads, [&](std::size_t i, Frame&& f) {
    const std::lock_guard lock(mutex);
    r.eso_second += f.second_pass_swaps;
    r.min_v = std::min(r.min_v, f.mesh.num_vertices());
    r.max_v = std::max(r.max_v, f.mesh.num_vertices());
    if ((i == 0 && !same_mesh(f.mesh, pair.source.mesh)) ||
        (i + 1 == times.size() && !same_mesh(f.mesh, pair.target.mesh)))
      exact_ends = false;
  });
  if (!exact_ends) {
    std::fprintf(stderr, "%s: end frame is not exact\n", name.c_str());
    std::exit(1);
  }
  r.frames = seconds_since(t0);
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

struct KernelRow {
  std::string name;
  std::size_t operations = 0;
  double ours_one_thread = 0.0, ours = 0.0;
  KernelLimit cgal;
};

/// The transformation step (build_surface_transformation) on one thread and on all, against
/// CGAL inserting the same target vertices and edges (same layout, embeddings and matching).
KernelRow kernel_row(const std::string& name, const std::filesystem::path& source_file,
                     const std::filesystem::path& target_file,
                     const std::optional<std::filesystem::path>& pairs_file) {
  const InputMesh source = load_input_mesh(source_file), target = load_input_mesh(target_file);
  ClosedLayoutOptions options;
  if (pairs_file) {
    options.pairs =
        read_vertex_pairs(*pairs_file, source.mesh.num_vertices(), target.mesh.num_vertices());
    options.pairs_file = *pairs_file;
  }
  const SurfacePair pair = prepare_closed_pair(source, target, options);
  SurfaceMorph one = make_surface_morph(pair, priority_control_preset("ease"));
  SurfaceMorph all = one;
  KernelRow row;
  row.name = name;
  auto t0 = Clock::now();
  build_surface_transformation(one, {}, 1);
  row.ours_one_thread = seconds_since(t0);
  t0 = Clock::now();
  build_surface_transformation(all, {}, 0);
  row.ours = seconds_since(t0);
  row.operations = one.operation_count();
  if (all.operation_count() != row.operations) {
    std::fprintf(stderr, "%s: the log depends on the thread count\n", name.c_str());
    std::exit(1);
  }
  row.cgal = cgal_kernel_limit(one);
  return row;
}

struct SeriesRow {
  int n = 0;
  nlohmann::json stats;
  long peak_kib = 0;
  double cpu = 0.0;  ///< the child's user + system seconds (all threads)
  std::string load;  ///< load averages when it ended
};

/// A generated closed pair of n vertices each (blobby and ellipsoid, fixed seeds) morphed end
/// to end by `metamorph morph` in a child process: its peak resident memory is its own.
SeriesRow series_row(int n, int frames, int threads) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      ("metamorph_series_" + std::to_string(::getpid()) + "_" + std::to_string(n));
  std::filesystem::create_directories(dir);
  write_mesh(dir / "source.ply", make_random_closed(n, 101, ClosedShape::blobby));
  write_mesh(dir / "target.ply", make_random_closed(n, 102, ClosedShape::ellipsoid));
  std::fflush(nullptr);
  const pid_t child = ::fork();
  if (child == 0) {
    MorphJob job;
    job.source = dir / "source.ply";
    job.target = dir / "target.ply";
    job.output = dir / "out";
    job.frames = frames;
    job.threads = threads;
    try {
      run_morph_job(job);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "series %d: %s\n", n, e.what());
      ::_exit(1);
    }
    ::_exit(0);
  }
  int status = 0;
  struct rusage usage {};
  if (child < 0 || ::wait4(child, &status, 0, &usage) < 0 || !WIFEXITED(status) ||
      WEXITSTATUS(status) != 0) {
    std::fprintf(stderr, "series %d: the morph failed\n", n);
    std::exit(1);
  }
  SeriesRow row;
  row.n = n;
  row.peak_kib = usage.ru_maxrss;
  row.cpu = static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
            1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
  row.load = load_average();
  {
    std::ifstream in(dir / "out" / "stats.json");
    row.stats = nlohmann::json::parse(in);
  }
  char last[32];
  std::snprintf(last, sizeof last, "frame_%04d.ply", frames);
  if (!same_mesh(read_mesh(dir / "out" / "frame_0000.ply"), read_mesh(dir / "source.ply")) ||
      !same_mesh(read_mesh(dir / "out" / last), read_mesh(dir / "target.ply"))) {
    std::fprintf(stderr, "series %d: end frame is not exact\n", n);
    std::exit(1);
  }
  std::filesystem::remove_all(dir);
  return row;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

/// --floor: max-planck -> venus with examples/max-planck-venus.pairs and with no flags, each
/// `repeat` times, every run right after its own I/O floor (the goals are ratios of
/// the two, which a busy machine distorts less than seconds). Medians, min-max in brackets.
void print_floor_table(const std::filesystem::path& models, const std::filesystem::path& examples,
                       int frames, int threads, int repeat) {
  const std::filesystem::path source = models / "max-planck.obj", target = models / "venus.off";
  if (!std::filesystem::exists(source) || !std::filesystem::exists(target)) {
    std::fprintf(stderr, "--floor: %s or %s is missing\n", source.c_str(), target.c_str());
    std::exit(77);
  }
  const char* stages[] = {"load",     "layout",   "features", "embed",      "priorities",
                          "schedule", "geomorph", "frames",   "morph_file", "popping"};
  std::printf(
      "\nmax-planck -> venus end to end, %d binary PLY frames, %d runs each, every run after "
      "its own I/O floor (parse both inputs, write the frames of the larger one); median "
      "[min-max]; CPU = user + system time of all threads (less sensitive to other processes "
      "than wall time); extract = read the morph file, build the middle frame, write it (checked "
      "equal to the job's); load = load averages (1/5/15 min) before the first and after the last "
      "run.\n\n",
      frames + 1, repeat);
  std::printf(
      "| case | job s | floor s | job / floor | job CPU s | floor CPU s | CPU job / floor | "
      "extract 1 frame s | load before | load after |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  std::vector<std::vector<double>> stage_rows;
  for (const bool with_pairs : {true, false}) {
    const std::string load_before = load_average();
    std::vector<double> wall, floor, ratio, cpu, floor_cpu, cpu_ratio, extract;
    std::vector<std::vector<double>> stage(std::size(stages));
    std::string load_after;
    for (int i = 0; i < repeat; ++i) {
      const ClosedRow r =
          run_closed(with_pairs ? "pairs" : "no flags", source, target,
                     with_pairs ? std::optional(examples / "max-planck-venus.pairs") : std::nullopt,
                     frames, threads);
      wall.push_back(r.wall);
      floor.push_back(r.floor.seconds);
      ratio.push_back(r.wall / r.floor.seconds);
      cpu.push_back(r.cpu);
      extract.push_back(r.extract);
      floor_cpu.push_back(r.floor.cpu_seconds);
      cpu_ratio.push_back(r.cpu / r.floor.cpu_seconds);
      for (std::size_t k = 0; k < std::size(stages); ++k)
        stage[k].push_back(r.stats["seconds"].value(stages[k], 0.0));
      load_after = r.load;
    }
    auto cell = [](const std::vector<double>& v, const char* format) {
      char text[128], lo[32], hi[32], mid[32];
      std::snprintf(mid, sizeof mid, format, median(v));
      std::snprintf(lo, sizeof lo, format, *std::min_element(v.begin(), v.end()));
      std::snprintf(hi, sizeof hi, format, *std::max_element(v.begin(), v.end()));
      std::snprintf(text, sizeof text, "%s [%s-%s]", mid, lo, hi);
      return std::string(text);
    };
    std::printf("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n",
                with_pairs ? "examples/max-planck-venus.pairs" : "no flags",
                cell(wall, "%.3f").c_str(), cell(floor, "%.3f").c_str(),
                cell(ratio, "%.1f").c_str(), cell(cpu, "%.2f").c_str(),
                cell(floor_cpu, "%.3f").c_str(), cell(cpu_ratio, "%.1f").c_str(),
                cell(extract, "%.3f").c_str(), load_before.c_str(), load_after.c_str());
    std::vector<double> medians;
    for (const auto& v : stage) medians.push_back(median(v));
    stage_rows.push_back(medians);
  }
  std::printf(
      "\nMedian seconds per stage (stats.json; features is part of layout, priorities of "
      "schedule):\n\n| case |");
  for (const char* s : stages) std::printf(" %s |", s);
  std::printf("\n|---|");
  for (std::size_t k = 0; k < std::size(stages); ++k) std::printf("---|");
  std::printf("\n");
  for (std::size_t c = 0; c < stage_rows.size(); ++c) {
    std::printf("| %s |", c == 0 ? "pairs" : "no flags");
    for (double v : stage_rows[c]) std::printf(" %.3f |", v);
    std::printf("\n");
  }
}

struct Options {
  int frames = 50;
  int threads = 0;
  bool closed_only = false;
  bool series = false;
  std::vector<int> series_sizes = {5000, 10000, 20000, 50000, 100000, 200000, 500000};
  long max_rss_mib = 0;
  int floor_repeat = 0;
  std::vector<int> sizes;
};

/// The options, or nothing after printing the usage (an unknown option, --help among them, ran
/// the whole default benchmark before).
std::optional<Options> parse_options(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--frames" && i + 1 < argc)
      o.frames = std::atoi(argv[++i]);
    else if (a == "--threads" && i + 1 < argc)
      o.threads = std::atoi(argv[++i]);
    else if (a == "--closed-only")
      o.closed_only = true;
    else if (a == "--series")
      o.series = true;
    else if (a == "--series-sizes" && i + 1 < argc) {
      o.series = true;
      o.series_sizes.clear();
      std::istringstream list(argv[++i]);
      for (std::string n; std::getline(list, n, ',');)
        o.series_sizes.push_back(std::atoi(n.c_str()));
    } else if (a == "--floor")
      o.floor_repeat = std::max(o.floor_repeat, 5);
    else if (a == "--repeat" && i + 1 < argc)
      o.floor_repeat = std::atoi(argv[++i]);
    else if (a == "--max-rss-mib" && i + 1 < argc)
      o.max_rss_mib = std::atol(argv[++i]);
    else if (!a.empty() && a.find_first_not_of("0123456789") == std::string::npos)
      o.sizes.push_back(std::atoi(argv[i]));
    else {
      std::fprintf(stderr,
                   "usage: bench_morph [--frames N] [--threads T] [--closed-only] [--series]\n"
                   "                   [--series-sizes N,N,...] [--max-rss-mib M] "
                   "[--floor [--repeat R]] [SIZE...]\n");
      return std::nullopt;
    }
  }
  if (o.sizes.empty() && !o.closed_only) o.sizes = {1000, 10000, 50000, 100000};
  return o;
}

/// Generated disk pairs of each size (same size, different random connectivity: seeds 42 and
/// 43), then the real head pair.
std::vector<Row> disk_rows(const Options& o) {
  std::vector<Row> rows;
  for (int size : o.sizes) {
    const InputMesh s = make_input_mesh(make_random_disk(size, 42), "generated");
    const InputMesh t = make_input_mesh(make_random_disk(size, 43), "generated");
    rows.push_back(run("disk " + std::to_string(size) + " <-> " + std::to_string(size), s, t,
                       o.frames, o.threads));
    std::fprintf(stderr, "done %s\n", rows.back().name.c_str());
  }
  const std::filesystem::path models(METAMORPH_SHARED_MODELS);
  if (!o.closed_only && std::filesystem::exists(models / "face.obj") &&
      std::filesystem::exists(models / "mannequin-devil.off"))
    rows.push_back(run("face -> mannequin-devil", load_input_mesh(models / "face.obj"),
                       load_input_mesh(models / "mannequin-devil.off"), o.frames, o.threads));
  return rows;
}

void print_disk_table(const std::vector<Row>& rows, const Options& o) {
  std::printf(
      "\n%d frames, %d frame threads (0 = one per core); log+frames is the transformation "
      "(building the "
      "operation log) plus all frames in memory.\n\n",
      o.frames, o.threads);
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
}

struct ClosedCase {
  const char *source, *target, *pairs;
};
const ClosedCase kClosedCases[] = {{"cow.off", "horse.off", "cow-horse.pairs"},
                                   {"pig.off", "triceratops.off", "pig-triceratops.pairs"},
                                   {"bunny.off", "horse.off", "bunny-horse.pairs"},
                                   {"max-planck.obj", "venus.off", "max-planck-venus.pairs"},
                                   {"sphere.off", "bunny.off", "sphere-bunny.pairs"}};

std::string case_name(const ClosedCase& c) {
  return std::filesystem::path(c.source).stem().string() + " -> " +
         std::filesystem::path(c.target).stem().string();
}

/// Closed pairs, end to end as `metamorph morph` runs them (load, layout, embed, schedule, and
/// all frames written as binary PLY), with automatic features and with examples/ pairs.
void closed_table(const Options& o) {
  const std::filesystem::path models(METAMORPH_SHARED_MODELS), examples(METAMORPH_EXAMPLES);
  std::vector<ClosedRow> closed;
  for (const ClosedCase& c : kClosedCases) {
    if (!std::filesystem::exists(models / c.source) || !std::filesystem::exists(models / c.target))
      continue;
    const std::string base = case_name(c);
    closed.push_back(run_closed(base + " (auto)", models / c.source, models / c.target, {},
                                o.frames, o.threads));
    if (c.pairs)
      closed.push_back(run_closed(base + " (pairs)", models / c.source, models / c.target,
                                  examples / c.pairs, o.frames, o.threads));
    std::fprintf(stderr, "done %s\n", closed.back().name.c_str());
  }
  if (closed.empty()) return;
  std::printf(
      "\nClosed pairs, end to end: %d frames written as binary PLY (the time a user waits).\n\n",
      o.frames);
  std::printf(
      "| pair | source V / E | target V / E | features | Steiner | matched V | matched E | VRO | "
      "VSO | ESO VRO | ESO 1st | ESO 2nd | V range | load s | layout s | embed s | schedule s | "
      "frames s | total s | floor s | × floor |\n");
  std::printf(
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const ClosedRow& r : closed) {
    const auto& st = r.stats;
    int lo = 1 << 30, hi = 0;
    for (const auto& f : st["frames"]) {
      lo = std::min(lo, f["vertices"].get<int>());
      hi = std::max(hi, f["vertices"].get<int>());
    }
    const auto& sec = st["seconds"];
    std::printf(
        "| %s | %d / %d | %d / %d | %zu | %d | %d | %d | %d | %d | %d | %d | %lld | %d-%d | %.3f "
        "| "
        "%.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.1f |\n",
        r.name.c_str(), st["source"]["vertices"].get<int>(), st["source"]["edges"].get<int>(),
        st["target"]["vertices"].get<int>(), st["target"]["edges"].get<int>(), st["corners"].size(),
        st["steiner_vertices"]["source"].get<int>() + st["steiner_vertices"]["target"].get<int>(),
        st["matched_vertices"].get<int>(), st["matched_edges"].get<int>(), st["vro"].get<int>(),
        st["vso"].get<int>(), st["eso_vro"].get<int>(), st["eso_first_pass"].get<int>(),
        st["eso_second_pass"].get<long long>(), lo, hi, sec["load"].get<double>(),
        sec["layout"].get<double>(), sec["embed"].get<double>(), sec["schedule"].get<double>(),
        sec["frames"].get<double>(), r.wall, r.floor.seconds, r.wall / r.floor.seconds);
  }
}

/// The kernel limit, on the real pairs with the examples' feature pairs.
void kernel_table(const Options& o) {
  const std::filesystem::path models(METAMORPH_SHARED_MODELS), examples(METAMORPH_EXAMPLES);
  std::vector<KernelRow> kernel;
  for (const ClosedCase& c : kClosedCases) {
    if (!std::filesystem::exists(models / c.source) || !std::filesystem::exists(models / c.target))
      continue;
    const std::string base = case_name(c);
    kernel.push_back(kernel_row(base, models / c.source, models / c.target, examples / c.pairs));
    std::fprintf(stderr, "done kernel %s\n", base.c_str());
  }
  if (kernel.empty()) return;
  std::printf(
      "\nThe transformation step against the kernel limit: CGAL's Constrained_triangulation_2 "
      "(exact predicates) inserting the same target vertices and target edges into the source "
      "embedding's vertices, patch by patch, one thread. Ours also removes the source-only "
      "vertices, orders every edit by its stamp, logs it and keeps the triangles well "
      "shaped.\n\n");
  std::printf(
      "| pair | operations | target-only V | target E | ours 1 thread s | CGAL s | ratio | "
      "ours %s s |\n|---|---|---|---|---|---|---|---|\n",
      o.threads == 0 ? "all cores" : "threads");
  for (const KernelRow& r : kernel)
    std::printf("| %s | %zu | %lld | %lld | %.3f | %.3f | %.2f | %.3f |\n", r.name.c_str(),
                r.operations, r.cgal.vertices, r.cgal.constraints, r.ours_one_thread,
                r.cgal.seconds, r.ours_one_thread / r.cgal.seconds, r.ours);
}

void print_series_table(const std::vector<SeriesRow>& rows_n, const Options& o) {
  std::printf(
      "\nGenerated closed pairs (blobby -> ellipsoid, n vertices each, automatic features), end "
      "to end with %d binary PLY frames written, each in its own process. c = total / (n log2 "
      "n), relative to the smallest size: flat means n log n growth.\n\n",
      o.frames);
  std::printf(
      "| n | total s | c | CPU s | peak MiB | corners | patches | load s | layout s | embed s | "
      "schedule s | geomorph s | frames s | popping s | load average |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  const double base_c = rows_n.front().stats["seconds"]["total"].get<double>() /
                        (rows_n.front().n * std::log2(rows_n.front().n));
  for (const SeriesRow& r : rows_n) {
    const auto& sec = r.stats["seconds"];
    const double total = sec["total"].get<double>();
    std::printf(
        "| %d | %.3f | %.2f | %.2f | %.0f | %zu | %d | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | "
        "%.3f | %s |\n",
        r.n, total, total / (r.n * std::log2(r.n)) / base_c, r.cpu, r.peak_kib / 1024.0,
        r.stats["corners"].size(), r.stats["patches"].get<int>(), sec["load"].get<double>(),
        sec["layout"].get<double>(), sec["embed"].get<double>(), sec["schedule"].get<double>(),
        sec.value("geomorph", 0.0), sec["frames"].get<double>(), sec["popping"].get<double>(),
        r.load.c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::optional<Options> options = parse_options(argc, argv);
  if (!options) return 2;
  const Options& o = *options;
  if (o.floor_repeat > 0) {
    print_floor_table(METAMORPH_SHARED_MODELS, METAMORPH_EXAMPLES, o.frames, o.threads,
                      o.floor_repeat);
    return 0;
  }
  // The series first, while this process is small: a child's peak memory includes what it
  // shares with its parent at the fork.
  std::vector<SeriesRow> rows_n;
  if (o.series)
    for (int n : o.series_sizes) {
      rows_n.push_back(series_row(n, o.frames, o.threads));
      std::fprintf(stderr, "done series %d\n", n);
      // The documented memory bound (docs/reliability.md), checked where it is claimed.
      if (o.max_rss_mib > 0 && rows_n.back().peak_kib / 1024 > o.max_rss_mib) {
        std::fprintf(stderr, "series %d: peak %ld MiB exceeds --max-rss-mib %ld\n", n,
                     rows_n.back().peak_kib / 1024, o.max_rss_mib);
        return 1;
      }
    }
  print_disk_table(disk_rows(o), o);
  closed_table(o);
  kernel_table(o);
  if (o.series) print_series_table(rows_n, o);
  return 0;
}
