#pragma once
// Feature alignment inside a patch by radial basis functions (paper section 3.2): the source
// embedding is warped so that each source feature lands exactly on its target partner's domain
// position while the patch boundary stays where it is. The warp is a thin-plate spline, the RBF
// that minimizes bending energy in the plane: of all smooth displacement fields through the
// constraints it bends the embedding least, which keeps fold-overs rare; the result is checked
// with exact predicates, and the caller repartitions or makes the feature a corner when it folds
// (pipeline/feature_alignment.h).

#include <vector>

#include "core/predicates.h"
#include "embedding/boundary_layout.h"
#include "mesh/triangle_mesh.h"

namespace metamorph {

struct WarpFeature {
  int vertex = -1;  ///< interior vertex of the patch mesh
  Point2 target;    ///< where it must land in the domain
};

struct FeatureWarp {
  std::vector<Point2> positions;  ///< warped embedding (boundary and features exact)
  int first_folded_face = -1;     ///< -1 when fold-over free (exact test)
};

/// Boundary anchors used by the spline: the corners and up to this many boundary vertices
/// spread evenly along the loop (every boundary vertex stays fixed regardless).
inline constexpr int kWarpBoundaryAnchors = 96;

/// \pre `positions` is a fold-over free embedding of `mesh` with boundary `layout`; the features
///      are distinct interior vertices
/// \throw UsageError when a feature is a boundary vertex or repeats.
FeatureWarp warp_to_features(const TriangleMesh& mesh, const BoundaryLayout& layout,
                             const std::vector<Point2>& positions,
                             const std::vector<WarpFeature>& features);

}  // namespace metamorph
