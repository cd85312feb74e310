#pragma once
// One-rings and shortest edge paths on a closed triangle mesh: what the patch layout (paper
// section 3.1) and the automatic feature choice walk on.

#include <span>
#include <vector>

#include "mesh/triangle_mesh.h"

namespace metamorph {

/// The neighbours of every vertex of a closed, consistently oriented manifold mesh, in
/// counter-clockwise order (the order of the faces around the vertex). Face (v, ring[i],
/// ring[i + 1]) is a mesh face for every i (cyclically); ring_face(v, i) is its index.
class VertexRings {
 public:
  /// \pre `mesh` is a closed, consistently oriented 2-manifold (validate_mesh passed)
  explicit VertexRings(const TriangleMesh& mesh);

  std::span<const int> ring(int v) const {
    return {neighbours_.data() + offsets_[v], neighbours_.data() + offsets_[v + 1]};
  }
  int degree(int v) const { return offsets_[v + 1] - offsets_[v]; }
  /// Where ring(v) starts among all ring entries (0 .. entries() - 1): per-entry tables (the
  /// step lengths of the layout's path search) are indexed by offset(v) + i.
  int offset(int v) const { return offsets_[v]; }
  int entries() const { return static_cast<int>(neighbours_.size()); }
  /// The mesh face (v, ring(v)[i], ring(v)[i + 1]): the face that holds the directed edge
  /// v -> ring(v)[i].
  int ring_face(int v, int i) const { return faces_[offsets_[v] + i]; }
  /// Index of u in the ring of v, or -1 when u is not a neighbour.
  int position_in_ring(int v, int u) const;

 private:
  std::vector<int> offsets_;
  std::vector<int> neighbours_;
  std::vector<int> faces_;  ///< per ring entry, the face after it (see ring_face)
};

/// Dijkstra distances along mesh edges (3D lengths) from the nearest of `sources`.
std::vector<double> edge_path_distances(const TriangleMesh& mesh, const VertexRings& rings,
                                        std::span<const int> sources);

/// Lowers `distances` to the edge-path distance from `source` wherever that is shorter (the
/// search stops where it does not improve): farthest-point sampling adds one sample at a time.
void lower_edge_path_distances(const TriangleMesh& mesh, const VertexRings& rings, int source,
                               std::vector<double>& distances);

}  // namespace metamorph
