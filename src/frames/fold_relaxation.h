#pragma once
// In-betweens without local folds (issue 18): a triangle of an in-between frame that faces away
// from where both ends point it has been turned over by the trajectories (a triangle that the
// correspondence turns in its plane while stretching it passes through zero area on a straight
// or rigidly turned line); its neighbours then fold across it and the surface crumples into
// itself. relax_folds pulls the corners of such triangles towards their neighbours (umbrella
// smoothing), each as far as its worst triangle is turned, so the fold flattens into the
// membrane its rim spans. The weights are continuous in the positions, so a frame moves
// continuously with t where its connectivity does not change; triangles facing as expected are
// never moved, and the ends (t = 0, 1) are never relaxed.

#include <vector>

#include "mesh/triangle_mesh.h"
#include "transform/motion_plan.h"

namespace metamorph {

struct FoldRelaxationOptions {
  /// A triangle starts to pull its corners once its normal is more than this far from its
  /// expected normal, fully when it faces the opposite way (cos falls linearly between).
  double onset_degrees = 60.0;
  /// Jacobi sweeps of the umbrella operator (each moves a fully weighted vertex to its
  /// neighbours' centroid; a fold of a few rings flattens in a few sweeps).
  int sweeps = 10;
};

/// The expected normal of every face of a frame at t (unit, or zero when the ends disagree too
/// much to say): the blend (1 - t) n0 + t n1 of the unit normals of the face's triangle at its
/// vertices' source ends (n0) and at their target ends (n1), both seen in the frame at t (the
/// whole object's turn of `motion`; identity for linear). `source_ends` and `target_ends`: every
/// vertex of `mesh` at the two ends of its trajectory.
/// \pre the three vectors have mesh's vertex count
std::vector<Vec3> expected_normals(const TriangleMesh& mesh, const std::vector<Vec3>& source_ends,
                                   const std::vector<Vec3>& target_ends, const MotionFrame& motion);

/// Moves the corners of the faces turned away from `expected` (same order as mesh.faces).
/// Returns the number of faces that pulled (weight > 0).
int relax_folds(TriangleMesh& mesh, const std::vector<Vec3>& expected,
                const FoldRelaxationOptions& options = {});

}  // namespace metamorph
