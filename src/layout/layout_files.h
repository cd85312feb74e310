#pragma once
// --save-layout: the patch layout written for inspection. Per mesh: the mesh with a patch id
// and a colour per face (PLY, for MeshLab and scripts), the same as an OBJ with one material per
// patch (OBJ/MTL, for Blender and viewers), and the layout paths as OBJ polylines; plus
// layout.txt, the patch triangles as pair indices, which `--layout` accepts back.

#include <filesystem>

namespace metamorph {

struct ClosedPair;

/// Writes the layout files into the existing `folder` (the caller stages it:
/// core/staging_folder.h). \throw InputError naming the folder when it cannot be written.
void write_layout_files(const std::filesystem::path& folder, const ClosedPair& pair);

}  // namespace metamorph
