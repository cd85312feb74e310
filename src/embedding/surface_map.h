#pragma once
// The map from the domain back to a surface: a point of the domain is located in an embedded
// triangle (exact predicates; a uniform grid of triangles makes it O(1) on average) and mapped
// to 3D by barycentric interpolation. The snapped source embedding gives the source position of
// a vertex that VSO inserts; the target embedding gives the target position of a vertex that VRO
// removes.

#include <vector>

#include "core/predicates.h"
#include "core/uniform_grid.h"
#include "mesh/triangle_mesh.h"

namespace metamorph {

class SurfaceMap {
 public:
  /// \pre `domain` is a fold-over free embedding of `mesh`
  SurfaceMap(const TriangleMesh& mesh, const std::vector<Point2>& domain);

  /// Surface point at domain position q (exactly the vertex position at a vertex).
  /// \throw InternalError if q lies outside the embedding.
  Vec3 evaluate(const Point2& q) const;

 private:
  const TriangleMesh& mesh_;
  const std::vector<Point2>& domain_;
  UniformGrid grid_;
};

}  // namespace metamorph
