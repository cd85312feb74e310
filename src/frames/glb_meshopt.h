#pragma once
// EXT_meshopt_compression for a .glb file (meshoptimizer's codecs, Debian's
// libmeshoptimizer-dev): every buffer view is encoded losslessly into a new binary chunk, and the
// old buffer stays declared as the extension's fallback, which has no data (so the extension is
// required). three.js decodes it with its MeshoptDecoder, Blender 3.4's importer does not.
//
// This is a pass over the finished file's bytes rather than part of the glTF writer because
// tinygltf 2.7 (Debian's) drops the extensions of buffers and buffer views when it writes, and
// the extension lives exactly there.

#include <string>
#include <string_view>

namespace metamorph {

/// The same file with every buffer view meshopt-compressed: index views (target
/// ELEMENT_ARRAY_BUFFER) with the index sequence codec, which returns the indices exactly, all
/// others with the attribute codec (byte exact).
/// \pre `glb` is a binary glTF whose one buffer is its BIN chunk, and every buffer view is read
///      by accessors of a single element size, a multiple of 4 of at most 256 bytes (as
///      encode_morph_glb writes)
/// \throw InternalError when it is not
std::string compress_glb_with_meshopt(std::string_view glb);

}  // namespace metamorph
