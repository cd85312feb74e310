#pragma once
// Where each boundary vertex of a disk mesh goes on the domain polygon: corners at polygon
// vertices, the vertices between two corners on the straight side between them by normalized
// 3D arc length (snapped to the exact parameter grid of DiskDomain).

#include <array>
#include <optional>
#include <vector>

#include "mesh/triangle_mesh.h"

namespace metamorph {

struct BoundaryLayout {
  std::vector<int> loop;             ///< boundary vertices in loop order, loop[0] is corner 0
  std::vector<int> corner_vertices;  ///< mesh vertex of each corner, in loop order
  std::vector<int> side_of;          ///< per mesh vertex: side index, or -1 for interior
  std::vector<double> param_of;      ///< per mesh vertex: parameter on its side (corner: 0)
  std::vector<int> corner_index_of;  ///< per mesh vertex: corner index, or -1

  int corner_count() const { return static_cast<int>(corner_vertices.size()); }
  bool is_boundary(int v) const { return side_of[v] >= 0; }
  /// True when v lies on the closed side (including both of its corners).
  bool on_closed_side(int v, int side) const;
};

/// \pre `loop` is the mesh's only boundary loop (in half-edge direction) and every corner is on
///      it, listed in loop order starting anywhere.
/// \throw InputError if a corner is not on the loop, repeats, or sides are too short to snap.
BoundaryLayout make_boundary_layout(const TriangleMesh& mesh, const std::vector<int>& loop,
                                    const std::vector<int>& corners);

/// An interior edge whose two ends lie on the same straight side. Such an edge would collapse
/// to a segment of the boundary in any convex-combination map (Floater's "dividing edge").
std::optional<std::array<int, 2>> find_dividing_edge(const TriangleMesh& mesh,
                                                     const BoundaryLayout& layout);

}  // namespace metamorph
