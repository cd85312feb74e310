#pragma once
// Interpolation(M(t)) and Output(M(t)) of the paper: the frame at time t replays every logged
// operation stamped <= t on the source triangulation, places each present vertex at
// (1 - t) * source + t * target (exactly the source at t = 0, exactly the target at t = 1; with
// geomorphs, inserted and removed vertices glide to and from the surface), and
// runs SecondPassEdgeSwap on its own copy. A frame therefore depends on t alone.

#include <memory>
#include <span>
#include <vector>

#include "frames/fold_relaxation.h"
#include "frames/geomorph.h"
#include "frames/second_pass_edge_swap.h"
#include "frames/shape_trajectories.h"
#include "mesh/triangle_mesh.h"
#include "transform/morph_problem.h"
#include "transform/multi_patch_transformation.h"
#include "transform/operation_log.h"
#include "transform/triangulation.h"

namespace metamorph {

struct Frame {
  double t = 0.0;
  TriangleMesh mesh;
  int second_pass_swaps = 0;
  int overlay_swaps = 0;  ///< swaps among the overlay faces (frames/overlay_swap.h)
  /// morph vertex id of each output vertex (frame vertex i is morph vertex ids[i]); -1 for the
  /// crossing vertices of overlay glides (frames/overlay_glide.h), which come last
  std::vector<int> morph_ids;
  /// Per crossing vertex (in their order): its position as an affine combination of morph
  /// vertices' positions at t (what `eval` measures its rest shape by)
  std::vector<std::vector<OverlayTerm>> crossing_terms;
};

struct FrameOptions {
  bool second_pass = true;
  /// What the second pass aims at (aspect_ratio: the paper's, for morph files of version 1 and 2).
  SecondPassCriterion second_pass_criterion = SecondPassCriterion::smallest_angle;
  /// Flat 3D swaps among the overlay glides' faces (frames/overlay_swap.h; the angle criterion,
  /// morph files of version 6 on).
  bool flat_overlay_swaps = true;
  /// Glides for inserted and removed vertices (frames/geomorph.h); null: plain trajectories.
  /// For a SurfaceFrameBuilder, one Geomorph per patch.
  const SurfaceGeomorph* geomorph = nullptr;
  /// Interpolation::arap: the carrier solve, made once per morph (a SurfaceFrameBuilder
  /// without one makes its own).
  const ShapeTrajectories* trajectories = nullptr;
  /// Interior frames of a SurfaceFrameBuilder: the triangles turned away from where their ends
  /// point them are relaxed (frames/fold_relaxation.h), after the second pass and the glides.
  bool relax_folds = false;
  FoldRelaxationOptions fold_relaxation;
};

class FrameBuilder {
 public:
  /// `geomorph` and `overlays` (may be null) override options.geomorph, which is per surface.
  FrameBuilder(const MorphProblem& problem, const OperationLog& log, FrameOptions options = {},
               const Geomorph* geomorph = nullptr, const OverlayGlides* overlays = nullptr);

  /// Connectivity after every operation stamped <= t (before the second pass), for inspection.
  const Triangulation& connectivity_at(double t);

  /// The frame at time t in [0, 1]. Cheapest when called with non-decreasing t. `shaped`: the
  /// arap positions at t by morph id (ShapeTrajectories::positions_at in local ids).
  /// \throw InternalError for an arap problem without `shaped` at 0 < t < 1
  Frame frame_at(double t, const Vec3* shaped = nullptr);

 private:
  /// The overlay glides shown at t (begin < t < end), in stamp order.
  void active_glides(double t, std::vector<const OverlayGlide*>& out) const;
  /// The active glides' moving points at t, from the positions before any of them is moved.
  std::vector<Vec3> glide_points(std::span<const OverlayGlide* const> glides, double t,
                                 const std::vector<Vec3>& positions) const;
  /// Output order: morph id order (the source order at t = 0); at t = 1 the target's own
  /// order, so the last frame is the target file vertex for vertex (crossings come after).
  std::vector<int> output_order(const Triangulation& frame, const std::vector<char>& shown,
                                double t) const;
  /// The glides' overlay faces (their crossings appended to out's vertices, glide by glide),
  /// swapped where flat at t (frames/overlay_swap.h), in output indices.
  void append_overlay_faces(std::span<const OverlayGlide* const> glides, double t,
                            const Triangulation& frame, const std::vector<Vec3>& positions,
                            const std::vector<Vec3>& point_at, const std::vector<int>& index_of,
                            Frame& out) const;

  const MorphProblem& problem_;
  const OperationLog& log_;
  FrameOptions options_;
  const OverlayGlides* overlays_;
  double longest_glide_ = 0.0;
  MotionAt motion_;  ///< reused frame to frame (its memo is as large as the problem)
  Triangulation initial_;
  Triangulation replay_;
  std::size_t applied_ = 0;
};

/// The frame of a whole patched surface: every patch's FrameBuilder at the same t, glued along
/// the shared sides by global vertex ids (the patches agree on their sides at every t, so the
/// union is a closed manifold for a closed surface). Output order as for one patch: global ids
/// (the source order at t = 0), the target's order at t = 1.
class SurfaceFrameBuilder {
 public:
  explicit SurfaceFrameBuilder(const SurfaceMorph& morph, FrameOptions options = {});

  Frame frame_at(double t);

 private:
  /// The patches' frames glued, before the fold relaxation.
  Frame glued_frame_at(double t);
  /// Patch p's frame (local ids `global` maps to morph ids) added to the glued frame: its
  /// vertices into positions_/present_, its faces into faces_ in global ids, its crossings after
  /// the morph vertices (global id nv + i).
  void glue_patch(const std::vector<int>& global, Frame& local, std::vector<Vec3>& crossings,
                  Frame& out);
  /// The glued frame's output: morph id order (the target's at t = 1), then the crossings.
  void assemble_glued(double t, const std::vector<Vec3>& crossings, Frame& out);

  const SurfaceMorph& morph_;
  bool relax_folds_ = false;
  FoldRelaxationOptions fold_relaxation_;
  bool single_disk_ = false;
  std::shared_ptr<const ShapeTrajectories> own_trajectories_;
  const ShapeTrajectories* trajectories_ = nullptr;  ///< for Interpolation::arap
  std::vector<FrameBuilder> patches_;
  // frame_at's working buffers (by global id), kept from frame to frame (one set per builder,
  // as large as one frame; the patch builders keep none, they would add up to a whole mesh each).
  std::vector<Vec3> local_shaped_;
  std::vector<Vec3> positions_;
  std::vector<char> present_;
  std::vector<Face> faces_;
  std::vector<int> global_of_frame_;
  std::vector<int> index_of_;
};

}  // namespace metamorph
