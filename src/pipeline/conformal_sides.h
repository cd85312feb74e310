#pragma once
// `--side-params conformal` for the patch pipeline: every side shared by two patches gets the
// average of its two patches' conformal side parameters (embedding/side_parameterization.h),
// on each mesh, blended with a tenth of the arc length (docs/trajectories.md).

#include <vector>

#include "pipeline/patch_pipeline.h"

namespace metamorph {

/// Replaces every layout edge's side parameters (`source_params`, `target_params`: per edge,
/// per path vertex, as path_params gives them) by conformal ones, from the conformal maps of the
/// patches `todo` (`threads` at a time). A side held by a patch not in `todo` takes that patch's
/// parameters exactly (it is not embedded again); a side whose patch has no solve, or whose
/// parameters do not fit the grid, keeps its arc length.
/// \pre every patch in `todo` was extracted with the current layout
void make_sides_conformal(const SurfacePair& pair, const std::vector<int>& todo, int threads,
                          std::vector<std::vector<double>>& source_params,
                          std::vector<std::vector<double>>& target_params);

}  // namespace metamorph
