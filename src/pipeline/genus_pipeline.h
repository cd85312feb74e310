#pragma once
// Closed meshes of genus g >= 1 (issue 17; docs/architecture.md, "Higher genus"). Both meshes
// are cut along corresponding systems of 2g loops through corresponding base vertices
// (layout/system_of_loops.h) into disks with the same 4g-gon polygon schema. The two disks are
// one patch pair in a 4g-gon domain: every loop is two sides of it, and the two copies of each
// loop vertex are one global vertex with one side parameter (s on the side that walks the loop
// forwards, exactly 1 - s on the side that walks it backwards), matched once per loop, with one
// stamp; so, as with the shared sides of genus-0 patches, both copies see every event at the
// same time and the glued frames are closed manifolds of genus g.
//
// The base pair and the loops' images come from the correspondence stage (its most prominent
// feature, its dense map); with --pairs (1-3, all seeds of the map) the pairs are the first bases
// tried.

#include "pipeline/patch_pipeline.h"

namespace metamorph {

/// Layout, embedding and matching of a genus-g pair; the result goes to make_surface_morph.
/// \pre both meshes closed, of the same genus g >= 1
/// \throw InputError naming the mesh whose loops cannot be found or matched, or the pairs file
///        when a pair is unusable; for meshes of opposite orientation.
SurfacePair prepare_genus_pair(const InputMesh& source, const InputMesh& target,
                               const ClosedLayoutOptions& options);

}  // namespace metamorph
