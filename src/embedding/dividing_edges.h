#pragma once
// Dividing edges of a disk on a straight-sided domain: an interior edge whose two ends lie on
// one closed side would collapse onto that side in any convex-combination map (Floater). Ears
// (a triangle with two boundary edges, i.e. a boundary vertex of valence 2 between two vertices
// of its side) are the commonest case: their third edge is a dividing edge. Each one is split
// at its midpoint by a Steiner vertex, which is interior, so the split edge and its two halves'
// new edges are all harmless; the surface does not change.

#include <optional>

#include "embedding/boundary_layout.h"
#include "mesh/triangle_mesh.h"

namespace metamorph {

/// Splits every dividing edge of `mesh` (see find_dividing_edge) at its midpoint, appending the
/// Steiner vertices after the existing vertices and the new faces after the existing faces, and
/// extends `layout`'s per-vertex arrays for them (interior vertices). Returns the number of
/// vertices added. Afterwards find_dividing_edge(mesh, layout) finds none.
/// \pre `layout` was made for `mesh` (make_boundary_layout), the mesh is a valid disk
int split_dividing_edges(TriangleMesh& mesh, BoundaryLayout& layout);

/// A deep dividing edge: one whose ends are more than `max_between` loop vertices apart along
/// their side. The chords nested inside it (a triangle strip along one side is a stack of them)
/// cut off a pocket whose every boundary vertex is on that side; after splitting, its Steiner
/// vertices sit a geometrically shrinking distance off the side, below double precision a few
/// levels deep. The side needs a corner inside instead.
struct DomainPocket {
  int side = -1;
  int middle = -1;  ///< the loop vertex halfway between the edge's ends along the side (strictly
                    ///< inside the side): the new corner
};

/// The deep dividing edge of `mesh` that spans the most loop vertices, if any.
std::optional<DomainPocket> find_domain_pocket(const TriangleMesh& mesh,
                                               const BoundaryLayout& layout, int max_between = 6);

}  // namespace metamorph
