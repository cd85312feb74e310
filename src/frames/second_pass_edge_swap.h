#pragma once
// SecondPassEdgeSwap() of the paper (section 3.3.2): per frame, swaps that improve the 3D
// triangles of the interpolated mesh M(t) and stay valid (strictly convex) in the 2D domain.
// It works on the frame's own copy of the triangulation, so frames stay independent of each
// other. It never swaps a boundary edge, and it never changes the frames at t = 0 and t = 1
// (the aspect criterion swaps no protected edge; the angle criterion does not run there).
//
// Two criteria (docs/frame-quality.md):
//   - aspect_ratio (the paper's; morph files of version 1 and 2): a swap raises the smaller
//     area / perimeter^2 of the two triangles; protected edges always stay;
//   - smallest_angle (the default): a swap raises the smaller of the two triangles' smallest
//     angles (Lawson's criterion, on the 3D triangles), for 0 < t < 1 only. A protected edge (a
//     target edge, or a source edge before its dissolve stamp) may be swapped only when the swap
//     hardly moves the surface: the two diagonals lie within kProtectedFlatness of the new
//     diagonal's length of each other, so no feature the protection keeps (a crease, a target
//     edge's shape) is lost, and the connectivity still becomes the target's at t = 1 (a swap
//     undone there moves the surface by at most that much).

#include <cstdint>
#include <vector>

#include "transform/morph_problem.h"
#include "transform/triangulation.h"

namespace metamorph {

enum class SecondPassCriterion : std::uint8_t { aspect_ratio, smallest_angle };

/// How far (distance between the two diagonals along their common normal, relative to the new
/// diagonal's length) a swap of a protected edge may move the surface.
inline constexpr double kProtectedFlatness = 0.1;

/// 1 - cos of the smallest angle of triangle (a, b, c) in 3D: 0 for a degenerate triangle,
/// 1/2 for an equilateral one; ordered like the smallest angle. Plain arithmetic on the
/// components in a fixed order (no libm), so the browser player computes the same bits.
double smallest_angle_quality(const Vec3& a, const Vec3& b, const Vec3& c);

/// Whether swapping the diagonal (p, q) of quadrilateral (x, p, y, q) to (x, y) moves the
/// surface by at most `flatness` times |y - x| (see above).
bool is_flat_swap(const Vec3& x, const Vec3& p, const Vec3& y, const Vec3& q, double flatness);

/// `frozen` (may be null, else one entry per triangle id): triangles whose edges are never
/// swapped (those an overlay glide replaces in this frame, frames/overlay_glide.h).
/// \return the number of swaps done.
int second_pass_edge_swap(Triangulation& frame, const MorphProblem& problem, double t,
                          const std::vector<Vec3>& positions,
                          SecondPassCriterion criterion = SecondPassCriterion::smallest_angle,
                          const std::vector<char>* frozen = nullptr);

}  // namespace metamorph
