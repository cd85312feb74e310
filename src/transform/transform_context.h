#pragma once
// State shared by the primitive operations while the operation log is being built: the
// evolving triangulation, the problem, the clock, the log and the counters. Every edit goes
// through apply(), which logs it and (in checked builds) validates the touched region.

#include <algorithm>
#include <optional>
#include <span>
#include <vector>

#include "transform/morph_problem.h"
#include "transform/operation_log.h"
#include "transform/triangulation.h"

namespace metamorph {

enum class CheckLevel {
  none,   ///< production: no per-edit checks
  local,  ///< after every edit: orientation (exact), adjacency and incidences of the region
  full,   ///< after every edit: the whole triangulation (tests on small meshes)
};

struct TransformationStats {
  int vro = 0;              ///< vertex removals (scheduled and forced)
  int vso = 0;              ///< vertex splits
  int forced_vro = 0;       ///< removals brought forward (vertex on a target edge or VSO point)
  int eso_vro = 0;          ///< swaps after VRO
  int eso_refine = 0;       ///< local-refinement swaps after VSO and after edge insertion
  int eso_first_pass = 0;   ///< swaps inserting target edges
  int postponed_edges = 0;  ///< target-edge insertions postponed by a protected source edge
  int deferred_vro = 0;     ///< removals deferred to keep at least min(m, n) vertices
  int matched_edges = 0;    ///< target edges present in the source from the start
};

struct TransformContext {
  TransformContext(const MorphProblem& p, CheckLevel level);

  const MorphProblem& problem;
  Triangulation triangulation;
  OperationLog log;
  TransformationStats stats;
  CheckLevel check_level;
  double now = 0.0;
  int last_touched_vertex = 0;  ///< walk hint when nothing better is known

  // Vertex-count guard: a removal must not take the mesh below min(m, n) vertices.
  int min_present_vertices = 0;
  std::vector<double> vso_stamps;  ///< stamps of all VSOs, ascending
  std::size_t vsos_done = 0;
  /// `now` when a removal may happen now, otherwise the stamp of the next VSO (after which it
  /// may).
  double removal_allowed_at() const {
    if (triangulation.present_vertex_count() - 1 >= min_present_vertices) return now;
    return vsos_done < vso_stamps.size() ? std::max(now, vso_stamps[vsos_done]) : now;
  }

  /// Replaces triangles, logs the edit at `now`, and checks it. Returns the new triangle ids.
  std::span<const int> apply(OperationKind kind, int vertex, std::span<const int> old_tris,
                             std::span<const Face> new_tris);

  /// 3D aspect ratio of a triangle at the current time, 1 for equilateral (area / perimeter^2).
  double quality(int a, int b, int c) const;

  /// ESO through the log: swaps edge e (\pre triangulation.is_flip_ok(e)) and returns the new
  /// edge.
  std::array<int, 2> swap(Triangulation::EdgeRef e, OperationKind kind);

  /// The interpolation at `now`, cached by quality(), which is asked many times per event.
  mutable std::optional<MorphProblem::MotionFrame> motion_at_now;

  /// Swaps edge e if it is free at `now`, the swap is valid in 2D, and it raises the smaller 3D
  /// quality of the two triangles. Returns true when it swapped; the new triangles are in
  /// `new_ids`.
  bool try_improving_flip(Triangulation::EdgeRef e, OperationKind kind);

 private:
  /// The --check validation of the triangles the last edit added (scratch_ids_).
  void check_edit() const;

  std::vector<int> scratch_ids_;
  VertexShapes shapes_;  ///< the vertices' motion shapes, for the many positions at `now`
};

/// 3D aspect ratio area / perimeter^2, scaled so that an equilateral triangle scores 1.
double triangle_quality(const Vec3& a, const Vec3& b, const Vec3& c);

/// The improving-flip test shared by the transformation and SecondPassEdgeSwap, when the
/// smaller quality of the two current triangles is known (`before`): would swapping the
/// diagonal (p, q) of quadrilateral (x, p, y, q) raise min quality, given `quality`?
template <class Quality>
bool flip_improves(double before, int x, int p, int y, int q, const Quality& quality) {
  const double after = std::min(quality(x, p, y), quality(x, y, q));
  return after > before * (1.0 + 1e-9) + 1e-15;
}
/// The same, computing `before`.
template <class Quality>
bool flip_improves(int x, int p, int y, int q, const Quality& quality) {
  return flip_improves(std::min(quality(x, p, q), quality(q, p, y)), x, p, y, q, quality);
}

}  // namespace metamorph
