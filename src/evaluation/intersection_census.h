#pragma once
// What kind of self-intersection a frame has (issue 18's diagnosis): for each intersecting
// triangle pair, how far apart the two triangles are on the surface (a limb through the body is
// far, a crumpled fold is near), whether either triangle is part of a fold (a neighbour across
// an edge faces the other way), and whether either is turned over: more than a right angle from
// the normal its two ends give it at t (frames/fold_relaxation.h's expected_normals: the
// triangle of the same three vertices at their source points and at their target points, seen
// in the frame at t), so the trajectories turned it over, not the inputs.

#include <array>
#include <vector>

#include "mesh/triangle_mesh.h"

namespace metamorph {

struct IntersectionCensusOptions {
  /// Two triangles are "near" when some vertex of one is at most this many edges from a vertex
  /// of the other (0: they share a vertex), "distant" when more than `distant_edges`.
  int near_edges = 2;
  int distant_edges = 8;
  /// A fold: two triangles sharing an edge whose normals are more than this far apart (120°: the
  /// surface turns back on itself at that edge).
  double fold_degrees = 120.0;
};

struct IntersectionCensus {
  long long pairs = 0;
  long long near = 0;              ///< at most near_edges apart
  long long distant = 0;           ///< more than distant_edges apart
  long long at_fold = 0;           ///< either triangle is a fold triangle
  long long turned_over = 0;       ///< either triangle is turned over
  long long fold_triangles = 0;    ///< triangles of the frame at a fold
  long long turned_triangles = 0;  ///< triangles of the frame turned over
};

/// `pairs`: face indices of `mesh`; `expected`: per face its expected normal at t (unit, or zero
/// where the ends say nothing; expected_normals).
/// \pre the faces of `mesh` form a manifold surface; `expected` has mesh's face count
IntersectionCensus census_intersections(const TriangleMesh& mesh,
                                        const std::vector<std::array<int, 2>>& pairs,
                                        const std::vector<Vec3>& expected,
                                        const IntersectionCensusOptions& options = {});

}  // namespace metamorph
