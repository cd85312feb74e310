#pragma once
// Overlay glides: geomorphs for the connectivity edits that vertex glides cannot smooth (issue 18
// part 3). Every group of operations with one stamp s that edit connected triangles (a first
// pass's chain of swaps inserting a target edge, a VRO and the swaps after it, a VSO and its
// refinement swaps, a lone swap) replaces an "old" triangulation of a region of the domain by a
// "new" one with the same boundary. Over a window [begin, s] before the stamp a frame shows,
// instead of the old triangles, their common refinement with the new ones (the overlay: every
// old and new vertex, plus a vertex at every crossing of an old and a new edge; each overlay face
// lies in one old and one new triangle). Each overlay vertex blends, with a smoothstep weight,
// from its point on the old surface to its point on the new one, so at `begin` the overlay is
// the old surface exactly and just before s it is the new surface exactly: the edit no longer
// jumps. Frames in a window carry the extra vertices (crossings, and vertices a VSO of the group
// inserts at s); glides are kept only where they fit under the frame's vertex bound m + n - k
// (limit_overlay_glides). Windows never reach behind the creation of a triangle they replace, so
// the old triangles are alive and untouched by the log during the whole window.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "transform/morph_problem.h"
#include "transform/multi_patch_transformation.h"
#include "transform/operation_log.h"

namespace metamorph {

class Geomorph;

/// One term of an affine combination of morph vertex positions.
struct OverlayTerm {
  int vertex = -1;
  double weight = 0.0;
};

/// An overlay vertex that moves: one the group removes (on the old surface: itself; on the new
/// one: the barycentric point of the new triangle holding it), one it inserts (on the old
/// surface: the barycentric point of the old triangle holding it; on the new: itself), or a
/// crossing of old edge (a, b) and new edge (c, d) (vertex -1; the two interpolated points).
/// Position at blend weight l: (1 - l) * sum(old terms) + l * sum(new terms).
struct OverlayPoint {
  int vertex = -1;
  std::uint32_t first_term = 0;
  std::uint32_t old_terms = 0;  ///< terms [first_term, first_term + old_terms)
  std::uint32_t new_terms = 0;  ///< the next new_terms terms
};

/// One group's glide. Faces index morph vertices (>= 0) or crossings (~k: point k of the glide,
/// which has vertex -1).
struct OverlayGlide {
  double begin = 0.0;
  double end = 0.0;  ///< the group's stamp: the glide is shown for begin < t < end
  std::uint32_t first_old = 0, old_count = 0;      ///< triangle ids it replaces in the replay
  std::uint32_t first_point = 0, point_count = 0;  ///< its moving points
  std::uint32_t first_face = 0, face_count = 0;    ///< its overlay faces
};

/// The overlay glides of one patch, in stamp order (flat arrays, as the morph file stores them).
struct OverlayGlides {
  std::vector<OverlayGlide> glides;
  std::vector<int> old_triangles;
  std::vector<OverlayPoint> points;
  std::vector<OverlayTerm> terms;
  std::vector<Face> faces;
  /// Per glide (computation only, not stored): the largest jump it removes at its stamp (plain
  /// trajectories) and the extra frame vertices it needs.
  std::vector<double> jumps;
  std::vector<int> extra_vertices;
  /// Per glide (computation only): the vertex a glide of a group that changes a patch side
  /// inserts or removes on that side, else -1. Such a glide needs its twin in the other patch
  /// with the same window (limit_overlay_glides), or the two patches would not meet.
  std::vector<int> side_vertex;
  /// Computation only, parallel to `terms` until retain(): the crossings' terms at their exact
  /// domain crossing, where the surface's jump is measured (`terms` may spread them along their
  /// edges, GlideBuilder::crossing_params).
  std::vector<OverlayTerm> exact_terms;
  /// Per glide (computation only): for a group's glide, the number of *step glides* stored right
  /// after it (0: none), else -1 (a step). The steps are the same edit one swap at a time, each
  /// over its share of the window with one crossing: a frame in a step shows the log's
  /// triangulation between two swaps of the group, and one extra vertex. limit_overlay_glides
  /// keeps the group's glide or its steps (where the group's does not fit the vertex bound),
  /// then gives the steps their windows (step_windows).
  std::vector<int> steps;

  bool empty() const { return glides.empty(); }
  std::span<const int> old_of(const OverlayGlide& g) const {
    return {old_triangles.data() + g.first_old, g.old_count};
  }
  std::span<const OverlayPoint> points_of(const OverlayGlide& g) const {
    return {points.data() + g.first_point, g.point_count};
  }
  std::span<const Face> faces_of(const OverlayGlide& g) const {
    return {faces.data() + g.first_face, g.face_count};
  }
  std::span<const OverlayTerm> old_terms(const OverlayPoint& p) const {
    return {terms.data() + p.first_term, p.old_terms};
  }
  std::span<const OverlayTerm> new_terms(const OverlayPoint& p) const {
    return {terms.data() + p.first_term + p.old_terms, p.new_terms};
  }
  /// Keeps the glides with keep[i] (the arrays rebuilt, order kept).
  void retain(const std::vector<char>& keep);
  /// The glides order[0], order[1], ... (a subset, in that order; the arrays rebuilt).
  void reorder(const std::vector<std::size_t>& order);
};

/// Step k of `count` of a window [begin, end]: equal shares, the last one ending at `end`; each
/// step after the first begins at the largest double below the previous step's end, so that
/// every t in (begin, end) lies in exactly one step's open window begin < t < end (the frames
/// show glides with begin < t < end) and no frame shows the group's old triangles between two
/// steps.
/// \pre begin < end, 0 <= k < count, and end - begin at least count times a few ulps of end
std::array<double, 2> step_window(double begin, double end, int k, int count);

/// What the grouping found (for docs/frame-quality.md and the tests).
struct OverlayGlideStats {
  long long groups = 0;        ///< groups of operations with one stamp and connected triangles
  long long glides = 0;        ///< groups given a glide
  long long side_groups = 0;   ///< groups that change a patch side (a VSO/VRO on it): no glide
  long long failed = 0;        ///< overlay not a clean disk in floating point: no glide
  long long empty_window = 0;  ///< a replaced triangle was created at the same stamp: no glide
};

/// Skips, before their overlay is built, the groups whose glide limit_overlay_glides would drop
/// for its jump: groups inside the patch (not on a side: a side glide takes its twin's jump)
/// whose jump (measure_overlay_jumps, the same values) is below `least`. Most groups jump far
/// less than the threshold, and the overlay is the costly part. OverlayGlideStats::failed then
/// counts only the groups whose overlay was built.
struct OverlayJumpFilter {
  const Geomorph* anchors = nullptr;  ///< as for measure_overlay_jumps
  double least = 0.0;                 ///< absolute (overlay_jump_floor)
};

/// The overlay glides of one patch problem, windows `window` long (clamped as described above).
OverlayGlides compute_overlay_glides(const MorphProblem& problem, const OperationLog& log,
                                     double window, OverlayGlideStats* stats = nullptr,
                                     const OverlayJumpFilter* filter = nullptr);

/// Fills glides.jumps: the jump each group makes at its stamp without its glide, with the
/// vertex glides of `anchors` (a Geomorph computed without overlays).
void measure_overlay_jumps(const MorphProblem& problem, const Geomorph& anchors,
                           OverlayGlides& glides);

/// Keeps the glides that remove a jump of at least `min_jump` times the larger bounding-box
/// diagonal of source and target (smaller jumps are not worth the extra, often narrow, overlay
/// triangles), then, largest removed jump first, keeps each glide whose extra vertices fit
/// under m + n - k at every frame time 0 < t < 1 where it is shown (with the glides kept
/// before it): with its whole window, else with the longest window ending at its stamp that
/// fits and is at least `min_window` long (its begin moved later), else not at all. A group
/// with steps (OverlayGlides::steps) is first placed by its steps (one extra vertex), and
/// glided whole only where that fits too (no glide is dropped for another's extra vertices
/// while steps would fit both). The result is in stamp (end) order, with no step marks left.
/// Deterministic.
struct OverlayGlideLimits {
  long long dropped = 0;      ///< glides dropped for the vertex bound
  long long shortened = 0;    ///< glides kept with a shorter window for it
  long long stepped = 0;      ///< groups glided in steps for it (OverlayGlides::steps)
  long long step_glides = 0;  ///< the steps they are glided by (in the morph's glides)
};
OverlayGlideLimits limit_overlay_glides(const SurfaceMorph& morph,
                                        std::vector<OverlayGlides>& patches, double min_jump,
                                        double min_window);

/// The absolute jump limit_overlay_glides keeps glides from: min_jump times the larger
/// bounding-box diagonal of source and target.
double overlay_jump_floor(const SurfaceMorph& morph, double min_jump);

/// Smoothstep blend weight of a glide at t (0 at begin, 1 at end).
double overlay_weight(const OverlayGlide& glide, double t);

}  // namespace metamorph
