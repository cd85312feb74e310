#pragma once
// Generated test meshes: random disks (random points in the unit disk, Delaunay-triangulated,
// lifted to a random smooth height field). Used by the property tests, the benchmark and
// `metamorph generate`, so that everything runs without external data.

#include <cstdint>

#include "mesh/triangle_mesh.h"

namespace metamorph {

/// A disk with about `vertices` vertices (at least 16); deterministic for a given seed.
TriangleMesh make_random_disk(int vertices, std::uint64_t seed);

}  // namespace metamorph
