#pragma once
// Flat swaps among the overlay faces a frame shows (docs/frame-quality.md, "Overlay faces
// swapped by their 3D shape"). An overlay glide's faces are the intersections of an old and a
// new triangulation, triangulated by their shape in the domain; many are slivers where old and
// new edges cross at a small angle, though the face pairs they make lie flat in 3D at that t
// (inside one old triangle near the window's begin, inside one new one near its end, inside one
// piece always). This pass swaps an edge between two overlay faces when that raises the smaller
// of their smallest 3D angles, the swap moves the surface by at most kOverlayFlatness times the
// new diagonal (is_flat_swap), the two new triangles face the way the old pair does, and the
// new edge exists nowhere else in the frame. Edges on a region's boundary (one overlay face)
// are never swapped, so the faces outside, and the patch sides, are untouched; the vertices do
// not move. Plain arithmetic in a fixed order, ported to viewer/src/morph.js bit for bit.

#include <functional>
#include <vector>

#include "mesh/triangle_mesh.h"

namespace metamorph {

/// How far a swap of an overlay edge may move the surface (relative to the new diagonal).
inline constexpr double kOverlayFlatness = 0.1;

/// Whether the two triangles (x, p, y) and (x, y, q) replacing (x, p, q) and (q, p, y) both
/// face the way the old pair does (their normals' pairwise dot products positive).
bool is_consistent_swap(const Vec3& x, const Vec3& p, const Vec3& y, const Vec3& q);

/// Swaps edges among `faces` (corner labels: >= 0 a morph vertex, < 0 ~k a glide point) as
/// described above: one sweep in face order, each face's edges retried after a swap of one of
/// them (at most 4 swaps per face). `position(label)` is the label's point at the frame's t;
/// `edge_elsewhere(a, b)`: whether the frame holds edge (a, b) outside `faces`.
/// \return the number of swaps
int swap_flat_overlay_edges(std::vector<Face>& faces, const std::function<Vec3(int)>& position,
                            const std::function<bool(int, int)>& edge_elsewhere);

}  // namespace metamorph
