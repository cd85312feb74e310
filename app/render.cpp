#include "render.h"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <iostream>

#include "core/errors.h"
#include "core/interrupt_cleanup.h"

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

}  // namespace

void render_folder_to(const fs::path& folder, const fs::path& output, int sheet,
                      const std::string& size, int fps, const std::string& up) {
  const std::string ext = output.extension().string();
  if (ext != ".mp4" && ext != ".gif" && ext != ".png")
    throw UsageError("render writes .mp4, .gif or .png (a contact sheet), not '" + ext + "'");
  if (size.find('x') == std::string::npos) throw UsageError("--size is WxH, e.g. 640x480");
  bool has_frames = false;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(folder, ec))
    has_frames |= e.path().filename().string().rfind("frame_", 0) == 0;
  if (ec || !has_frames)
    throw InputError(folder, "no frame_NNNN files here (an output folder of 'metamorph morph')");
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
  int frames = 0;
  for (const auto& e : fs::directory_iterator(folder))
    frames += e.path().filename().string().rfind("frame_", 0) == 0;
  const int every = ext == ".png" ? std::max(1, (frames - 1) / (sheet - 1)) : 1;
  const std::string blender = "blender -b --factory-startup --python-exit-code 1 --python " +
                              quoted(tools_dir() / "blender" / "render_morph.py") + " -- " +
                              quoted(folder) + " " + quoted(work / "images") + " --size " + size +
                              " --every " + std::to_string(every) + " --up " + up;
  if (!run_command(blender, work / "blender.log"))
    throw InputError(folder,
                     "Blender could not render the frames (see blender -b ... "
                     "tools/blender/render_morph.py)");
  const fs::path temporary = output.parent_path() / (".tmp-" + std::to_string(::getpid()) + ext);
  const RemoveOnInterrupt remove_temporary(temporary);
  const std::string images = quoted(work / "images" / "img_%04d.png");
  std::string encode =
      "ffmpeg -loglevel error -y -framerate " + std::to_string(fps) + " -i " + images;
  if (ext == ".mp4")
    encode += " -c:v libx264 -pix_fmt yuv420p -movflags +faststart ";
  else if (ext == ".gif")
    encode += " -vf 'split[a][b];[a]palettegen[p];[b][p]paletteuse' ";
  else {
    int count = 0;
    for (const auto& e : fs::directory_iterator(work / "images")) count += e.is_regular_file();
    const int columns = std::min(count, 6), rows = (count + columns - 1) / columns;
    encode += " -vf 'tile=" + std::to_string(columns) + "x" + std::to_string(rows) +
              "' -frames:v 1 -update 1 ";
  }
  if (!run_command(encode + quoted(temporary), work / "ffmpeg.log")) {
    fs::remove(temporary, ec);
    throw InputError(output, "ffmpeg could not encode the frames");
  }
  fs::rename(temporary, output);
  std::cout << "metamorph: rendered " << folder.string() << " to " << output.string() << std::endl;
}

}  // namespace metamorph
