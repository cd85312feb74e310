#include "pipeline/morph_job.h"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <future>
#include <mutex>
#include <set>
#include <sstream>
#include <system_error>

#include "core/errors.h"
#include "core/output_files.h"
#include "core/parallel.h"
#include "core/staging_folder.h"
#include "core/stopwatch.h"
#include "frames/frame_sequence.h"
#include "frames/geomorph.h"
#include "frames/morph_file.h"
#include "frames/popping.h"
#include "frames/triangle_quality.h"
#include "io/layout_files.h"
#include "io/pairs_file.h"
#include "io/point_map_file.h"
#include "overlay/embedding_overlay.h"
#include "pipeline/morph_preparation.h"
#include "pipeline/morph_report.h"
#include "pipeline/patch_pipeline.h"
#include "transform/multi_patch_transformation.h"

namespace metamorph {
namespace fs = std::filesystem;
std::vector<double> regular_frame_times(int intervals) {
  std::vector<double> times;
  for (int i = 0; i <= intervals; ++i)
    times.push_back(i == intervals ? 1.0 : static_cast<double>(i) / intervals);
  return times;
}

std::string frame_file_name(const MorphJob& job, int index, double t) {
  char name[64];
  if (job.at.empty())
    std::snprintf(name, sizeof name, "frame_%04d.%s", index, extension_of(job.format).c_str());
  else
    std::snprintf(name, sizeof name, "frame_t%.6f.%s", t, extension_of(job.format).c_str());
  return name;
}

namespace {

/// One line saying which polygon faces reading `input` triangulated.
std::string polygon_warning(const InputMesh& input) {
  std::ostringstream line;
  line << input.file.string() << ": triangulated " << input.notes.polygons
       << " polygon faces (up to " << input.notes.largest_polygon << " vertices) into "
       << input.notes.polygon_triangles << " triangles; the frames use the triangulated mesh";
  return line.str();
}

/// A --pairs or --features file: indices into the files as given, so with --repair they go
/// through the repair's vertex map.
std::vector<VertexPair> read_repaired_pairs(const fs::path& file, const InputMesh& source,
                                            const InputMesh& target) {
  const std::vector<int>&sm = source.repair.vertex_map, &tm = target.repair.vertex_map;
  std::vector<VertexPair> pairs =
      read_vertex_pairs(file, sm.empty() ? source.mesh.num_vertices() : static_cast<int>(sm.size()),
                        tm.empty() ? target.mesh.num_vertices() : static_cast<int>(tm.size()));
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    VertexPair& p = pairs[i];
    const int s = sm.empty() ? p.source : sm[p.source], t = tm.empty() ? p.target : tm[p.target];
    if (s < 0 || t < 0)
      throw InputError(file, "pair " + std::to_string(i) + " (" + std::to_string(p.source) + " " +
                                 std::to_string(p.target) + "): --repair removed its " +
                                 (s < 0 ? "source" : "target") + " vertex");
    p = {s, t};
  }
  return pairs;
}

nlohmann::json repair_stats(const InputMesh& input) {
  nlohmann::json list = nlohmann::json::array();
  for (const RepairAction& a : input.repair.repairs)
    list.push_back({{"kind", a.kind}, {"count", a.count}, {"text", a.text}});
  return list;
}

/// Refused before any work: bad options, and an output that exists (without --force) or
/// cannot be created, are found now and not after minutes of computing.
void check_job(const MorphJob& job) {
  if (job.frames < 1) throw UsageError("--frames must be at least 1");
  if (!job.frame_files && !job.glb) throw UsageError("nothing to write: no frame format");
  if (job.glb) glb_frame_seconds(job.glb_options, job.at.empty() ? job.frames + 1 : job.at.size());
  std::set<std::string> names;
  for (double t : job.at) {
    if (!(t >= 0.0 && t <= 1.0))
      throw UsageError("--at " + format_double(t) + " is outside [0, 1]");
    if (!names.insert(frame_file_name(job, 0, t)).second)
      throw UsageError("--at " + format_double(t) +
                       " repeats a time (times must differ by at least 1e-6)");
  }
  if (job.save_layout && fs::absolute(*job.save_layout) == fs::absolute(job.output))
    throw UsageError("--save-layout must be another folder than the output folder");
  check_output_path(job.output, OutputKind::folder, job.force);
  if (job.save_layout) check_output_path(*job.save_layout, OutputKind::folder, job.force);
  if (job.morph_file) check_output_path(*job.morph_file, OutputKind::file, job.force);
}

/// The options that only one surface kind or method takes.
void check_kind_options(const MorphJob& job, SurfaceKind kind) {
  if (job.layout && !job.pairs)
    throw UsageError("--layout needs --pairs: its triangles are indices into the pairs file");
  if ((job.layout || job.features) && kind == SurfaceKind::holed)
    throw UsageError(
        "--layout and --features are for closed meshes; with several boundary loops give the "
        "features as --pairs");
  if (job.method == MorphMethod::overlay && kind == SurfaceKind::holed)
    throw UsageError("--method overlay is for closed meshes and disks, not several boundary loops");
  if (job.layout && kind != SurfaceKind::closed_sphere)
    throw UsageError(kind == SurfaceKind::disk
                         ? "--layout is for closed meshes; a disk pair has one patch"
                         : "--layout is for closed genus-0 meshes; a genus-g pair is cut by loops");
  if (job.features && kind != SurfaceKind::closed_sphere)
    throw UsageError(
        kind == SurfaceKind::disk
            ? "--features is for closed meshes; on a disk, give the features as --pairs"
            : "--features is for closed genus-0 meshes (not yet for genus g)");
  if (job.morph_file && job.method == MorphMethod::overlay)
    throw UsageError("--morph-file stores an operation log; --method overlay has none");
  if (job.save_layout && kind != SurfaceKind::closed_sphere && kind != SurfaceKind::closed_genus &&
      kind != SurfaceKind::open_genus)
    throw UsageError(kind == SurfaceKind::holed
                         ? "--save-layout is for closed meshes, not several boundary loops"
                         : "--save-layout is for closed meshes; a disk pair has one patch");
  if (job.method == MorphMethod::overlay &&
      (kind == SurfaceKind::closed_genus || kind == SurfaceKind::open_genus))
    throw UsageError("--method overlay is for disks and genus-0 meshes");
}

struct LoadedInputs {
  InputMesh source, target;
  std::optional<std::vector<VertexPair>> pairs;
  std::vector<VertexPair> features;
};

/// The meshes (repaired with --repair) and the --pairs and --features files.
LoadedInputs load_inputs(const MorphJob& job) {
  const InputOptions input_options{.repair = job.repair};
  // The two inputs parse at once (a tenth of a large job); parallel_for reports the source's
  // error when both fail, as reading them one after the other did.
  LoadedInputs in;
  parallel_for(2, job.threads, [&](std::size_t k) {
    (k == 0 ? in.source : in.target) =
        load_input_mesh(k == 0 ? job.source : job.target, input_options);
  });
  if (job.repair) fill_holes_to_match(in.source, in.target, *job.repair);
  for (const InputMesh* input : {&in.source, &in.target}) {
    if (input->notes.polygons > 0 && job.warning) job.warning(polygon_warning(*input));
    for (const RepairAction& action : input->repair.repairs)
      if (job.repaired) job.repaired(input->file.string() + ": " + action.text);
  }
  if (job.pairs) in.pairs = read_repaired_pairs(*job.pairs, in.source, in.target);
  if (job.features) in.features = read_repaired_pairs(*job.features, in.source, in.target);
  return in;
}

PreparationOptions preparation_options(const MorphJob& job, const LoadedInputs& in) {
  return {.pairs = in.pairs,
          .pairs_file = job.pairs.value_or(fs::path()),
          .features = in.features,
          .features_file = job.features.value_or(fs::path()),
          .layout_file = job.layout,
          .control = job.control,
          .interpolation = job.interpolation,
          .method = job.method,
          .check_level = job.check_level,
          .geomorph = job.geomorph,
          .geomorph_window = job.geomorph_window,
          .overlay_glides = job.overlay_glides,
          .threads = job.threads,
          .relax_map = {.enabled = job.relax_map},
          .side_params = job.side_params,
          .stage = job.stage,
          .warning = job.warning};
}

/// What writing the frames measured.
struct WrittenFrames {
  nlohmann::json rows = nlohmann::json::array();  ///< stats.json "frames"
  long long second_pass_swaps = 0;
  std::vector<GlbFrame> glb_frames;  ///< for morph.glb (with job.glb)
};

/// Every frame into the staging folder as a frame file (and/or kept for morph.glb), with its
/// quality row; the popping per frame is added by the caller.
WrittenFrames write_frames(const MorphJob& job, const PreparedMorph& prepared,
                           const std::vector<double>& times, const fs::path& folder) {
  std::vector<nlohmann::json> frame_rows(times.size());
  std::atomic<long long> second_pass_swaps{0};
  std::mutex progress_mutex;
  int done = 0;
  std::vector<GlbFrame> glb_frames(job.glb ? times.size() : 0);
  auto record = [&](std::size_t k, const TriangleMesh& mesh) {
    if (job.frame_files)
      write_mesh(folder / frame_file_name(job, static_cast<int>(k), times[k]), mesh);
    if (job.glb) glb_frames[k] = make_glb_frame(times[k], mesh);
    const TriangleQuality quality = measure_triangle_quality(mesh);
    frame_rows[k] = {{"t", times[k]},
                     {"vertices", mesh.num_vertices()},
                     {"faces", mesh.num_faces()},
                     {"min_angle", quality.min_angle_degrees},
                     {"aspect",
                      {{"min", quality.aspect_min},
                       {"p1", quality.aspect_p1},
                       {"p5", quality.aspect_p5},
                       {"median", quality.aspect_median}}}};
    if (job.progress) {
      const std::lock_guard lock(progress_mutex);
      job.progress(++done, static_cast<int>(times.size()));
    }
  };
  if (prepared.overlay) {
    parallel_for(times.size(), job.threads,
                 [&](std::size_t k) { record(k, prepared.overlay->mesh_at(times[k])); });
  } else {
    const FrameOptions frame_options{.second_pass = job.second_pass,
                                     .geomorph = job.geomorph ? &*prepared.glides : nullptr,
                                     .trajectories = prepared.trajectories.get(),
                                     .relax_folds = job.relax_folds};
    for_each_frame(prepared.morph, times, frame_options, job.threads,
                   [&](std::size_t k, Frame&& frame) {
                     second_pass_swaps += frame.second_pass_swaps;
                     record(k, frame.mesh);
                   });
  }
  WrittenFrames out;
  out.glb_frames = std::move(glb_frames);
  for (auto& row : frame_rows) out.rows.push_back(std::move(row));
  out.second_pass_swaps = second_pass_swaps.load();
  return out;
}

/// Bytes of what was written into the staging folder.
nlohmann::json output_sizes(const MorphJob& job, const std::vector<double>& times,
                            const fs::path& folder, bool overlay) {
  nlohmann::json sizes;
  std::uintmax_t frame_bytes = 0;
  for (std::size_t k = 0; job.frame_files && k < times.size(); ++k)
    frame_bytes += fs::file_size(folder / frame_file_name(job, static_cast<int>(k), times[k]));
  if (job.frame_files) sizes["frames"] = frame_bytes;
  if (job.glb) sizes["glb"] = fs::file_size(folder / "morph.glb");
  if (!overlay) {
    sizes["morph_file"] = fs::file_size(folder / "morph.morph");
    sizes["source_to_target"] = fs::file_size(folder / "source_to_target.txt");
  }
  return sizes;
}

nlohmann::json popping_json(const PoppingReport& popping) {
  return {{"geomorph", popping.geomorph},
          {"operations", popping.operations},
          {"max", popping.max},
          {"max_vso", popping.max_vso},
          {"max_vro", popping.max_vro},
          {"max_swap", popping.max_swap},
          {"mean", popping.mean},
          {"p50", popping.p50},
          {"p90", popping.p90},
          {"p99", popping.p99},
          {"max_at_end", popping.max_at_end},
          {"relative_to", "bounding-box diagonal"},
          {"diagonal", popping.diagonal}};
}

/// stats.json: the morph's own stats (morph_report.h) and what this run added.
nlohmann::json job_stats(const MorphJob& job, const LoadedInputs& in, const PreparedMorph& prepared,
                         const WrittenFrames& frames) {
  nlohmann::json stats = morph_stats_json(prepared.stats);
  stats["source"]["file"] = in.source.file.string();
  stats["target"]["file"] = in.target.file.string();
  stats["source"]["triangulated_polygons"] = in.source.notes.polygons;
  stats["target"]["triangulated_polygons"] = in.target.notes.polygons;
  stats["repairs"] = {{"source", repair_stats(in.source)}, {"target", repair_stats(in.target)}};
  const bool overlay = prepared.overlay.has_value();
  stats["method"] = overlay ? "overlay" : "progressive";
  if (overlay)
    stats["overlay"] = {{"vertices", prepared.overlay->vertex_count()},
                        {"faces", prepared.overlay->faces.size()},
                        {"crossings", prepared.overlay->crossings}};
  stats["eso_second_pass"] = frames.second_pass_swaps;
  stats["pcf"] = {{"preset", job.preset},
                  {"vs", job.control.source_vertices.to_string()},
                  {"es", job.control.source_edges.to_string()},
                  {"vt", job.control.target_vertices.to_string()},
                  {"et", job.control.target_edges.to_string()}};
  stats["geomorph"] = job.geomorph && !overlay ? nlohmann::json{{"window", job.geomorph_window}}
                                               : nlohmann::json(false);
  double min_angle = 180.0, worst_aspect = 1.0;
  for (const auto& row : frames.rows) {
    min_angle = std::min(min_angle, row["min_angle"].get<double>());
    worst_aspect = std::min(worst_aspect, row["aspect"]["min"].get<double>());
  }
  stats["quality"] = {{"min_angle", min_angle}, {"worst_aspect", worst_aspect}};
  stats["frames"] = frames.rows;
  return stats;
}

/// --morph-file: the staged morph.morph copied beside, before the folder is committed, so that
/// a failure leaves neither.
void copy_morph_file(const fs::path& staged, const fs::path& file) {
  std::error_code ec;
  const RemoveOnInterrupt cleanup(file.string() + ".tmp-copy");
  fs::copy_file(staged, file.string() + ".tmp-copy", fs::copy_options::overwrite_existing, ec);
  if (!ec) fs::rename(file.string() + ".tmp-copy", file, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(file.string() + ".tmp-copy", ignored);
    throw InputError(file, "cannot be written (" + ec.message() + ")");
  }
}

/// Writes the morph file and source_to_target.txt into `folder` while the frames are computed
/// (they need only the log); with --threads 1 where it is waited for. Returns its seconds.
std::future<double> start_morph_file_writer(const MorphJob& job, const PreparedMorph& prepared,
                                            const std::filesystem::path& folder) {
  return std::async(job.threads == 1 ? std::launch::deferred : std::launch::async,
                    [&job, &prepared, folder] {
                      const auto start_writing = SteadyClock::now();
                      const MorphFileOptions file_options{.second_pass = job.second_pass,
                                                          .geomorph = job.geomorph,
                                                          .geomorph_window = job.geomorph_window,
                                                          .relax_folds = job.relax_folds};
                      write_morph_file(folder / "morph.morph", prepared.morph, file_options,
                                       job.geomorph ? &*prepared.glides : nullptr);
                      // Where the morph sends each source vertex, as text: what a user's script
                      // (and the independent checker ../shared/tools/correspondence_error.py, which
                      // reads only morph files of version 1) reads without parsing the morph file.
                      write_bytes(folder / "source_to_target.txt",
                                  format_point_map(source_vertex_images(prepared.morph)));
                      return seconds_since(start_writing);
                    });
}

/// stats.json's "popping": the measure's quantiles, how many jumps stay above half a percent
/// by kind, and what became of the overlay glides.
nlohmann::json popping_stats(const PoppingReport& popping, const SurfaceGeomorph& g) {
  nlohmann::json out = popping_json(popping);
  out["glided"] = popping.glided;
  const auto& above = popping.above_half_percent;
  out["above_half_percent"] = {{"vro", above[0]},
                               {"vso", above[1]},
                               {"eso_refine", above[2]},
                               {"eso_vro", above[3]},
                               {"eso_first_pass", above[4]}};
  out["overlay_glides"] = {{"groups", g.overlay_stats.groups},
                           {"glides", g.overlay_stats.glides},
                           {"patch_side_groups", g.overlay_stats.side_groups},
                           {"empty_window", g.overlay_stats.empty_window},
                           {"inconsistent", g.overlay_stats.failed},
                           {"dropped_for_vertex_bound", g.overlays_dropped},
                           {"shortened_for_vertex_bound", g.overlays_shortened},
                           {"stepped_for_vertex_bound", g.overlays_stepped}};
  return out;
}

nlohmann::json run_staged_morph_job(const MorphJob& job) {
  check_job(job);
  // The staging folders are created now too; they replace the real ones only at the very end.
  StagingFolder staging(job.output);
  std::optional<StagingFolder> layout_staging;
  if (job.save_layout) layout_staging.emplace(*job.save_layout);
  const auto start = SteadyClock::now();
  nlohmann::json seconds;

  if (job.stage) job.stage("loading");
  auto t0 = SteadyClock::now();
  const LoadedInputs in = load_inputs(job);
  seconds["load"] = seconds_since(t0);
  check_kind_options(job, require_same_kind(in.source, in.target));
  const PreparedMorph prepared =
      prepare_surface_morph(in.source, in.target, preparation_options(job, in));
  for (const auto& [step, s] : prepared.stats.seconds) seconds[step] = s;
  if (layout_staging)
    write_layout_files(layout_staging->path(), prepared.pair.layout, prepared.pair.source.mesh,
                       prepared.pair.target.mesh);

  const bool overlay = prepared.overlay.has_value();
  // The morph file is written while the frames are computed (it needs only the log); with
  // --threads 1 it is written where it is waited for.
  std::future<double> morph_file_seconds;
  if (!overlay) morph_file_seconds = start_morph_file_writer(job, prepared, staging.path());
  t0 = SteadyClock::now();
  const std::vector<double> times = job.at.empty() ? regular_frame_times(job.frames) : job.at;
  WrittenFrames frames = write_frames(job, prepared, times, staging.path());
  seconds["frames"] = seconds_since(t0);
  if (job.glb) {
    t0 = SteadyClock::now();
    write_bytes(staging.path() / "morph.glb",
                encode_morph_glb(std::move(frames.glb_frames), job.glb_options));
    seconds["glb"] = seconds_since(t0);
  }
  if (!overlay) {
    // Its own duration, mostly overlapped with the frames'; "morph_file_wait" is what the job
    // waited for it after them.
    t0 = SteadyClock::now();
    seconds["morph_file"] = morph_file_seconds.get();
    seconds["morph_file_wait"] = seconds_since(t0);
  }
  std::optional<PoppingReport> popping;
  if (!overlay) {
    t0 = SteadyClock::now();
    popping = measure_popping(prepared.morph, *prepared.glides, job.geomorph, times, job.threads);
    for (std::size_t k = 0; k < frames.rows.size(); ++k)
      frames.rows[k]["popping"] = popping->per_frame[k];
    seconds["popping"] = seconds_since(t0);
  }
  nlohmann::json stats = job_stats(job, in, prepared, frames);
  if (popping) stats["popping"] = popping_stats(*popping, *prepared.glides);
  stats["bytes"] = output_sizes(job, times, staging.path(), overlay);
  seconds["total"] = seconds_since(start);
  stats["seconds"] = seconds;
  write_bytes(staging.path() / "stats.json", stats.dump(2) + '\n');
  if (job.morph_file) copy_morph_file(staging.path() / "morph.morph", *job.morph_file);
  if (layout_staging) layout_staging->commit();
  staging.commit();
  return stats;
}

}  // namespace

nlohmann::json run_morph_job(const MorphJob& job) {
  try {
    return run_staged_morph_job(job);
  } catch (const InputError& e) {
    const InputError named = named_by_output(e, job.output);
    const InputError renamed = job.save_layout ? named_by_output(named, *job.save_layout) : named;
    if (renamed.file() == e.file()) throw;  // keeps its type (NotSupportedError)
    throw renamed;
  }
}

}  // namespace metamorph
