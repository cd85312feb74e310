#include "evaluation/frame_folder.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/errors.h"
#include "core/number_format.h"

namespace metamorph {
namespace fs = std::filesystem;
namespace {

/// The frame times stats.json lists, in its order (the order the frames were written in).
std::vector<double> listed_times(const fs::path& stats_file, std::string& method) {
  std::ifstream in(stats_file);
  if (!in) throw InputError(stats_file, "not found (not a metamorph morph output folder?)");
  const nlohmann::json stats = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (stats.is_discarded() || !stats.is_object()) throw InputError(stats_file, "not valid JSON");
  if (!stats.contains("frames") || !stats["frames"].is_array())
    throw InputError(stats_file, "has no \"frames\" list");
  std::vector<double> times;
  for (const nlohmann::json& row : stats["frames"]) {
    if (!row.is_object() || !row.contains("t") || !row["t"].is_number())
      throw InputError(stats_file, "a frame without a time \"t\"");
    const double t = row["t"].get<double>();
    if (!(t >= 0.0 && t <= 1.0)) throw InputError(stats_file, "a frame time outside [0, 1]");
    times.push_back(t);
  }
  if (stats.contains("method") && stats["method"].is_string()) method = stats["method"];
  return times;
}

/// The file of the k-th listed frame: the names morph_job.cpp's frame_file_name gives it.
fs::path frame_file(const fs::path& dir, std::size_t k, double t) {
  for (const char* extension : {"ply", "obj", "off"}) {
    char indexed[64], timed[64];
    std::snprintf(indexed, sizeof indexed, "frame_%04zu.%s", k, extension);
    std::snprintf(timed, sizeof timed, "frame_t%.6f.%s", t, extension);
    for (const char* name : {indexed, timed})
      if (fs::is_regular_file(dir / name)) return dir / name;
  }
  throw InputError(dir, "no frame file for t = " + format_double(t) +
                            " (evaluating needs the frames as ply, obj or off files)");
}

}  // namespace

MorphFolder open_morph_folder(const fs::path& dir) {
  if (!fs::is_directory(dir)) throw InputError(dir, "not a folder");
  MorphFolder folder;
  folder.dir = dir;
  const std::vector<double> times = listed_times(dir / "stats.json", folder.method);
  for (std::size_t k = 0; k < times.size(); ++k)
    folder.frames.push_back({times[k], frame_file(dir, k, times[k])});
  std::stable_sort(folder.frames.begin(), folder.frames.end(),
                   [](const FrameFile& a, const FrameFile& b) { return a.t < b.t; });
  if (folder.frames.size() < 2)
    throw InputError(dir / "stats.json", "lists fewer than two frames (nothing to evaluate)");
  for (std::size_t k = 1; k < folder.frames.size(); ++k)
    if (folder.frames[k].t == folder.frames[k - 1].t)
      throw InputError(dir / "stats.json",
                       "lists two frames at t = " + format_double(folder.frames[k].t));
  if (fs::is_regular_file(dir / "morph.morph")) folder.morph_file = dir / "morph.morph";
  return folder;
}

}  // namespace metamorph
