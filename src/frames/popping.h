#pragma once
// Popping, measured: how far the surface jumps at each connectivity operation beyond the smooth
// motion of its vertices. Positions are continuous in t, so any jump comes from the change of
// connectivity at the operation's stamp; it is measured exactly where the piecewise-linear
// difference between the surface before and after is largest:
//   - VSO: at the inserted vertex (the difference is linear on each new triangle and zero at
//     the host's corners);
//   - VRO: at the removed vertex and at every crossing of a new hole edge with an old spoke
//     (the vertices of the overlay of the old star and the new hole triangulation);
//   - ESO: at the crossing of the two diagonals;
//   - an operation an overlay glide smooths (frames/overlay_glide.h): no jump (at its stamp the
//     overlay it replaces is the new surface exactly; the glide itself is continuous motion).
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
