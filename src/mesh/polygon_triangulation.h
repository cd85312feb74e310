#pragma once
// Polygon faces (quads and larger, common in OBJ and PLY files from modelling tools) as
// triangles: metamorph morphs triangle meshes, and a user's quad mesh should just work. Ear
// clipping in the polygon's own plane (Newell normal), taking at each step the ear with the
// largest smallest angle, so a planar quad is split along the diagonal that makes the better
// pair of triangles.

#include <optional>
#include <vector>

#include "mesh/triangle_mesh.h"

namespace metamorph {

/// The largest polygon that is triangulated (ear clipping is quadratic per ear).
constexpr int kMaxPolygonVertices = 256;

/// Triangles (counter-clockwise like the polygon) covering the simple polygon `polygon`, whose
/// vertex indices refer to `positions`.
/// \pre 3 < polygon.size() <= kMaxPolygonVertices, every index is valid
/// \return nothing when the polygon cannot be triangulated: it repeats a vertex, is degenerate
///         (no area in its plane) or is self-intersecting.
std::optional<std::vector<Face>> triangulate_polygon(const std::vector<Vec3>& positions,
                                                     const std::vector<int>& polygon);

}  // namespace metamorph
