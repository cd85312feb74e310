#pragma once
// The .glb of a stored morph (`metamorph extract FILE.morph --frames N -o morph.glb`): the frames
// rebuilt from the morph file by the same frame sequence `metamorph morph` uses, so the file is
// byte for byte the one `morph --format glb` writes for the same times and options.

#include <string>
#include <vector>

#include "frames/gltf_writer.h"
#include "frames/morph_file.h"

namespace metamorph {

/// The .glb bytes of the frames at `times` (in this order), built on up to `threads` threads
/// (0: one per core; the bytes do not depend on it).
/// \pre times is not empty and within [0, 1]
/// \throw UsageError as glb_frame_seconds (checked before any frame is built)
std::string encode_loaded_morph_glb(const LoadedMorph& loaded, const std::vector<double>& times,
                                    const GlbOptions& options, int threads = 0);

}  // namespace metamorph
