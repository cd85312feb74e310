#pragma once
// The morph made ready for its frames, for every surface kind: the one call that the CLI's job
// (pipeline/morph_job.h) and the public prepare_morph (metamorph/morph.h) share. Each kind has
// its own layout (a disk: pipeline/disk_pair.h; closed genus 0: closed_preparation.h; several
// loops: open_surface.h; genus g: genus_pipeline.h), then all go through the one
// make_surface_morph (pipeline/patch_pipeline.h); the result is a SurfaceMorph with its
// operation log (or the overlay baseline) and the geomorph glides, with what was decided on the
// way as metamorph::MorphStats.

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "frames/geomorph.h"
#include "frames/shape_trajectories.h"
#include "metamorph/morph.h"
#include "overlay/embedding_overlay.h"
#include "pipeline/input_mesh.h"
#include "pipeline/patch_pipeline.h"
#include "priority/priority_control.h"
#include "transform/transform_context.h"

namespace metamorph {

/// progressive: the paper's progressive connectivity transformation; overlay: the
/// embedding-merging baseline (overlay/embedding_overlay.h) on the same layout and embeddings.
enum class MorphMethod { progressive, overlay };

struct PreparationOptions {
  /// --pairs (already through --repair's vertex map) and its file, for messages.
  std::optional<std::vector<VertexPair>> pairs;
  std::filesystem::path pairs_file;
  /// --features, closed meshes.
  std::vector<VertexPair> features;
  std::filesystem::path features_file;
  std::optional<std::filesystem::path> layout_file;  ///< --layout, closed meshes
  PriorityControl control = priority_control_preset("ease");
  Interpolation interpolation = Interpolation::automatic;
  MorphMethod method = MorphMethod::progressive;
  CheckLevel check_level = CheckLevel::none;
  bool geomorph = true;
  double geomorph_window = 0.1;
  bool overlay_glides = true;  ///< frames/overlay_glide.h (with geomorph)
  int threads = 0;
  MapRelaxationOptions relax_map;  ///< --relax-map (embedding/map_relaxation.h)
  /// --side-params (embedding/side_parameterization.h)
  SideParameterization side_params = SideParameterization::arc_length;
  /// Called when a step starts ("embedding", ...), and with a line for the user to know
  /// (an unsure correspondence).
  std::function<void(const std::string&)> stage;
  std::function<void(const std::string&)> warning;
};

struct PreparedMorph {
  SurfaceKind kind = SurfaceKind::disk;
  SurfaceMorph morph;
  std::optional<OverlayMorph> overlay;    ///< MorphMethod::overlay
  std::optional<SurfaceGeomorph> glides;  ///< MorphMethod::progressive
  /// Interpolation::arap: the carrier's factorization, made once for every frame.
  std::shared_ptr<const ShapeTrajectories> trajectories;
  SurfacePair pair;  ///< the layout, patches, embeddings and matching (every surface kind)
  MorphStats stats;  ///< all but source/target files and what the frames measure
};

/// \throw InputError, NotSupportedError as the pipelines do (meshes of different kinds, bad
///        pairs, no layout, no fold-over free embedding)
PreparedMorph prepare_surface_morph(const InputMesh& source, const InputMesh& target,
                                    const PreparationOptions& options);

}  // namespace metamorph
