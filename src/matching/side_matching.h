#pragma once
// VertexMatching() along the sides two patches share (paper section 3.4): a source side vertex
// and a target side vertex of the same side are matched when they are mutual nearest
// neighbours by side parameter and moving the source vertex onto the target's parameter keeps
// *both* patches of the side fold-over free (exact). Done once per side, not per patch, so the
// two patches agree.

#include <array>
#include <vector>

#include "embedding/boundary_layout.h"
#include "matching/vertex_matching.h"
#include "mesh/triangle_mesh.h"

namespace metamorph {

/// One patch pair as the side matching sees it: its local source mesh, the mesh vertex of every
/// local vertex, its boundary layouts, the target embedding and the matching it updates.
struct SidePatch {
  const TriangleMesh* source_mesh = nullptr;
  const std::vector<int>* source_vertex = nullptr;  ///< local id -> mesh vertex
  const std::vector<int>* target_vertex = nullptr;
  const BoundaryLayout* source_layout = nullptr;
  const BoundaryLayout* target_layout = nullptr;
  const std::vector<Point2>* target_positions = nullptr;  ///< the target embedding
  VertexMatching* matching = nullptr;                     ///< in local ids; side matches are added
};

/// A side shared by two patches: its path on each mesh (mesh vertices, corners at both ends)
/// and the side parameter of every path vertex (strictly increasing, 0 and 1 at the ends).
struct SharedSide {
  std::array<int, 2> patches{};  ///< indices into the SidePatch list
  const std::vector<int>* source_path = nullptr;
  const std::vector<int>* target_path = nullptr;
  const std::vector<double>* source_params = nullptr;
  const std::vector<double>* target_params = nullptr;
};

/// \pre every patch matched inside (match_vertices with match_sides off); each side's interior
///      path vertices are boundary vertices of both its patches
void match_side_vertices(const std::vector<SidePatch>& patches,
                         const std::vector<SharedSide>& sides);

}  // namespace metamorph
