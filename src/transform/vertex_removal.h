#pragma once
// VRO (paper Fig. 2c, section 3.4 Fig. 6b): removal of a source vertex. Its star is replaced by
// a triangulation of the hole chosen greedily by 3D quality among strictly convex empty ears
// (exact predicates); for a vertex on a domain side the hole is closed by the straight side.
// Then swaps that reduce the 3D distortion of the new triangles.

#include <vector>

#include "transform/transform_context.h"

namespace metamorph {

/// What a VRO of v would do: the star it removes and the triangles that fill the hole; the check
/// half of the check/do pair.
struct RemovalHole {
  std::vector<int> star;    ///< triangles around v
  std::vector<Face> faces;  ///< their replacement
};
/// \throw InternalError if the hole cannot be triangulated (never for a valid star).
RemovalHole triangulate_removal_hole(const TransformContext& ctx, int v);

/// \pre v is a present vertex that does not exist in the target
void vertex_removal(TransformContext& ctx, int v);

}  // namespace metamorph
