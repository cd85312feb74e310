#include "correspondence/seed_reflection.h"

#include <utility>
#include <vector>

#include "layout/feature_selection.h"

namespace metamorph {

Candidate reflected_candidate(const MapContext& ctx, const TriangleMesh& source,
                              const TriangleMesh& target) {
  // Any plane would do: a reflection through one plane is one through any other followed by a
  // rotation, which the 24 axis-to-axis starts then find.
  Eigen::Affine3d mirror = Eigen::Affine3d::Identity();
  mirror(0, 0) = -1.0;
  TriangleMesh mirrored = source;
  for (Vec3& p : mirrored.positions) p = mirror * p;
  const std::vector<RigidStart> starts = rigid_starts(mirrored, target);
  ExtrinsicFit fit = refined_fit(mirrored, target, starts.front());
  fit.source_frame = fit.source_frame * mirror;  // applies to the unmirrored source
  std::vector<Candidate> one = {extrinsic_candidate(
      ctx, fit_applied_to(fit, ctx.src.proxy.mesh, ctx.tgt.proxy.mesh), "reflected fit + ZoomOut")};
  finish_candidates(ctx, one);  // staged: alone, it is its own lowest and goes to the final size
  return std::move(one.front());
}

}  // namespace metamorph
