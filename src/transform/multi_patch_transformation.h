#pragma once
// Transformation of a surface made of several disk patches (paper section 3.4, Fig. 6): every
// patch pair is a disk problem of the core in its own triangle domain, with local vertex ids
// mapped to one global vertex list. A vertex on a side shared by two patches is present in both
// with the same side parameter and the same stamps, so a VSO on the side splits the side edge in
// both patches at once (Fig. 6a), a VRO of a side vertex closes both holes along the straight
// side (Fig. 6b), and side edges are never swapped: the patches always agree on their shared
// sides and the union of their triangulations is a closed 2-manifold without cracks. Corners
// are matched and never removed.
//
// Patches are independent once the stamps are fixed, so they are transformed in parallel; the
// vertex-count bound min(m, n) is kept globally by restamping removals before that (a removal
// that would go below waits for the next VSO anywhere on the surface).

#include <memory>
#include <optional>
#include <vector>

#include "mesh/triangle_mesh.h"
#include "transform/morph_problem.h"
#include "transform/progressive_transformation.h"

namespace metamorph {

struct PatchMorph {
  MorphProblem problem;         ///< local ids: the patch's source vertices first
  std::vector<int> global_ids;  ///< local id -> global vertex
  Transformation transformation;
};

struct SurfaceMorph {
  /// Global vertices: source vertices first (same ids), then the unmatched target vertices.
  /// (`domain` is meaningful only per patch, in PatchMorph::problem.)
  std::vector<MorphVertex> vertices;
  int source_vertex_count = 0;
  int target_vertex_count = 0;
  int matched_vertices = 0;
  std::vector<PatchMorph> patches;
  /// How the vertices move: decided once for the whole surface; every patch's problem shares
  /// this plan (MorphProblem::motion is the same pointer).
  std::shared_ptr<const MotionPlan> motion = linear_motion();
  /// The input meshes as read, which the frames at t = 0 and t = 1 are. With several patches
  /// the glued triangulation at t = 0 has the source's faces, but in patch order; and where the
  /// layout needed Steiner vertices (edge midpoints, appended after the input's vertices) they
  /// come in by 2:4 edge splits at t = 0+ and leave by the inverse collapse at t = 1, both on the
  /// surface, so the shape does not change.
  std::optional<TriangleMesh> source_mesh;
  std::optional<TriangleMesh> target_mesh;

  TransformationStats stats() const;
  std::size_t operation_count() const;
};

/// One patch whose local ids are the global ones (a disk pair): nothing to glue, and the core's
/// own vertex-count guard holds. (A genus-g pair is one patch too, but with two local copies of
/// every loop vertex.)
bool is_single_disk(const SurfaceMorph& morph);

/// Where the morph sends each source vertex: its trajectory's end point on the target surface
/// (a matched vertex: exactly its target vertex). One point per vertex of the source mesh as
/// read (`source_mesh`; without it, per source vertex of the morph, Steiner vertices included).
std::vector<Vec3> source_vertex_images(const SurfaceMorph& morph);

/// The larger of the two ends' bounding-box diagonals (the source's vertices at their source
/// positions, the target's at their target positions): the length popping and glides are
/// measured against.
double end_shapes_diagonal(const SurfaceMorph& morph);

/// Morph vertices per patch: the cost of per-patch work, for parallel_for_largest_first.
std::vector<double> patch_sizes(const SurfaceMorph& morph);

/// Restamps removals so that no time has fewer than `min_vertices` vertices (counting stamps:
/// every source vertex at t = 0, +1 per VSO, -1 per VRO).
void defer_removals_globally(std::vector<MorphVertex>& vertices, int min_vertices);

/// Builds every patch's operation log, `threads` patches at a time (0: one per core). The
/// result does not depend on the thread count.
/// \throw InternalError as build_transformation does.
void build_surface_transformation(SurfaceMorph& morph, const TransformOptions& options,
                                  int threads = 0);

}  // namespace metamorph
