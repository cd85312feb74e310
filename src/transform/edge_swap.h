#pragma once
// ESO (paper Fig. 2d): the local-refinement swaps that follow VSO and VRO. A swap is done only
// when the edge is free (a new edge, or a source edge whose dissolve stamp has passed; never a
// target edge, never a boundary edge), the quadrilateral is strictly convex in 2D (exact), and
// it raises the smaller 3D aspect ratio area/perimeter^2 of the two triangles.

#include <array>
#include <vector>

#include "transform/transform_context.h"

namespace metamorph {

/// Tries the given edges and, after each swap, the four edges of its quadrilateral, until no
/// swap improves (bounded by a multiple of the number of edges given).
/// \return the number of swaps done.
int refine_by_swaps(TransformContext& ctx, std::vector<std::array<int, 2>> edges,
                    OperationKind kind);

}  // namespace metamorph
