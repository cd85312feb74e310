#pragma once
// VSO (paper Fig. 2a/2b, section 3.4 Fig. 6a): insertion of a target vertex into the evolving
// triangulation at its domain position: 1:3 inside a face, 2:4 on an interior edge, 1:2 on a
// boundary edge; then local refinement swaps. A not-yet-removed source vertex at exactly the
// same domain position is removed first.

#include "transform/transform_context.h"

namespace metamorph {

/// Where a VSO of vertex v would go; the check half of the check/do pair.
/// \pre v is not present
Triangulation::Location locate_vertex_split(const TransformContext& ctx, int v, int hint);

/// \pre v is not present; ctx.now is the VSO's stamp
void vertex_split(TransformContext& ctx, int v, int hint);

}  // namespace metamorph
