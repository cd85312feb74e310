#pragma once
// The 3D vector arithmetic of the per-frame swaps (second_pass_edge_swap, overlay_swap), written
// out term by term in one fixed order: the browser player (viewer/src/morph.js) computes the
// same sums in the same order and so gets the same bits, which Eigen's expression templates
// (free to reorder or fuse) would not promise.

#include "mesh/triangle_mesh.h"

namespace metamorph::frame_math {

/// The swaps refine narrow triangles only: an edge between two triangles whose smallest angles
/// are both above 1 - cos(9.9 degrees) is left alone (measured on max-planck -> venus, refining
/// up to 25.8 degrees made 2.5 times the swaps, the player's frames 2.8 times slower, for the
/// same angles; docs/frame-quality.md).
constexpr double kNarrowAngle = 0.015;

struct D3 {
  double x, y, z;
};
inline D3 minus(const Vec3& a, const Vec3& b) {
  return {a.x() - b.x(), a.y() - b.y(), a.z() - b.z()};
}
inline double dot(const D3& a, const D3& b) { return (a.x * b.x + a.y * b.y) + a.z * b.z; }
inline D3 cross(const D3& a, const D3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

}  // namespace metamorph::frame_math
