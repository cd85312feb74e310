#pragma once
// Open test surfaces with boundary loops (issue 16 part 2; of genus g, issue 17): a closed mesh
// with round holes punched at random, well separated places.

#include <cstdint>

#include "mesh/triangle_mesh.h"

namespace metamorph {

/// `closed` with `holes` holes: every face whose centroid lies within a small angle (seen from
/// the vertex centroid) of a random centre is removed, then faces around pinched vertices
/// until the surface is a clean manifold again, and unused vertices are dropped (the others
/// keep their order). Deterministic for a given seed.
/// Where a draw of the centres changes the genus (a hole through a handle's wall) or merges
/// holes, the centres are drawn again (up to 16 times, the holes smaller each time).
/// \pre `closed` is a closed mesh (of any genus), roughly star-shaped around its vertex
///      centroid, with enough vertices for the holes (a few hundred for 5)
/// \throw InputError when no draw gives exactly `holes` loops and the closed mesh's genus.
TriangleMesh punch_holes(const TriangleMesh& closed, int holes, std::uint64_t seed);

}  // namespace metamorph
