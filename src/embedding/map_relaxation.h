#pragma once
// The composite map between the two surfaces (one patch's embedding, then the other's
// inverted) made less stretched inside a patch: one mesh's interior vertices are moved in the
// common domain so that each of its triangles, laid on the other surface through that
// surface's embedding, keeps its shape (after Kraevoy & Sheffer 2004 and Schreiner et al.
// 2004, who relax one mesh in the common domain against a stretch energy). The patch boundary
// (exact sides shared with the neighbouring patches) and the given vertices (aligned features)
// never move, and a move is kept only when every triangle around the vertex stays strictly
// counter-clockwise (exact orientation test), so the result is fold-over free like the start.
//
// Energy per triangle of the moving mesh: area × |A|² / det A (the conformal, or MIPS,
// distortion) of the linear map A from the triangle (in its own plane) to the triangle of its
// three image points, flattened in the plane of the other surface's normal there (so a triangle
// facing against that surface has det A < 0 and meets a steep wall). Minimized vertex by vertex
// (Gauss-Seidel, a backtracking line search down the central-difference gradient).
// docs/trajectories.md has what it does to the map and the frames (an experiment, off by default).

#include <vector>

#include "core/predicates.h"
#include "embedding/boundary_layout.h"
#include "mesh/triangle_mesh.h"

namespace metamorph {

/// Which embedding of each patch moves. The source one measured best on the shared pairs
/// (docs/trajectories.md): the frames' folds come mostly from the source mesh laid on the target.
enum class RelaxedSide { source, target, both };

struct MapRelaxationOptions {
  bool enabled = false;  ///< --relax-map
  RelaxedSide side = RelaxedSide::source;
  int sweeps = 10;   ///< Gauss-Seidel sweeps over the interior vertices
  int halvings = 5;  ///< backtracking steps of one vertex's line search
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

/// Moves the interior vertices of `moving_domain` (not `fixed`, not on `layout`'s boundary) to
/// lower the conformal distortion of the map from the `moving` patch onto the `other` patch
/// (embedded at `other_domain`). Returns the number of vertex moves kept.
/// \pre both domains are fold-over free embeddings of their meshes onto the same convex domain
int relax_embedding(const TriangleMesh& other, const std::vector<Point2>& other_domain,
                    const TriangleMesh& moving, const BoundaryLayout& layout,
                    const std::vector<int>& fixed, std::vector<Point2>& moving_domain,
                    const MapRelaxationOptions& options);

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
