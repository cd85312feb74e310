#include "render.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "contact_sheet.h"
#include "core/errors.h"
#include "core/interrupt_cleanup.h"
#include "core/output_files.h"
#include "io/mesh_io.h"

namespace metamorph {
namespace fs = std::filesystem;
namespace {

/// Runs a command line; false when it fails (its output goes to `log`).
bool run_command(const std::string& command, const fs::path& log) {
  return std::system((command + " > '" + log.string() + "' 2>&1").c_str()) == 0;
}

std::string quoted(const fs::path& p) {
  std::string out = "'";
  for (char c : p.string()) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

fs::path tools_dir() {
  if (const char* dir = std::getenv("METAMORPH_TOOLS")) return dir;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  for (const fs::path& candidate : {exe.parent_path() / "tools", fs::path(METAMORPH_SOURCE_TOOLS)})
    if (fs::is_regular_file(candidate / "blender" / "render_morph.py", ec)) return candidate;
  throw InputError({}, "tools/blender/render_morph.py not found (set METAMORPH_TOOLS)");
}

/// The background of every render (sRGB); a contact sheet fills around its cells with it.
constexpr const char* background = "2a2c33";

/// The time of each frame: stats.json's when it lists one per frame, else evenly spaced.
std::vector<double> frame_times(const fs::path& folder, int frames) {
  std::vector<double> times;
  std::ifstream in(folder / "stats.json");
  const nlohmann::json stats = nlohmann::json::parse(in, nullptr, false);
  if (!stats.is_discarded() && stats.contains("frames") && stats["frames"].is_array() &&
      static_cast<int>(stats["frames"].size()) == frames)
    for (const auto& frame : stats["frames"])
      if (frame.contains("t") && frame["t"].is_number()) times.push_back(frame["t"]);
  if (static_cast<int>(times.size()) == frames) return times;
  times.clear();
  for (int i = 0; i < frames; ++i) times.push_back(frames > 1 ? double(i) / (frames - 1) : 0.0);
  return times;
}

/// The frame files in order (frame_NNNN.ply / .obj / .off).
std::vector<fs::path> frame_files(const fs::path& folder) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(folder, ec))
    if (e.path().filename().string().rfind("frame_", 0) == 0) files.push_back(e.path());
  if (ec || files.empty())
    throw InputError(folder, "no frame_NNNN files here (an output folder of 'metamorph morph')");
  std::sort(files.begin(), files.end());
  return files;
}

/// The bounding-box diagonal of a frame file (what Blender frames its camera on).
double frame_diagonal(const fs::path& file) {
  const TriangleMesh mesh = read_mesh(file);
  if (mesh.positions.empty()) return 1.0;
  Vec3 lo = mesh.positions.front(), hi = lo;
  for (const Vec3& p : mesh.positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return std::max((hi - lo).norm(), 1e-300);
}

struct ImageSize {
  int width = 0, height = 0;
};

ImageSize parse_size(const std::string& size) {
  ImageSize s;
  char tail = 0;
  if (std::sscanf(size.c_str(), "%dx%d%c", &s.width, &s.height, &tail) != 2 || s.width < 16 ||
      s.height < 16 || s.width > 8192 || s.height > 8192)
    throw UsageError("--size is WxH with sides in [16, 8192], e.g. 640x480, not '" + size + "'");
  return s;
}

/// The ffmpeg command that stacks the sheet's images (img_0000.png ...) into `output`.
std::string sheet_command(const fs::path& work, int sheet, const std::vector<fs::path>& files,
                          const fs::path& folder, ImageSize size, const fs::path& output) {
  const int frames = static_cast<int>(files.size());
  const SheetLayout layout = sheet_layout(sheet);
  const std::vector<double> all_times = frame_times(folder, frames);
  std::vector<double> times, diagonals;
  for (int index : sheet_frame_indices(frames, sheet)) {
    times.push_back(all_times[index]);
    diagonals.push_back(frame_diagonal(files[index]));
  }
  const std::vector<std::string> labels = sheet_labels(times, diagonals);
  write_bytes(work / "sheet.txt",
              sheet_filter_graph(layout, size.width, size.height, labels, background));
  std::string command = "ffmpeg -loglevel error -y";
  for (int i = 0; i < sheet; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "img_%04d.png", i);
    command += " -i " + quoted(work / "images" / name);
  }
  return command + " -filter_complex_script " + quoted(work / "sheet.txt") +
         " -map '[sheet]' -frames:v 1 -update 1 " + quoted(output);
}

}  // namespace

void render_folder_to(const fs::path& folder, const fs::path& output, int sheet,
                      const std::string& size, int fps, const std::string& up) {
  const std::string ext = output.extension().string();
  if (ext != ".mp4" && ext != ".gif" && ext != ".png")
    throw UsageError("render writes .mp4, .gif or .png (a contact sheet), not '" + ext + "'");
  const ImageSize image = parse_size(size);
  const std::vector<fs::path> files = frame_files(folder);
  const int frames = static_cast<int>(files.size());
  for (const char* program : {"blender", "ffmpeg"})
    if (std::system((std::string("command -v ") + program + " > /dev/null 2>&1").c_str()) != 0)
      throw InputError({}, std::string("render needs ") + program + " on the PATH");
  const fs::path work =
      fs::temp_directory_path() / ("metamorph-render-" + std::to_string(::getpid()));
  fs::create_directories(work);
  const RemoveOnInterrupt remove_work(work);
  struct Cleanup {
    fs::path dir;
    ~Cleanup() {
      std::error_code e;
      fs::remove_all(dir, e);
    }
  } cleanup{work};
  // A sheet shows `sheet` distinct frames (all of them when there are fewer).
  sheet = std::min(sheet, frames);
  std::string blender = "blender -b --factory-startup --python-exit-code 1 --python " +
                        quoted(tools_dir() / "blender" / "render_morph.py") + " -- " +
                        quoted(folder) + " " + quoted(work / "images") + " --size " + size +
                        " --up " + up + " --background " + background;
  if (ext == ".png") {
    std::string picked;
    for (int index : sheet_frame_indices(frames, sheet))
      picked.append(picked.empty() ? "" : ",").append(std::to_string(index));
    blender += " --transparent --frames " + picked;
  }
  if (!run_command(blender, work / "blender.log"))
    throw InputError(folder,
                     "Blender could not render the frames (see blender -b ... "
                     "tools/blender/render_morph.py)");
  const fs::path temporary = output.parent_path() / (".tmp-" + std::to_string(::getpid()) + ext);
  const RemoveOnInterrupt remove_temporary(temporary);
  const std::string images = quoted(work / "images" / "img_%04d.png");
  const std::string encode =
      "ffmpeg -loglevel error -y -framerate " + std::to_string(fps) + " -i " + images;
  const std::string command =
      ext == ".mp4"   ? encode + " -c:v libx264 -pix_fmt yuv420p -movflags +faststart "
      : ext == ".gif" ? encode + " -vf 'split[a][b];[a]palettegen[p];[b][p]paletteuse' "
                      : sheet_command(work, sheet, files, folder, image, temporary);
  std::error_code ec;
  if (!run_command(ext == ".png" ? command : command + quoted(temporary), work / "ffmpeg.log")) {
    fs::remove(temporary, ec);
    throw InputError(output, "ffmpeg could not encode the frames");
  }
  fs::rename(temporary, output);
  std::cout << "metamorph: rendered " << folder.string() << " to " << output.string() << std::endl;
}

}  // namespace metamorph
