#pragma once
// `metamorph render`: Blender's Workbench engine renders an output folder's frames headlessly
// (tools/blender/render_morph.py) and ffmpeg encodes them into an MP4, a GIF or a PNG contact
// sheet; the output is written to a temporary name and renamed.

#include <filesystem>
#include <string>

namespace metamorph {

/// \throw UsageError for an unknown output kind or size; InputError for a folder without frames,
///        a missing blender or ffmpeg, or a failed render or encoding
void render_folder_to(const std::filesystem::path& folder, const std::filesystem::path& output,
                      int sheet, const std::string& size, int fps, const std::string& up);

}  // namespace metamorph
