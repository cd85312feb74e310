#pragma once
// Is a point-to-point map a reflection? An orientation-preserving map sends each triangle
// (a, b, c) onto a triangle (T a, T b, T c) whose normal agrees with the target's outward
// normal there; a mirrored map (left onto right) turns them over. Counting the turned-over
// image triangles tells the two apart without any extrinsic alignment.

#include <vector>

#include "mesh/triangle_mesh.h"

namespace metamorph {

/// The fraction of source triangles whose image (non-degenerate: three distinct target
/// vertices) faces against the target's area-weighted vertex normals: ~0 for a good map,
/// ~1 for a reflected one, ~0.5 for noise. 0.5 when no image triangle is non-degenerate.
/// \pre map has one target vertex per source vertex
double flipped_fraction(const TriangleMesh& source, const TriangleMesh& target,
                        const std::vector<int>& map);

}  // namespace metamorph
