#pragma once
// Self-intersecting triangle pairs of a frame (limbs passing through the body), found by CGAL's
// Polygon Mesh Processing: an AABB tree for the candidate pairs and exact predicates on them,
// so a count is never the product of rounding. Pairs that share an edge or a vertex count only
// when they really cross beyond what they share.

#include <array>
#include <filesystem>
#include <vector>

#include "mesh/triangle_mesh.h"

namespace metamorph {

struct SelfIntersections {
  long long pairs = 0;             ///< unordered pairs of non-degenerate faces that intersect
  long long degenerate_faces = 0;  ///< faces with collinear corners (CGAL reports them apart)
  std::vector<std::array<int, 2>> face_pairs;  ///< the pairs, as face indices of the mesh
};

/// \pre mesh is a manifold triangle mesh (every metamorph frame is)
/// \throw InputError naming `file` when the faces do not form a manifold surface
SelfIntersections find_self_intersections(const TriangleMesh& mesh,
                                          const std::filesystem::path& file);

}  // namespace metamorph
