#pragma once
// Open test surfaces of genus 0 with several boundary loops (issue 16 part 2): a closed mesh
// with round holes punched at random, well separated places.

#include <cstdint>

#include "mesh/triangle_mesh.h"

namespace metamorph {

/// `closed` with `holes` holes: every face whose centroid lies within a small angle (seen from
/// the vertex centroid) of a random centre is removed, then faces around pinched vertices
/// until the surface is a clean manifold again, and unused vertices are dropped (the others
/// keep their order). Deterministic for a given seed.
/// \pre `closed` is a closed genus-0 mesh, roughly star-shaped around its vertex centroid, with
///      enough vertices for the holes (a few hundred for 5)
/// \throw InputError when the punched surface does not have exactly `holes` loops.
TriangleMesh punch_holes(const TriangleMesh& closed, int holes, std::uint64_t seed);

}  // namespace metamorph
