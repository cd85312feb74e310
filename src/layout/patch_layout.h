#pragma once
// Consistent patch layout (paper section 3.1, after Praun et al. 2001 and Kraevoy & Sheffer
// 2004): the same triangulation of k corresponding features on two closed genus-0 meshes, its
// edges realized as vertex-disjoint shortest edge paths, so that every layout triangle is a
// pair of corresponding disk patches.
//
// Paths are accepted greedily by their combined (scale-normalized) length. First they grow a
// spanning tree of the features (a path may not close a cycle yet, so no region can hold
// different features on the two meshes); then every layout face is split by the shortest
// diagonal that both meshes can realize inside that face, leaving and entering the features in
// the same wedges, until every face is a triangle (3k - 6 paths). A path is accepted only if on
// both meshes it touches no accepted path except at its two features and sits at the same
// place in the cyclic order of paths around both features, so the two layouts are the same
// cell complex. Where a mesh is too coarse for disjoint paths, edges inside the face are split
// (Steiner vertices at edge midpoints, on the surface).

#include <array>
#include <filesystem>
#include <optional>
#include <vector>

#include "core/outcome.h"
#include "embedding/disk_corners.h"
#include "mesh/triangle_mesh.h"

namespace metamorph {

struct PatchLayout {
  std::vector<VertexPair> features;            ///< the k corresponding features (pair order)
  std::vector<std::array<int, 2>> edges;       ///< layout edges as feature indices
  std::vector<std::vector<int>> source_paths;  ///< per edge: source vertices, edges[e][0] -> [1]
  std::vector<std::vector<int>> target_paths;  ///< the same on the target
  /// Layout triangles as feature indices, counter-clockwise as the mesh faces are.
  std::vector<std::array<int, 3>> patches;
  std::vector<int> source_face_patch;  ///< patch of each source face
  std::vector<int> target_face_patch;  ///< patch of each target face
  int source_steiner_vertices = 0;     ///< vertices added to the source (appended at the end)
  int target_steiner_vertices = 0;
};

struct PatchLayoutInput {
  TriangleMesh* mesh = nullptr;  ///< refined in place where Steiner vertices are needed
  std::filesystem::path file;
};

struct PatchLayoutOptions {
  /// --layout: the layout triangles to realize (feature indices, counter-clockwise seen from
  /// outside); empty: the layout is chosen by path length.
  std::vector<std::array<int, 3>> required_patches;
  std::filesystem::path required_file;  ///< for messages
  std::filesystem::path pairs_file;     ///< for messages naming features
  int max_steiner_rounds = 24;
  /// Layout edges fixed in advance, accepted before any other path (cycles included): feature
  /// indices and their vertex paths on both meshes, features at both ends; they must not touch
  /// each other except at features, and a region a cycle of them closes off must hold no other
  /// feature on either mesh. The virtual caps of open surfaces (pipeline/open_surface.h) are
  /// given this way, so that every boundary loop is a cycle of patch sides.
  struct SeedPath {
    int a = -1, b = -1;
    std::vector<int> source_path, target_path;
  };
  std::vector<SeedPath> seed_paths;
  /// Per feature, the feature of a glued surface it is a copy of (-1: its own), for the
  /// disk a genus-g surface is cut into (layout/genus_layout.h): no path joins two copies of
  /// one feature, and no two paths join copies of the same two features (seeds excepted: the
  /// two copies of a cut arc). Empty: every feature is its own.
  std::vector<int> feature_class;
  /// Vertices no path may pass through (features that must end up inside patches).
  std::vector<int> avoid_source;
  std::vector<int> avoid_target;
  /// Threads for tracing a candidate on the two meshes at once (0: one per core; 1: one after
  /// the other). The two searches are independent (each mesh has its own search state), so the
  /// paths are the same either way.
  int threads = 1;
  /// ... only when the smaller mesh has this many vertices: there a search floods up to ~10^5
  /// vertices (milliseconds) against tens of microseconds to start a thread; on a small mesh
  /// the thread would cost more than the search.
  int parallel_trace_from = 50000;
};

/// The layout, or the Failure (naming the pairs or layout file, or a mesh, and the features)
/// when no consistent layout exists: fewer than 4 features, features whose orders differ, a
/// required layout that cannot be traced. The meshes may be refined (Steiner vertices) even
/// when it fails: a caller that tries again starts from copies.
/// \pre both meshes closed, genus 0, consistently oriented the same way; features distinct
/// \throw InputError for a required layout (--layout) that is not a triangulated sphere over
///        the features (no other layout can stand in for the user's)
Outcome<PatchLayout> try_patch_layout(const PatchLayoutInput& source,
                                      const PatchLayoutInput& target,
                                      const std::vector<VertexPair>& features,
                                      const PatchLayoutOptions& options = {});

/// try_patch_layout for a caller with nothing else to try.
/// \throw InputError: the failure
PatchLayout build_patch_layout(const PatchLayoutInput& source, const PatchLayoutInput& target,
                               const std::vector<VertexPair>& features,
                               const PatchLayoutOptions& options = {});

}  // namespace metamorph
