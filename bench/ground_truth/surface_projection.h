#pragma once
// Closest points on a triangle mesh, as a face and barycentric coordinates, so that a point found
// on one mesh can be carried to another mesh with the same faces (a deformed copy) exactly.

#include <memory>

#include "mesh/triangle_mesh.h"

namespace metamorph::ground_truth {

struct SurfacePoint {
  int face = -1;
  Vec3 barycentric = Vec3::Zero();  ///< weights of the face's three corners, summing to 1
  Vec3 position = Vec3::Zero();

  /// The same face and weights on a mesh with the same faces (other vertex positions).
  Vec3 on(const TriangleMesh& mesh) const;
};

/// An AABB tree over a mesh's triangles (CGAL). The mesh must outlive the projector.
class SurfaceProjector {
 public:
  /// \pre `mesh` has at least one face; its indices are valid.
  explicit SurfaceProjector(const TriangleMesh& mesh);
  ~SurfaceProjector();
  SurfaceProjector(const SurfaceProjector&) = delete;
  SurfaceProjector& operator=(const SurfaceProjector&) = delete;

  /// The point of the surface closest to `query`.
  SurfacePoint closest(const Vec3& query) const;

 private:
  struct Tree;
  const TriangleMesh& mesh_;
  std::unique_ptr<Tree> tree_;
};

/// Index of the vertex of `mesh` nearest to `query` (ties: smaller index).
/// \pre `mesh` has at least one vertex.
int nearest_vertex(const TriangleMesh& mesh, const Vec3& query);

}  // namespace metamorph::ground_truth
