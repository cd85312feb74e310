#pragma once
// SecondPassEdgeSwap() of the paper (section 3.3.2): per frame, swaps that improve the 3D
// aspect ratio of the interpolated mesh M(t) and stay valid (strictly convex) in the 2D domain.
// It works on the frame's own copy of the triangulation, so frames stay independent of each
// other; it never swaps a target edge, a source edge still protected at t, or a boundary edge,
// which is why it cannot spoil the exact end frames.

#include <vector>

#include "transform/morph_problem.h"
#include "transform/triangulation.h"

namespace metamorph {

/// \return the number of swaps done.
int second_pass_edge_swap(Triangulation& frame, const MorphProblem& problem, double t,
                          const std::vector<Vec3>& positions);

}  // namespace metamorph
