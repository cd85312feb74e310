#pragma once
// Geomorphs for the progressive transformation (beyond the paper, which names popping as an
// open problem; in the spirit of Hoppe's progressive-mesh geomorphs).
//
// A VSO inserts a vertex at its own trajectory point, off the surface the triangle it splits
// spans at that moment: the surface jumps. A VRO deletes a vertex that sits off the surface its
// hole triangulation spans: the surface jumps again. With geomorphs a vertex inserted at time s
// starts *on* the surface it splits (the barycentric point of its host triangle, with the hosts'
// own current positions) and glides onto its own trajectory over [s, s + window]; a vertex
// removed at time r glides over [r - window, r] onto the surface its removal leaves. The blend
// weight is a smoothstep, so the motion stays C1; windows are clamped into [0, 1], so the frames
// at t = 0 and t = 1 are untouched, and every position is a function of t alone.
//
// Edge swaps still change the surface (a non-planar quadrilateral has two different
// diagonals); measure_popping() reports them separately.

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "frames/overlay_glide.h"
#include "mesh/triangle_mesh.h"
#include "transform/morph_problem.h"
#include "transform/multi_patch_transformation.h"
#include "transform/operation_log.h"

namespace metamorph {

class Triangulation;

struct GeomorphOptions {
  /// Length of each glide, in morph time (0 disables geomorphs).
  double window = 0.1;
  /// Overlay glides for the edits vertex glides cannot smooth (frames/overlay_glide.h: swaps,
  /// and VROs with the swaps after them); false for morph files before version 4.
  bool overlays = true;
  /// Overlay glides only for edits that jump by at least this much (relative to the larger
  /// bounding-box diagonal; frames/overlay_glide.h).
  double overlay_min_jump = 0.0025;
  /// Shortest window an overlay glide may be shortened to where its whole window would break
  /// the vertex bound (limit_overlay_glides); shorter, it is dropped (and pops).
  double overlay_min_window = 0.01;
};

/// One term of an affine combination of morph vertex positions.
struct AnchorTerm {
  int vertex = -1;
  double weight = 0.0;
};

/// Where a glide goes, as an affine combination of the positions of present vertices
/// (Geomorph::terms): for a VSO the barycentric point of the host triangle; for a VRO the point
/// that best fits (least squares) the surface its hole triangulation spans, at the vertex and
/// at every crossing of a new hole edge with an old spoke, so the old and new surfaces differ
/// least when it is removed.
struct SurfaceAnchor {
  std::uint32_t first_term = 0;
  std::uint32_t term_count = 0;
  double begin = 0.0;  ///< the glide's time window
  double end = 0.0;
};

/// Barycentric weights of p in the triangle (a, b, c), clamped to be non-negative (p lies in the
/// closed triangle up to rounding) and summing to 1.
std::array<double, 3> barycentric_weights(const Point2& a, const Point2& b, const Point2& c,
                                          const Point2& p);

/// The first of `faces` whose closed triangle (counter-clockwise in `domain`) holds p.
std::optional<Face> face_holding(const std::vector<Point2>& domain, std::span<const Face> faces,
                                 const Point2& p);

/// Parameters (u along p->q, w along x->y, both clamped to [0, 1]) of the crossing point of two
/// segments that cross properly.
std::array<double, 2> segment_crossing(const Point2& p, const Point2& q, const Point2& x,
                                       const Point2& y);

/// Where an old spoke (v, r) of a removed vertex v crosses an edge (a, b) of its hole
/// triangulation, at u along v -> r and w along a -> b: the vertices of the overlay of the old
/// star and the new hole besides v itself (where the two surfaces can differ most).
struct SpokeCrossing {
  int r, a, b;
  double u, w;
};

/// Every proper crossing of a spoke of v (the vertices of `star` other than v) with an edge of
/// `hole`, each hole edge once.
void spoke_crossings(const std::vector<Point2>& domain, int v, std::span<const Face> star,
                     std::span<const Face> hole, std::vector<SpokeCrossing>& out);

/// Watches the replay of Geomorph's constructor: the morph file's reader checks every edit in it
/// (frames/morph_replay_check.h), so reading a file replays each log once instead of once to
/// check it and once more for its glides. Each hook may throw to stop the replay.
class ReplayWatcher {
 public:
  virtual ~ReplayWatcher() = default;
  /// The start connectivity, just built.
  virtual void started(const Triangulation& replay) = 0;
  /// Before edit i is applied (before the constructor reads the triangles it removes).
  virtual void before_edit(std::size_t i, const Triangulation& replay) = 0;
  /// After edit i, with the ids of the triangles it added.
  virtual void after_edit(std::size_t i, const Triangulation& replay,
                          std::span<const int> added) = 0;
  /// After the last edit.
  virtual void finished(const Triangulation& replay) = 0;
};

/// The glides of one patch problem.
class Geomorph {
 public:
  Geomorph() = default;
  /// Replays the log once to find, for every VSO, the host triangle the vertex splits and, for
  /// every VRO, the triangle of its hole triangulation that covers it. A vertex whose removal an
  /// overlay glide smooths (`overlay_removed[v]`, may be empty) does not glide itself: its
  /// anchor is the barycentric point of the hole triangle holding it, with an empty window.
  /// `watcher` (may be null) sees the replay (ReplayWatcher); the glides do not depend on it.
  Geomorph(const MorphProblem& problem, const OperationLog& log, GeomorphOptions options = {},
           const std::vector<char>& overlay_removed = {}, ReplayWatcher* watcher = nullptr);

  /// The glides the constructor gives with `overlay_removed` when this one was built without:
  /// the same, but for those vertices' removal anchors (found from the log, without a replay).
  Geomorph with_overlay_removed(const MorphProblem& problem, const OperationLog& log,
                                const std::vector<char>& overlay_removed) const;

  bool empty() const { return anchors_.empty(); }
  const SurfaceAnchor* insertion_anchor(int v) const {
    return v < static_cast<int>(insertion_.size()) && insertion_[v] >= 0 ? &anchors_[insertion_[v]]
                                                                         : nullptr;
  }
  const SurfaceAnchor* removal_anchor(int v) const {
    return v < static_cast<int>(removal_.size()) && removal_[v] >= 0 ? &anchors_[removal_[v]]
                                                                     : nullptr;
  }
  std::span<const AnchorTerm> terms(const SurfaceAnchor& anchor) const {
    return {terms_.data() + anchor.first_term, anchor.term_count};
  }
  /// Whether no glide of v's own is under way at t (finite): at or after its insertion glide's
  /// end, and before its removal glide starts (at or before its begin; before its end when the
  /// window is empty). The same as reading both anchors, from one array read per vertex.
  bool on_plain_trajectory(int v, double t) const {
    if (v >= static_cast<int>(plain_.size())) return true;
    const std::array<double, 2>& w = plain_[v];
    return t >= w[0] && t < w[1];
  }

 private:
  /// Fills plain_ from the anchors (after they change).
  void index_plain_windows();

  std::vector<int> insertion_;  ///< per morph vertex: index into anchors_, or -1
  std::vector<int> removal_;
  std::vector<SurfaceAnchor> anchors_;
  std::vector<AnchorTerm> terms_;
  /// Per morph vertex, [from, until) in which on_plain_trajectory holds: frames and the popping
  /// measure ask it for every vertex they place, and the two anchor reads it replaces were
  /// cache misses (~9 % of the 500k geomorph stage, 15 % of its popping measure).
  std::vector<std::array<double, 2>> plain_;
};

/// The glides of every patch of a surface morph (patch i: patches[i], overlays[i]; overlays is
/// empty without overlay glides).
struct SurfaceGeomorph {
  GeomorphOptions options;
  std::vector<Geomorph> patches;
  std::vector<OverlayGlides> overlays;
  OverlayGlideStats overlay_stats;   ///< summed over the patches (computation only)
  long long overlays_dropped = 0;    ///< glides dropped for the vertex bound
  long long overlays_shortened = 0;  ///< glides kept with a shorter window for it
  long long overlays_stepped = 0;    ///< groups glided one swap at a time for it
};

/// Geomorph per patch, `threads` patches at a time (0: one per core); independent of it. With
/// options.overlays the overlay glides are computed and limited to the vertex bound first.
/// \pre build_surface_transformation ran
SurfaceGeomorph compute_geomorphs(const SurfaceMorph& morph, GeomorphOptions options = {},
                                  int threads = 0);

/// The same with overlay glides given (read from a morph file; one per patch, or empty).
/// \throw InputError-free: the caller has validated `overlays` against the logs
SurfaceGeomorph compute_geomorphs(const SurfaceMorph& morph, GeomorphOptions options,
                                  std::vector<OverlayGlides> overlays, int threads = 0);

/// The same from the patches' glides without overlays (`plain[i]`: Geomorph(patch i's problem,
/// log, options), e.g. built while a morph file's logs were checked), without replaying the logs
/// again: Geomorph::with_overlay_removed, as the first overload derives its final glides.
/// \pre plain.size() == morph.patches.size()
SurfaceGeomorph compute_geomorphs(const SurfaceMorph& morph, GeomorphOptions options,
                                  std::vector<OverlayGlides> overlays,
                                  const std::vector<Geomorph>& plain, int threads = 0);

/// Positions of morph vertices at one time t, with the glides (`geomorph` may be null: plain
/// trajectories). Glides can depend on each other in a cycle (an inserted vertex whose host is
/// removed within the window onto a hole that holds it); such cycles are solved by a few passes
/// from the previous pass's values, so evaluation always terminates and is deterministic.
class MotionAt {
 public:
  MotionAt(const MorphProblem& problem, const Geomorph* geomorph, double t);

  /// The same at another time, reusing the memo (cheap: for many queries at many times).
  /// `shaped`: the arap positions at t by morph id (MorphProblem::MotionFrame::shaped).
  void reset(double t, const Vec3* shaped = nullptr);

  Vec3 position(int v);
  /// The position an instant before t for a vertex removed at t (its glide completed).
  Vec3 position_before_removal(int v);
  /// The point of an anchor of `anchors` (which need not be the geomorph used for motion).
  Vec3 anchor_point(const Geomorph& anchors, const SurfaceAnchor& anchor);

 private:
  Vec3 evaluate(int v, bool removal_complete);
  Vec3 resolve(int v);
  /// Whether v sits on its plain trajectory at t_ (no glide of its own is under way).
  bool on_plain_trajectory(int v) const;

  const MorphProblem& problem_;
  const Geomorph* geomorph_;
  double t_;
  MorphProblem::MotionFrame motion_;
  VertexShapes shapes_;  ///< the vertices' shapes, kept for every t (the same positions)
  struct Memo {
    std::uint32_t epoch = 0;  ///< valid for the current time when equal to epoch_
    char state = 0;           ///< 0 not computed, 1 in progress, 2 done
    bool has_value = false;   ///< value holds a result or a previous pass's guess
    Vec3 value = Vec3::Zero();
  };
  Memo& memo(int v);

  std::uint32_t epoch_ = 1;
  int depth_ = 0;
  bool cycle_ = false;
  std::vector<int> touched_;  ///< vertices resolved in the current top-level pass
  std::vector<Memo> memo_;
};

}  // namespace metamorph
