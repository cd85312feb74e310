#pragma once
// Shape-aware trajectories (Interpolation::arap): as-rigid-as-possible interpolation on one
// fixed-connectivity carrier, the refined source mesh with every vertex's image on the target
// (frames/arap_carrier.h says how it is solved). Since morph file version 5 a carrier triangle
// laid on the target as a chord against the target surface is oriented by the surface
// (`orient_by_target_surface`); files before 5 were made without, and read with their frames.
//
// Exact ends: the carrier is exact at its ends up to rounding; the frame builder returns the
// inputs themselves at t = 0 and 1. The positions depend on t alone (fixed summation order, no
// threads inside), so frames are independent of the thread count.

#include <memory>
#include <vector>

#include "frames/arap_carrier.h"
#include "mesh/triangle_mesh.h"
#include "transform/multi_patch_transformation.h"

namespace metamorph {

struct ShapeTrajectoryOptions {
  /// false: every carrier triangle oriented by its own normal at the target (files before 5)
  bool orient_by_target_surface = true;
};

class ShapeTrajectories {
 public:
  /// \pre build_surface_transformation ran on `morph`
  /// \throw InternalError if the carrier's Laplacian cannot be factorized
  explicit ShapeTrajectories(const SurfaceMorph& morph, ShapeTrajectoryOptions options = {});

  /// Every global morph vertex at time t (0 < t < 1; at the ends the inputs are the frames).
  std::vector<Vec3> positions_at(double t) const { return carrier_->positions_at(t); }

  const ArapCarrier& carrier() const { return *carrier_; }

 private:
  std::unique_ptr<ArapCarrier> carrier_;
};

}  // namespace metamorph
