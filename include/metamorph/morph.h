#pragma once
// The morph as a library call (public). prepare_morph runs the whole pipeline of the paper on
// two meshes of the same kind (two disks, two closed genus-0 meshes, or two genus-0 meshes
// with as many boundary loops): correspondence and
// patch layout, embeddings, vertex matching, priorities, the operation log; the Morph it returns
// builds the mesh at any time t. What `metamorph morph` writes is made from the same Morph:
// frame(t) is byte for byte the frame the CLI writes for t, frame(0) the source, frame(1) the
// target.
//
//   const metamorph::TriangleMesh a = metamorph::read_mesh("cow.off");
//   const metamorph::TriangleMesh b = metamorph::read_mesh("horse.off");
//   const metamorph::Morph morph = metamorph::prepare_morph(a, b, {.interpolation = ...});
//   const metamorph::TriangleMesh half = morph.frame(0.5);

#include <array>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "metamorph/errors.h"
#include "metamorph/interpolation.h"
#include "metamorph/triangle_mesh.h"
#include "metamorph/vertex_pair.h"

namespace metamorph {

/// What to morph with; every field has the CLI's default.
struct MorphOptions {
  /// Corresponding vertices. Disks: >= 3 boundary vertices in the same cyclic order (the
  /// patch corners). Closed meshes: >= 4 become the layout corners; 1-3 seed the automatic
  /// correspondence. Empty: chosen automatically.
  std::vector<VertexPair> pairs;
  /// Closed meshes: more pairs to meet inside the patches without becoming corners.
  std::vector<VertexPair> features;
  /// Priority control preset: "linear", "ease", "split" or "subdivide".
  std::string priority_preset = "ease";
  Interpolation interpolation = Interpolation::automatic;
  bool second_pass = true;       ///< SecondPassEdgeSwap in the frames
  bool geomorph = true;          ///< inserted/removed vertices glide to and from the surface
  double geomorph_window = 0.1;  ///< length of each glide in morph time
  /// Validate the triangulation after every operation (slower; for debugging).
  bool check = false;
  int threads = 0;  ///< 0: one per core; the result does not depend on it
};

/// One mesh's counts.
struct MeshCounts {
  int vertices = 0;
  int edges = 0;
  int faces = 0;
};

/// What the automatic correspondence decided (closed meshes without >= 4 pairs).
struct CorrespondenceSummary {
  std::string method;
  std::vector<VertexPair> features;  ///< most prominent first
  std::vector<double> feature_confidence;
  std::vector<std::string> feature_labels;
  double confidence = 0.0;
  bool unsure = false;
  std::string reason;     ///< why unsure
  std::string runner_up;  ///< the second-best candidate method ("" when none)
  /// What placed the corners: "correspondence", or when the map was unsure and no pairs were
  /// given "extrinsic fit (the map is a reflection)" (closed, a reflected map) or "boundary
  /// loops (the map is unsure)" (several loops).
  std::string corners = "correspondence";
  double seconds = 0.0;
};

/// The patch layout (paper section 3.1) as decided: corners, the patch triangles and their
/// traces on both meshes. A disk pair has one patch and no traced paths.
struct LayoutResult {
  std::vector<VertexPair> corners;
  bool corners_automatic = false;
  std::vector<std::array<int, 3>> patches;  ///< corner indices, counter-clockwise (closed)
  std::vector<std::array<int, 2>> edges;    ///< layout edges as corner indices (closed)
  /// Per layout edge: the vertex path on each mesh (closed; refined meshes' vertex ids).
  std::vector<std::vector<int>> source_paths, target_paths;
  /// Per face of each refined mesh: its patch (closed).
  std::vector<int> source_face_patch, target_face_patch;
  int source_steiner_vertices = 0, target_steiner_vertices = 0;
  // Disks: corner pairs added in pockets.
  int corners_added = 0;
  // Closed: what feature alignment and the retries did.
  int features = 0;  ///< inside features given
  int repartitions = 0;
  std::vector<VertexPair> feature_pairs_as_corners;
  std::vector<VertexPair> features_unaligned;
  int features_dropped = 0;
  int embedding_retries = 0;
  /// Embeddings that fell back to uniform weights (closed: count over both sides of every
  /// patch; disks: source and target, true when uniform).
  int embeddings_with_uniform_weights = 0;
  bool source_uniform_weights = false, target_uniform_weights = false;
  /// Closed: each mesh laid on the other through the embeddings (every vertex at its image, its
  /// own connectivity): triangles facing against that surface, and the median aspect ratio
  /// (longest edge² / 2·area) of the image triangles (docs/trajectories.md).
  int source_on_target_against = 0, target_on_source_against = 0;
  double source_on_target_aspect = 0.0, target_on_source_aspect = 0.0;
  // Several boundary loops: per source loop its target loop, and whether no pair tied them.
  std::vector<std::array<int, 2>> loop_correspondence;
  bool loops_automatic = true;
};

/// Everything stats.json says about the morph itself (the CLI adds the frames' measures).
struct MorphStats {
  std::string surface;  ///< "disk", "closed", "open" (several boundary loops), "closed genus G"
  int boundary_loops = 0;
  MeshCounts source, target;
  int matched_vertices = 0;
  int matched_edges = 0;
  int vro = 0, vso = 0;
  int eso_vro = 0, eso_first_pass = 0, eso_refine = 0;
  int forced_vro = 0, postponed_edges = 0, deferred_vro = 0;
  long long operations = 0;
  std::string interpolation;            ///< as resolved: "linear", "normalized" or "rigid"
  std::string interpolation_requested;  ///< as asked, "auto" included
  std::optional<CorrespondenceSummary> correspondence;
  LayoutResult layout;
  /// Seconds per step ("embed", "layout", "features", "correspondence", "match",
  /// "priorities", "schedule", "geomorph"), in the order run.
  std::vector<std::pair<std::string, double>> seconds;
};

/// A prepared (or loaded) morph: cheap to copy (shared, immutable).
class Morph {
 public:
  struct Impl;
  explicit Morph(std::shared_ptr<const Impl> impl);

  /// The mesh at time t in [0, 1]: frame(0) is the source, frame(1) the target, byte for byte.
  /// \throw UsageError for t outside [0, 1]
  TriangleMesh frame(double t) const;
  /// What was decided and counted. A morph read from a file knows only the counts
  /// (surface, vertices, operations, interpolation); the rest stays empty.
  const MorphStats& stats() const;
  /// Per source vertex: the target vertex it was matched with, or -1 (prepared morphs only).
  const std::vector<int>& source_to_target() const;
  /// Writes the compact morph file (what `metamorph extract` reads), atomically.
  /// \throw InputError naming the file when it cannot be written
  void save(const std::filesystem::path& file) const;

  const Impl& impl() const { return *impl_; }

 private:
  std::shared_ptr<const Impl> impl_;
};

/// The whole pipeline on two meshes of the same kind.
/// \throw InputError (a mesh that is not a valid disk or closed genus-0 surface, meshes of
///        different kinds, bad pairs, no consistent layout), NotSupportedError, UsageError (bad
///        options)
Morph prepare_morph(const TriangleMesh& source, const TriangleMesh& target,
                    const MorphOptions& options = {});

/// Reads a morph file written by Morph::save or `metamorph morph`.
/// \throw InputError naming the file: missing, truncated, corrupt, newer version
Morph read_morph(const std::filesystem::path& file);

}  // namespace metamorph
