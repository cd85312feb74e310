#pragma once
// Popping, measured: how far the surface jumps at each connectivity operation beyond the smooth
// motion of its vertices. Positions are continuous in t, so any jump comes from the change of
// connectivity at the operation's stamp. The operations of one stamp that edit connected
// triangles (one group, as frames/overlay_glide.h groups them: a first pass's chain of swaps, a
// VRO and the swaps after it, a VSO and its refinement swaps) change the surface together — no
// frame shows the state between them — so each gets its group's jump: the largest distance
// between the surface before the stamp (the group's old triangles) and after it (its new
// ones), exact, at the vertices of their overlay where the piecewise-linear difference is
// largest (a vertex only one side has, against the other side's triangle holding it; every
// crossing of an old and a new edge). A lone VSO is measured at the inserted vertex, a lone
// VRO at the removed vertex and the crossings of its spokes with the hole's edges, a lone swap
// at the crossing of the two diagonals. The operations of a group an overlay glide smooths
// make no jump (at its stamp the overlay it replaces is the new surface exactly; the glide
// itself is continuous motion). The per-kind maxima below are those of the groups holding an
// operation of that kind.
// Jumps are relative to the larger bounding-box diagonal of source and target.

#include <array>
#include <vector>

#include "frames/frame_builder.h"
#include "frames/geomorph.h"
#include "transform/multi_patch_transformation.h"

namespace metamorph {

struct PoppingReport {
  bool geomorph = false;
  double diagonal = 0.0;     ///< the length jumps are divided by
  long long operations = 0;  ///< operations measured (stamped before t = 1)
  long long glided = 0;      ///< of them smoothed by an overlay glide (no jump)
  double max = 0.0;          ///< largest relative jump of any of them
  double max_vso = 0.0;
  double max_vro = 0.0;
  double max_swap = 0.0;
  /// Operations jumping more than 0.5 % of the diagonal (issue 18's limit), by OperationKind.
  std::array<long long, 5> above_half_percent{};
  double mean = 0.0;  ///< mean relative jump over all operations
  double p50 = 0.0;   ///< quantiles of the relative jumps over all operations
  double p90 = 0.0;
  double p99 = 0.0;
  /// Largest jump of the operations stamped exactly 1: they appear only in the last frame, which
  /// is the target itself, so no glide can smooth them; not in the figures above.
  double max_at_end = 0.0;
  /// Per output time (in the order given): the largest relative jump of the operations stamped
  /// after the previous time (in sorted order) and at or before this one.
  std::vector<double> per_frame;
};

/// \pre `glides` was computed from `morph` (compute_geomorphs); with `use_geomorph` false the
///      jumps of the plain trajectories are measured (the anchors only locate the operations).
PoppingReport measure_popping(const SurfaceMorph& morph, const SurfaceGeomorph& glides,
                              bool use_geomorph, const std::vector<double>& times, int threads = 0);

}  // namespace metamorph
