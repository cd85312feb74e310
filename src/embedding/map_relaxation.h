#pragma once
// The composite map between the two surfaces (target embedding, then the source embedding
// inverted) made less stretched inside one patch: the target's interior vertices are moved in
// the common domain so that each target triangle, laid on the source surface through the
// source's embedding, keeps its shape (after Kraevoy & Sheffer 2004 and Schreiner et al. 2004,
// who relax one mesh in the common domain against a symmetric stretch energy). The patch's
// boundary (exact sides shared with the neighbouring patches) never moves, and a move is kept
// only when every triangle around the vertex stays strictly counter-clockwise (exact
// orientation test), so the relaxed embedding is fold-over free like the one it started from.
//
// Why the target: the source embedding carries the feature warp (section 3.2) and every later
// step reads both; relaxing one side is enough to change the map. Energy per target triangle:
// area × (|A|² + |A⁻¹|²) (the symmetric Dirichlet energy) of the linear map A from the triangle
// (in 3D, its own plane) to the triangle of its three image points on the source surface,
// scaled so that both patches have the same area. It is infinite on a degenerate image and
// minimal on an isometry, so it penalizes the slivers and the size changes alike.

#include <vector>

#include "core/predicates.h"
#include "embedding/boundary_layout.h"
#include "mesh/triangle_mesh.h"

namespace metamorph {

struct MapRelaxationOptions {
  bool enabled = false;  ///< --relax-map
  int global_iterations = 3;  ///< global solves, each with the source metric re-located
  int sweeps = 10;       ///< Gauss-Seidel sweeps over the interior vertices
  int halvings = 5;      ///< backtracking steps of one vertex's line search
};

/// How stretched a mesh is when laid on the other surface (every vertex at its image, its own
/// connectivity).
struct MapStretch {
  int triangles = 0;
  int against = 0;  ///< image triangles facing against the surface they lie on
  /// Aspect ratios (longest edge² / 2·area) of the image triangles and of the mesh's own.
  std::vector<double> aspects, own_aspects;
};

/// The median of `values` (0 when empty).
double median_of(std::vector<double> values);

/// Moves the interior vertices of `target_domain` (not `fixed`, not on the boundary) to lower
/// the stretch of the map from the target patch onto the source patch. Returns the number of
/// vertex moves kept.
/// \pre both domains are fold-over free embeddings of their meshes onto the same convex domain
int relax_target_embedding(const TriangleMesh& source, const std::vector<Point2>& source_domain,
                           const TriangleMesh& target, const BoundaryLayout& target_layout,
                           const std::vector<int>& fixed, std::vector<Point2>& target_domain,
                           const MapRelaxationOptions& options);

/// Adds `mesh` (embedded at `mesh_domain`) laid on `other` (embedded at `other_domain`) to
/// `out` (a patch at a time).
/// \pre both embeddings are fold-over free onto the same convex domain
void add_map_stretch(const TriangleMesh& mesh, const std::vector<Point2>& mesh_domain,
                     const TriangleMesh& other, const std::vector<Point2>& other_domain,
                     MapStretch& out);

}  // namespace metamorph
