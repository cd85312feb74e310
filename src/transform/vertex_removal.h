#pragma once
// VRO (paper Fig. 2c, section 3.4 Fig. 6b): removal of a source vertex. Its star is replaced by
// a triangulation of the hole chosen greedily by 3D quality among strictly convex empty ears
// (exact predicates); for a vertex on a domain side the hole is closed by the straight side.
// Then swaps that reduce the 3D distortion of the new triangles.

#include <vector>

#include "transform/transform_context.h"

namespace metamorph {

/// The triangles that would fill the hole of v; the check half of the check/do pair.
/// \throw InternalError if the hole cannot be triangulated (never for a valid star).
std::vector<Face> triangulate_removal_hole(const TransformContext& ctx, int v);

/// \pre v is a present vertex that does not exist in the target
void vertex_removal(TransformContext& ctx, int v);

}  // namespace metamorph
