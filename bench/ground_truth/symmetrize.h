#pragma once
// Exactly mirror-symmetric versions of a mesh, for the one ground-truth case where the true map of
// a mirrored copy is known: a symmetric shape's mirror image is the shape itself, so the right
// map is the identity on the surface and the reflected map is the wrong one.

#include "ground_truth/spatial_maps.h"
#include "mesh/triangle_mesh.h"

namespace metamorph::ground_truth {

/// Among the three principal planes through the centroid, the one whose reflection of the mesh's
/// vertices lies closest to the surface (a bilateral animal's left-right plane).
/// \pre `mesh` is a closed mesh of non-zero area.
Reflection best_mirror_plane(const TriangleMesh& mesh);

/// The half of `mesh` on the positive side of `plane` (triangles cut at the plane; only its largest
/// connected piece), glued to its mirror image along the cut. The result has sliver triangles along
/// the cut: remesh it. \throw InputError when the result is not one closed genus-0 manifold (the
/// plane cuts the shape
///        into several pieces or touches it without crossing).
TriangleMesh symmetrized(const TriangleMesh& mesh, const Reflection& plane);

}  // namespace metamorph::ground_truth
