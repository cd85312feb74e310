#pragma once
// Reading a morph file trusts nothing in it: each patch's log is replayed on its start
// connectivity in the domain with the checks of --check after every edit (a file could hold any
// triangles and edits, and the frames — second pass, geomorphs — rely on a fold-over free
// manifold at every step, as metamorph writes it), and every edit must replace a disk by a disk
// with the same boundary. Part of frames/morph_file.cpp's reader. The checks watch the replay
// that builds the patch's glides (Geomorph's ReplayWatcher): one replay per log, not two (it was
// a third of `extract`).

#include <filesystem>

#include "frames/geomorph.h"
#include "transform/multi_patch_transformation.h"

namespace metamorph {

/// Replays `patch`'s log with every check, and returns its glides without overlays made in the
/// same replay: Geomorph(patch.problem, patch.transformation.log, options).
/// \throw InputError naming `file` ("corrupt morph file (operation i of a patch: ...)").
Geomorph replay_checked(const std::filesystem::path& file, const PatchMorph& patch,
                        const GeomorphOptions& options);

}  // namespace metamorph
