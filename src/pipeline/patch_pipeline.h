#pragma once
// The one patch pipeline, for every surface kind, one call per step:
//   a layout (closed genus 0: pipeline/closed_layout.h; several loops: pipeline/open_surface.h;
//   genus g: pipeline/genus_pipeline.h; a disk: pipeline/disk_pair.h, its own single patch)
//   -> embed_patches -> match_patches -> make_surface_morph -> build_surface_transformation
//   -> SurfaceFrameBuilder::frame_at
// (pipeline/closed_preparation.h runs the first steps with feature alignment and retries).
// Each layout triangle becomes a disk patch pair embedded in the same exact triangle domain;
// sides shared by two patches get one arc-length parameterization, so both patches see the
// same points on them. A disk is one patch with no shared side (local ids = global ids).

#include <array>
#include <filesystem>
#include <optional>
#include <vector>

#include "correspondence/correspondence.h"
#include "embedding/boundary_layout.h"
#include "embedding/disk_corners.h"
#include "embedding/disk_domain.h"
#include "embedding/embedding.h"
#include "embedding/map_relaxation.h"
#include "embedding/side_parameterization.h"
#include "layout/feature_selection.h"
#include "layout/patch_layout.h"
#include "matching/vertex_matching.h"
#include "pipeline/input_mesh.h"
#include "pipeline/surface_kind.h"
#include "priority/priority_control.h"
#include "transform/multi_patch_transformation.h"

namespace metamorph {

struct ClosedLayoutOptions {
  /// --pairs: with 4 or more, the layout corners; with 1-3, seeds of the automatic
  /// correspondence; without, automatic features.
  std::optional<std::vector<VertexPair>> pairs;
  std::filesystem::path pairs_file;
  std::optional<std::filesystem::path> layout_file;  ///< --layout
  FeatureSelectionOptions features;                  ///< for automatic features
  /// Automatic features from the intrinsic correspondence (correspondence/correspondence.h);
  /// false: from the extrinsic alignment alone (feature_selection.h), as a fallback.
  bool intrinsic = true;
  /// With automatic features and no --features: the correspondence's dense-map samples are
  /// aligned inside the patches (section 3.2), so the morph follows the dense map.
  bool dense_features = true;
  CorrespondenceOptions correspondence;
  int threads = 0;  ///< for the patch embeddings (0: one per core)
  /// --features: pairs to align inside the patches (section 3.2); no layout path touches them.
  std::vector<VertexPair> inside_features;
  std::filesystem::path features_file;
  /// The inside features are automatic (dense-map samples): one that no layout places, even
  /// as a corner, is left unaligned (reported) instead of being an error.
  bool inside_features_optional = false;
  /// Genus g >= 1: always split the cut disks into triangular patches (layout/genus_layout.h);
  /// false: one 4g-gon disk patch, split only where it folds over.
  bool genus_patches = false;
  /// Layout edges fixed in advance (PatchLayoutOptions::seed_paths), indices into `pairs`.
  std::vector<PatchLayoutOptions::SeedPath> seed_paths;
  MapRelaxationOptions relax_map;  ///< --relax-map: relax_patch_maps before the matching
  /// --side-params: how embed_patches parameterizes the shared sides.
  SideParameterization side_parameterization = SideParameterization::arc_length;
};

/// Side parameter of every vertex of a layout path (or loop), by normalized arc length from its
/// first vertex, snapped to the exact parameter grid and kept strictly increasing; 0 and 1 at
/// the ends; the Failure naming `file` when the path is too short to parameterize.
Outcome<std::vector<double>> path_params(const TriangleMesh& mesh, const std::vector<int>& path,
                                         const std::filesystem::path& file);

/// One layout triangle as a disk patch pair.
struct PatchPair {
  /// Layout triangles: their feature indices in the domain's corner order (unused for a disk
  /// or a genus-g disk, whose corners are the domain's k corners).
  std::array<int, 3> features{};
  TriangleMesh source_mesh;  ///< the patch's faces, local vertex ids
  TriangleMesh target_mesh;
  std::vector<int> source_vertex;  ///< local id -> vertex of the (refined) source mesh
  std::vector<int> target_vertex;
  BoundaryLayout source_layout;
  BoundaryLayout target_layout;
  Embedding source_embedding;
  Embedding target_embedding;
  /// Features aligned inside this patch, (local source, local target): the source embedding
  /// is warped so that each sits on its partner's domain point, and they are matched.
  std::vector<std::array<int, 2>> inside_features;
  VertexMatching matching;  ///< in local ids
};

/// What feature alignment inside the patches did (section 3.2).
struct FeatureAlignmentStats {
  int features = 0;      ///< --features pairs
  int repartitions = 0;  ///< patch pairs split at a feature that folded their warp
  /// --features pairs (index in the file) that became layout corners of a rebuilt layout
  /// because no repartition placed them.
  std::vector<int> features_as_corners;
  /// --features pairs left unmatched because neither a repartition nor a rebuilt layout placed
  /// them without folding or displacing the others (dense features; never silently).
  std::vector<int> features_unaligned;
};

/// Both meshes cut into corresponding disk patches, embedded and (after match_patches) matched:
/// what make_surface_morph needs, whatever the surface kind.
struct SurfacePair {
  InputMesh source;  ///< with Steiner vertices appended, if any were needed
  InputMesh target;
  TriangleMesh unrefined_source;  ///< the input meshes as read
  TriangleMesh unrefined_target;
  PatchLayout layout;
  bool features_automatic = false;
  double feature_seconds = 0.0;  ///< time spent choosing the automatic features
  /// What the automatic correspondence decided (automatic features or 1-3 seed pairs).
  std::optional<Correspondence> correspondence;
  /// The pairs aligned inside the patches: --features, or the correspondence's samples.
  std::vector<VertexPair> inside_features;
  int embedding_retries = 0;   ///< automatic layouts given more features to embed cleanly
  double embed_seconds = 0.0;  ///< time spent in embed_patches (the last, successful one)
  int features_dropped = 0;    ///< automatic features given up because no layout joined them
  FeatureAlignmentStats alignment;
  int corners_added = 0;  ///< a disk: corner pairs added in pockets (embedding/disk_refinement.h)
  DiskDomain domain{3};
  /// How embed_patches parameterizes the shared sides (from ClosedLayoutOptions).
  SideParameterization side_parameterization = SideParameterization::arc_length;
  std::vector<PatchPair> patches;
  /// Per layout edge: the side parameter of each path vertex (source and target).
  std::vector<std::vector<double>> source_side_params, target_side_params;
};

/// Section 3.3 per patch: extraction and embedding into the triangle domain, `threads` patches
/// at a time (0: one per core; the result does not depend on it). With `changed`, only those
/// patches are (re-)embedded and the others kept: after a repartition or a refinement inside
/// some patches, the faces and sides of the others are as they were.
/// The Failure naming the mesh when a patch has no fold-over free embedding (or a side too
/// short to parameterize, or an interior edge across one side): the caller may lay out again.
/// With `pair.side_parameterization` conformal, a side's parameters are the average of its two
/// patches' conformal ones (embedding/side_parameterization.h), blended with a tenth of the arc
/// length; with `changed`, a side held by a patch that is kept keeps that patch's parameters.
Status embed_patches(SurfacePair& pair, int threads = 0, const std::vector<int>& changed = {});

/// VertexMatching() in every patch (the inside features first), then along the shared sides;
/// a patch without shared sides (a disk) matches its side vertices itself.
/// \pre embed_patches (and align_inside_features, if any) ran
void match_patches(SurfacePair& pair, int threads = 0);

/// With `options.enabled`, every patch's source (or target, or both) embedding relaxed against
/// the other (embedding/map_relaxation.h; the boundary and the inside features stay); a no-op
/// otherwise.
/// \pre embed_patches (and align_inside_features, if any) ran, match_patches did not
void relax_patch_maps(SurfacePair& pair, const MapRelaxationOptions& options, int threads = 0);

/// Priority calculation and control on the whole meshes, the motion plan (once), then one disk
/// problem per patch. Without shared sides (a disk) the core keeps the vertex-count bound itself
/// and unmatched source Steiner vertices leave first; otherwise the bound is kept globally
/// (defer_removals_globally).
/// \pre match_patches (or, genus g, its own matching) ran
SurfaceMorph make_surface_morph(const SurfacePair& pair, const PriorityControl& control,
                                Interpolation interpolation = Interpolation::linear);

}  // namespace metamorph
