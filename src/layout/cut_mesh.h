#pragma once
// A mesh cut open along some of its edges (issue 17): every vertex split into one copy per
// sector of its face fan between cut (or boundary) edges; and the edge splits (Steiner
// vertices) that make room for cuts.

#include <array>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "mesh/triangle_mesh.h"

namespace metamorph {

struct CutMesh {
  TriangleMesh mesh;
  std::vector<int> original;  ///< copy -> vertex of the uncut mesh
};

/// The uncut mesh as a CutMesh (every vertex its own copy).
CutMesh uncut(const TriangleMesh& mesh);

/// Cuts `mesh` open along `edges` (pairs of its vertex ids, edges of its faces).
/// \pre mesh.mesh is a consistently oriented manifold (with or without boundary)
CutMesh cut_open(const CutMesh& mesh, const std::vector<std::array<int, 2>>& edges);

/// `mesh` cut open along paths of its vertices (each pair of consecutive vertices an edge; a
/// loop repeats its first vertex at its end): the loops of a system, the arcs to the holes.
/// \pre as cut_open
CutMesh cut_along(const TriangleMesh& mesh, const std::vector<std::vector<int>>& paths);

/// The directed half-edges a -> b of a face list, each with the face corner holding it (3 f +
/// the corner of a). Per vertex a flat list of its outgoing half-edges (no hashing: the loops
/// build one per cut surface, and a hash map of them was a fifth of a genus-2 morph's time).
class HalfEdges {
 public:
  HalfEdges(const std::vector<Face>& faces, int vertices);
  explicit HalfEdges(const TriangleMesh& mesh) : HalfEdges(mesh.faces, mesh.num_vertices()) {}
  /// The corner of the half-edge a -> b, or -1 when there is none.
  int find(int a, int b) const {
    if (a < 0 || a + 1 >= static_cast<int>(offsets_.size())) return -1;
    for (int k = offsets_[a]; k < offsets_[a + 1]; ++k)
      if (heads_[k] == b) return corners_[k];
    return -1;
  }
  bool contains(int a, int b) const { return find(a, b) >= 0; }

 private:
  std::vector<int> offsets_, heads_, corners_;
};
inline HalfEdges half_edges(const TriangleMesh& mesh) { return HalfEdges(mesh); }

/// Per vertex: whether it lies on a boundary edge.
std::vector<char> boundary_vertices(const TriangleMesh& mesh, const HalfEdges& he);

/// Interior edges of the cut surface with both ends on its boundary, as edges of the uncut
/// mesh: a region between two cuts without a vertex inside (no arc can cross it), or in a
/// final disk an edge that the convex-combination map would lay along a side (a dividing edge).
/// With `base` >= 0 only those within `rings` edges of one of its copies (where arcs start).
std::vector<std::array<int, 2>> boundary_chords(const CutMesh& cut, int base = -1, int rings = 0);

/// Splits each edge (given once, either way round) into two, with a Steiner vertex appended to
/// the mesh: not the exact midpoint but 2 % of the way from it into the face on the edge's
/// left, still on the surface, so that no triangle of a morph through the edge's two ends and
/// the new vertex is ever flat. Returns how many were split.
/// \pre every edge is an interior edge of `mesh`
int split_edges(TriangleMesh& mesh, std::vector<std::array<int, 2>> edges);

}  // namespace metamorph
