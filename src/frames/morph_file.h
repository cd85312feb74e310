#pragma once
// The compact morph file (`.morph`): the whole progressive transformation stored once — the
// start connectivity of every patch, every vertex's two trajectory end points and its stamps, the
// timed operation log, the edge stamps the per-frame second pass needs, and the frame options —
// from which any frame is rebuilt exactly as `metamorph morph` writes it (`metamorph extract`).
// The format is little-endian binary, versioned, and ends with a checksum; docs/morph-file.md
// describes it field by field. Version 2 is the version-1 image compressed as one zstd frame
// behind a short header: 5-9x smaller than the frames it replaces instead of 3.4-4.1x. Version 3
// (written by default) is version 2 with the second pass by the smallest angle
// (frames/second_pass_edge_swap.h): its image has version 3 and flags bit 2; files of version 1
// and 2 still read, with the aspect-ratio pass they were written with. Version 4 adds the overlay
// glides (frames/overlay_glide.h), stored because the player could not rebuild their overlays
// bit for bit without porting exact clipping; files before 4 read without them (their old
// frames). Geomorph anchors are not stored: they are recomputed from the log
// (deterministically), which keeps the file small.

#include <cstdint>
#include <filesystem>

#include "frames/frame_builder.h"
#include "frames/geomorph.h"
#include "transform/multi_patch_transformation.h"

namespace metamorph {

/// The version written by default (6: version 5's layout, frames with the flat overlay swaps,
/// frames/overlay_swap.h); read_morph_file reads it and every older one (docs/morph-file.md).
inline constexpr std::uint32_t kMorphFileVersion = 6;

/// How the frames of the stored morph are made, and which version of the file to write.
struct MorphFileOptions {
  bool second_pass = true;
  SecondPassCriterion second_pass_criterion = SecondPassCriterion::smallest_angle;
  bool geomorph = true;
  double geomorph_window = 0.1;
  /// 1: uncompressed, 2: zstd-compressed (both: the aspect-ratio second pass only), 3: as 2,
  /// with the second-pass criterion, 4: as 3, with the overlay glides (frames/overlay_glide.h), 5:
  /// as 4, arap chords oriented by the target surface (an arap morph is written as 5 at least), 6:
  /// as 5, the frames with flat swaps among the overlay faces
  std::uint32_t version = kMorphFileVersion;
  /// Interior frames relaxed at their folds (frames/fold_relaxation.h; flags bit 4).
  bool relax_folds = false;
};

struct LoadedMorph {
  SurfaceMorph morph;
  MorphFileOptions options;
  SurfaceGeomorph glides;                                 ///< recomputed when options.geomorph
  std::shared_ptr<const ShapeTrajectories> trajectories;  ///< Interpolation::arap: recomputed

  /// The frame at time t, identical to the one `metamorph morph` wrote for it.
  Frame frame_at(double t) const;
};

/// Writes the morph atomically (a temporary sibling renamed into place).
/// `glides`: the geomorphs the frames were made with (their overlay glides are stored, so the
/// file shows the same frames); null: computed here from options.geomorph_window.
/// \pre build_surface_transformation ran on `morph`; options.version is 1 to kMorphFileVersion
/// \throw InputError naming the file when it cannot be written; UsageError for version 1 or 2
///        with the second pass by the smallest angle (they cannot hold it)
void write_morph_file(const std::filesystem::path& file, const SurfaceMorph& morph,
                      const MorphFileOptions& options, const SurfaceGeomorph* glides = nullptr);

/// \throw InputError naming the file for a missing, truncated, corrupt (checksum) or
///        newer-version file, or one whose contents are inconsistent
LoadedMorph read_morph_file(const std::filesystem::path& file);

/// The same on the file's bytes in memory; `file` is used in messages. `verify_checksum` false
/// is for the fuzzer only (tests/fuzz), which could never get past the checksum to the parser.
/// \throw InputError naming `file`.
LoadedMorph parse_morph_file(const std::filesystem::path& file, const std::vector<char>& bytes,
                             bool verify_checksum = true);

}  // namespace metamorph
