#pragma once
// Open test meshes with the boundary configurations a straight-sided disk domain cannot take as
// they are (issue 16): ears (a triangle with two boundary edges, i.e. a boundary vertex of
// valence 2), chords (interior edges between two boundary vertices) and long straight boundary
// runs. The pipeline must split them with Steiner vertices, never refuse them.

#include "mesh/triangle_mesh.h"

namespace metamorph::testing {

/// `disk` with `ears` triangles glued onto boundary edges spread along its loop, each pointing
/// outward in the plane of its neighbour: its tip is a boundary vertex of valence 2 and the
/// edge it covers becomes a chord.
/// \pre `disk` is a valid disk
TriangleMesh with_boundary_ears(TriangleMesh disk, int ears);

/// A triangle strip of `length` quads bent along a half circle: every vertex is on the
/// boundary, every interior edge is a chord, both end triangles are ears.
TriangleMesh triangle_strip(int length);

/// An n x n grid on a gentle height field, every quad split by the same diagonal: four long
/// straight boundary runs, and two of its corners are ears.
TriangleMesh grid_disk(int n);

}  // namespace metamorph::testing
