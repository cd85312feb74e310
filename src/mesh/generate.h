#pragma once
// Generated test meshes: random disks (random points in the unit disk, Delaunay-triangulated,
// lifted to a random smooth height field) and random closed spheres, ellipsoids and blobs. Used by
// the property tests, the benchmark and `metamorph generate`, so that everything runs without
// external data.

#include <cstdint>

#include "mesh/triangle_mesh.h"

namespace metamorph {

/// A disk with about `vertices` vertices (at least 16); deterministic for a given seed.
TriangleMesh make_random_disk(int vertices, std::uint64_t seed);

enum class ClosedShape {
  sphere,     ///< the unit sphere
  ellipsoid,  ///< random semi-axes in [0.4, 1.6]
  blobby,     ///< a sphere with a few random smooth bumps and long protrusions (star-shaped)
  spiky,      ///< blobby plus six long thin spikes of a few vertices each (needle triangles)
};

/// A closed genus-0 mesh with `vertices` vertices (at least 8): random points on the unit
/// sphere, their convex hull (irregular connectivity), then a radial deformation into `shape`.
/// Deterministic for a given seed.
TriangleMesh make_random_closed(int vertices, std::uint64_t seed, ClosedShape shape);

}  // namespace metamorph
