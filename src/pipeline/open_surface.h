#pragma once
// Genus-0 surfaces with several boundary loops (issue 16 part 2) through the closed pipeline.
// Every loop is closed by a virtual cap: a fan of faces around a cone vertex (appended after
// the input's vertices). The cone and 3 vertices of the loop become layout corners, and the
// cap's layout triangles (cone, corner, next corner) are given to the layout in advance: their
// sides are the spokes cone -> corner (one cap edge each) and the loop arcs between corners.
// So every loop is a cycle of patch sides on both meshes; a side vertex is never swapped, a VSO
// on it splits the side and a VRO closes along the straight side, so the cap patches hold only
// virtual faces at every t and are dropped from the morph before it is transformed. The frames
// are the real patches glued along their sides: every loop kept, its vertices on it, the end
// frames the open inputs. docs/open-meshes.md.

#include <filesystem>
#include <optional>
#include <vector>

#include "pipeline/patch_pipeline.h"

namespace metamorph {

/// The mesh with every loop closed by a fan around a cone at the loop's centroid (the cones
/// appended after the mesh's vertices, in loop order), oriented as the input.
TriangleMesh capped_mesh(const TriangleMesh& in, const std::vector<std::vector<int>>& loops);

/// Per source boundary loop, the target loop that pairs on boundary vertices tie it to (-1:
/// none); `on_loop` gets per source loop the indices of the pairs on it.
/// \throw InputError naming `pairs_file` as cap_open_pair does (one loop tied to two, a boundary
///        vertex to an interior one).
std::vector<int> loops_tied_by_pairs(const InputMesh& source, const InputMesh& target,
                                     const std::vector<VertexPair>& pairs,
                                     const std::filesystem::path& pairs_file,
                                     std::vector<std::vector<int>>& on_loop);

struct CappedPair {
  InputMesh source;  ///< capped: closed, one cone per loop appended after the input's vertices
  InputMesh target;
  int loops = 0;
  std::vector<int> target_loop_of;  ///< per source loop: its target loop
  bool loops_automatic = true;      ///< no --pairs tied any loop
  /// Layout corners: per loop its cone, then its loop corners; then the --pairs off the loops.
  std::vector<VertexPair> features;
  std::vector<int> cone_features;  ///< feature index of each loop's cone
  /// The cap triangles' sides (spokes and loop arcs) as fixed layout edges.
  std::vector<PatchLayoutOptions::SeedPath> seed_paths;
};

/// Caps both meshes, corresponds their loops and chooses each loop's corners. A --pairs line
/// on two boundary vertices ties their loops and is a corner of them; the other loops are
/// assigned automatically by the least total difference of the loops' centroids, sizes and
/// directions after the extrinsic fit of the capped meshes (layout/feature_selection.h).
/// \pre both meshes genus 0 with the same number (>= 2) of boundary loops
/// \throw InputError naming the pairs file for pairs that tie one loop to two loops (naming
///        both pairs), a boundary vertex to an interior one, or lie in different cyclic orders
///        along two loops; naming a mesh for a loop with fewer than 3 vertices.
CappedPair cap_open_pair(const InputMesh& source, const InputMesh& target,
                         const std::optional<std::vector<VertexPair>>& pairs,
                         const std::filesystem::path& pairs_file);

/// Drops the cap patches from `morph` (after make_surface_morph, before
/// build_surface_transformation) and makes its end frames the open inputs. `matched_vertices`
/// becomes the matches less the cones and Steiner vertices, so that m + n - k of the input
/// files bounds every frame's vertices (the core keeps that bound for the capped meshes).
/// \throw InternalError when a loop edge is not a layout side (the seeds guarantee it).
void drop_cap_patches(SurfaceMorph& morph, const SurfacePair& pair, const CappedPair& caps,
                      const InputMesh& source, const InputMesh& target);

/// The pipeline's first steps for several loops: cap_open_pair, then prepare_closed_pair on
/// the capped meshes with the caps' features and seeds (`options.pairs` and `seed_paths` are
/// set here; --layout and --features do not apply). Without pairs (and with
/// options.intrinsic), the correspondence stage's features at least 3 rings away from the loops
/// are layout corners too, unless the map is unsure or no layout joins them with the loops'
/// corners (then the loops' corners alone); `closed.correspondence` is what the stage found.
struct OpenPair {
  CappedPair caps;
  SurfacePair closed;
  int inside_features = 0;  ///< automatic features off the loops among the corners
};
OpenPair prepare_open_pair(const InputMesh& source, const InputMesh& target,
                           const std::optional<std::vector<VertexPair>>& pairs,
                           ClosedLayoutOptions options);

/// make_surface_morph + drop_cap_patches.
SurfaceMorph make_open_surface_morph(const CappedPair& caps, const SurfacePair& closed,
                                     const InputMesh& source, const InputMesh& target,
                                     const PriorityControl& control, Interpolation interpolation);

}  // namespace metamorph
