#pragma once
// A whole `metamorph morph` run as a library call: load, embed, match, prioritize, build the
// log, write the frames (files and/or morph.glb) and stats.json into a temporary folder beside the
// output, and rename it into place only when everything succeeded (nothing half-written on
// failure).

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "frames/gltf_writer.h"
#include "io/mesh_io.h"
#include "mesh/mesh_repair.h"
#include "pipeline/morph_preparation.h"
#include "priority/priority_control.h"
#include "transform/transform_context.h"

namespace metamorph {

struct MorphJob {
  std::filesystem::path source;
  std::filesystem::path target;
  std::filesystem::path output;  ///< folder to create
  /// Replace `output`, `save_layout` and `morph_file` if they exist (else an existing one is an
  /// InputError); they are replaced only when the whole run succeeded.
  bool force = false;
  std::optional<std::filesystem::path> pairs;        ///< --pairs file
  std::optional<std::filesystem::path> layout;       ///< --layout file (closed meshes)
  std::optional<std::filesystem::path> features;     ///< --features file (closed meshes)
  std::optional<std::filesystem::path> save_layout;  ///< --save-layout folder (closed meshes)
  /// --morph-file: also write the compact morph file here (it is always written into the output
  /// folder as morph.morph for the progressive method).
  std::optional<std::filesystem::path> morph_file;
  int frames = 50;         ///< t = i / frames for i = 0..frames
  std::vector<double> at;  ///< if not empty: only these times
  MeshFormat format = MeshFormat::ply;
  bool frame_files = true;  ///< one file per frame in `format` (frame_file_name)
  /// Also the whole morph as one animated glTF file, DIR/morph.glb (frames/gltf_writer.h).
  bool glb = false;
  GlbOptions glb_options;
  std::string preset = "ease";
  PriorityControl control = priority_control_preset("ease");
  CheckLevel check_level = CheckLevel::none;
  Interpolation interpolation = Interpolation::automatic;
  MorphMethod method = MorphMethod::progressive;
  bool second_pass = true;
  /// Interior frames' triangles turned away from their ends relaxed (frames/fold_relaxation.h).
  bool relax_folds = false;
  /// Inserted vertices glide in from the surface and removed ones onto it (frames/geomorph.h).
  bool geomorph = true;
  double geomorph_window = 0.1;  ///< length of each glide in morph time
  /// Geomorphs for the edge swaps too (frames/overlay_glide.h); false: vertex glides only.
  bool overlay_glides = true;
  /// The target's patch embeddings relaxed against the source's (embedding/map_relaxation.h).
  bool relax_map = false;
  /// How the patch sides shared by two patches are parameterized
  /// (embedding/side_parameterization.h).
  SideParameterization side_params = SideParameterization::arc_length;
  int threads = 0;  ///< frame threads; 0: one per core (the frames do not depend on it)
  /// Called after each frame is written with (frames done, frames total).
  std::function<void(int, int)> progress;
  /// Called with one line for each thing the run changed about its input (polygon faces
  /// triangulated), before the work.
  std::function<void(const std::string&)> warning;
  /// --repair: clean the inputs first (mesh/mesh_repair.h); --pairs and --features indices
  /// still refer to the files as given.
  std::optional<RepairOptions> repair;
  /// Called with one line ("FILE: what was repaired") for each repair made, before the work.
  std::function<void(const std::string&)> repaired;
  /// Called when a step starts ("loading", "embedding", ...), for a progress display.
  std::function<void(const std::string&)> stage;
};

/// Runs the job and returns the content of stats.json.
/// \throw InputError, NotSupportedError, UsageError as the steps do; InputError also when an
///        output exists (without `force`), is of the wrong kind or cannot be created. The
///        outputs are left untouched on failure.
nlohmann::json run_morph_job(const MorphJob& job);

/// The regular sequence's times: t = i / intervals for i = 0..intervals, the last exactly 1.
/// \pre intervals >= 1
std::vector<double> regular_frame_times(int intervals);

/// File name of the frame at time t: frame_NNNN for the regular sequence, frame_t<t> for --at.
std::string frame_file_name(const MorphJob& job, int index, double t);

}  // namespace metamorph
