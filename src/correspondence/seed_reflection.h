#pragma once
// Whether the user's seeds ask for a reflection. The seeds are explained twice, by maps fitted
// the same way: the orientation-preserving candidates (rigid starts, tips, descriptors, each
// refined by ZoomOut), and a reflected rigid fit (the source mirrored, fitted to the target as
// the rigid starts are, refined by ZoomOut). A mirrored seed set (the source's left hoof
// paired with the target's right one) is kept much better by the reflection; seeds on the
// shapes' mirror plane (nose, tail), which a reflection leaves in place, are kept alike by
// both, however far both miss them on two different shapes: they never ask for a reflection.

#include "correspondence/candidate_maps.h"
#include "mesh/triangle_mesh.h"

namespace metamorph {

/// The best rigid start of the source mirrored through its first coordinate (so every map it
/// gives turns the surface over), with its affine ICP and ZoomOut, as a map of the unmirrored
/// source proxy: the orientation-reversing twin of the candidate "extrinsic fit 1 + ZoomOut".
/// Its seed_error is the seeds' error under a reflection.
/// \pre source and target are the meshes of ctx's proxies
Candidate reflected_candidate(const MapContext& ctx, const TriangleMesh& source,
                              const TriangleMesh& target);

}  // namespace metamorph
