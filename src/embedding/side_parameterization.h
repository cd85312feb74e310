#pragma once
// Where the points of a patch side go, by the shape of the patch instead of the side's own
// arc length. Two meshes' patches laid on one domain triangle with each side by its own arc
// length correspond point for point along the sides whatever the patches' shapes, so the
// composite map is stretched wherever the two patches are shaped differently near a side
// (docs/trajectories.md, "The patch sides parameterized by conformal maps"). Here a patch is
// mapped onto the domain polygon conformally with its corners fixed and the side points free to
// slide along their sides (the minimizer of the discrete Dirichlet energy, which is the area
// of the domain plus the conformal energy); two patches mapped so have a composite map that is
// conformal up to the discretization. The side parameters it gives are then shared by the two
// patches holding a side (pipeline/patch_pipeline.cpp averages them), so the sides keep one
// exact parameterization and the embeddings stay the fold-over free mean-value maps.

#include <vector>

#include "embedding/boundary_layout.h"
#include "embedding/disk_domain.h"
#include "mesh/triangle_mesh.h"

namespace metamorph {

/// How the points of the sides shared by two patches are parameterized.
enum class SideParameterization {
  arc_length,  ///< normalized 3D arc length on each mesh (the paper's)
  conformal,   ///< conformal_side_params, averaged over the two patches of a side
};

/// Per vertex of `mesh`: its parameter on its side in the patch's discrete conformal map onto
/// `domain` (corners fixed at the domain's corners, every other boundary vertex free on the
/// straight side between them, interior free; cotangent weights clamped to be non-negative),
/// made non-decreasing along each side; -1 at interior vertices and corners (their parameter is
/// fixed). Empty when the system cannot be solved (a degenerate patch: the caller keeps the
/// arc length).
/// \pre `layout` was made for `mesh` (make_boundary_layout) with domain.corner_count() corners
std::vector<double> conformal_side_params(const TriangleMesh& mesh, const BoundaryLayout& layout,
                                          const DiskDomain& domain);

}  // namespace metamorph
