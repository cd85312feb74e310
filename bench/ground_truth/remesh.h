#pragma once
// Remeshed copies of a closed mesh for the correspondence ground truth: the same surface with a
// different vertex count and connectivity (CGAL Polygon Mesh Processing isotropic_remeshing, which
// projects every new vertex back onto the input surface).

#include "mesh/triangle_mesh.h"

namespace metamorph::ground_truth {

struct RemeshOptions {
  int target_vertices = 0;  ///< wanted vertex count (reached within a few percent)
  int iterations = 5;       ///< isotropic_remeshing iterations per attempt
  int attempts = 3;         ///< edge-length corrections towards target_vertices
};

/// The surface of `mesh` remeshed to about `options.target_vertices` vertices with near-equilateral
/// triangles, oriented like the input (counter-clockwise seen from outside).
/// \pre `mesh` is a closed, oriented 2-manifold; options.target_vertices >= 16.
/// \throw InputError when the mesh is not a valid polygon mesh for CGAL or the result is not
///        closed with the input's Euler characteristic.
TriangleMesh remesh_to_vertex_count(const TriangleMesh& mesh, const RemeshOptions& options);

}  // namespace metamorph::ground_truth
