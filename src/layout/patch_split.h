#pragma once
// Repartition of one patch pair (paper section 3.2, Fig. 1): when warping a patch's inside
// features folds its embedding, the patch pair is split along partition paths that run through
// one of the features, and the subpatches are embedded and warped again.
//
// Our patches are triangles of the layout, so a partition through feature F is three paths from
// F to the patch corners. On the target they are the straight segments from F to the corners in
// its embedding, realized as continuous edge paths that stay close to the segment (a Dijkstra
// search whose step cost grows with the distance from the segment, so a path never jumps the way
// joining a line's crossings would). That target partition decides which subpatch each other
// feature belongs to. The source paths follow the straight segments of the source's own
// embedding (fold-over free, unlike the warped one), but may not cross a "tether": a blocked edge
// chain from each other source feature to the old side of its target subpatch. So the features
// are divided alike on both meshes by construction, the way the paper's line through the common
// embedding divides them. F becomes a corner of three subpatches, and the layout is again a
// triangulation. The split is refused (std::nullopt) when the paths cannot be realized.
// Check/do pair: plan_patch_split, then apply_patch_split.

#include <array>
#include <optional>
#include <vector>

#include "core/predicates.h"
#include "embedding/boundary_layout.h"
#include "layout/patch_layout.h"
#include "mesh/triangle_mesh.h"

namespace metamorph {

/// One mesh's side of a patch pair, as the split needs it (all ids local to the patch mesh).
struct EmbeddedPatch {
  const TriangleMesh* mesh = nullptr;           ///< the patch's faces
  const std::vector<int>* global_of = nullptr;  ///< local vertex -> vertex of the whole mesh
  const BoundaryLayout* boundary = nullptr;     ///< corners in the patch's corner order
  const std::vector<Point2>* domain = nullptr;  ///< fold-over free embedding guiding the paths
};

struct PatchSplit {
  int patch = -1;                ///< layout patch that is split
  std::array<int, 3> corners{};  ///< its features in corner order (counter-clockwise)
  VertexPair feature;            ///< the new layout corner (whole-mesh ids)
  /// Per corner c: the path from the feature to corner c (whole-mesh ids).
  std::array<std::vector<int>, 3> source_paths, target_paths;
  /// Per local face: the subpatch it falls in; subpatch c is (corner c, corner c + 1, feature).
  std::vector<int> source_face_subpatch, target_face_subpatch;
};

/// Plans the split of `patch` at the feature with local ids `source_feature` /
/// `target_feature`; `other_features` (local source, local target) must each end up in the same
/// subpatch on both meshes. Returns std::nullopt when no such split is found.
/// \pre both domains are fold-over free embeddings in the same corners; the feature vertices
///      are interior; `corners` are the patch's layout features in corner order
std::optional<PatchSplit> plan_patch_split(int patch, const std::array<int, 3>& corners,
                                           const EmbeddedPatch& source, const EmbeddedPatch& target,
                                           int source_feature, int target_feature,
                                           const std::vector<std::array<int, 2>>& other_features);

/// Adds the split's feature, its three edges and the two new patches to `layout`, and relabels
/// the faces of the split patch (face order as extract order: the mesh's faces of that patch).
void apply_patch_split(PatchLayout& layout, const PatchSplit& split);

}  // namespace metamorph
