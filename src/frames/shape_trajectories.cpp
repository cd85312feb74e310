#include "frames/shape_trajectories.h"

namespace metamorph {
namespace {

/// Each patch's connectivity at t = 0 (its source faces) or at t = 1 (its log replayed).
std::vector<Triangulation> patch_connectivity(const SurfaceMorph& morph, bool at_end) {
  std::vector<Triangulation> out;
  out.reserve(morph.patches.size());
  for (const PatchMorph& patch : morph.patches) {
    std::vector<Point2> domain;
    domain.reserve(patch.problem.vertices.size());
    for (const MorphVertex& v : patch.problem.vertices) domain.push_back(v.domain);
    Triangulation& tri = out.emplace_back(std::move(domain), patch.problem.source_faces);
    if (!at_end) continue;
    const OperationLog& log = patch.transformation.log;
    for (std::size_t i = 0; i < log.size(); ++i) log.apply(i, tri);
  }
  return out;
}

}  // namespace

ShapeTrajectories::ShapeTrajectories(const SurfaceMorph& morph, ShapeTrajectoryOptions options) {
  const std::vector<Triangulation> start = patch_connectivity(morph, false);
  if (!options.orient_by_target_surface) {
    carrier_ = std::make_unique<ArapCarrier>(morph, start, nullptr);
    return;
  }
  const std::vector<Vec3> normals = target_surface_normals(morph, patch_connectivity(morph, true));
  carrier_ = std::make_unique<ArapCarrier>(morph, start, &normals);
}

}  // namespace metamorph
