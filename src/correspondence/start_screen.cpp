#include "correspondence/start_screen.h"

#include <algorithm>
#include <limits>

#include "correspondence/map_distortion.h"
#include "correspondence/mesh_proxy.h"
#include "correspondence/zoomout.h"

namespace metamorph {

std::vector<int> zoomout_screened_starts(const MapContext& ctx,
                                         const std::vector<RigidStart>& starts, int reference,
                                         const StartScreenOptions& options) {
  const SpectralShape& src = ctx.src;
  const SpectralShape& tgt = ctx.tgt;
  ZoomOutOptions zoom = ctx.zoom;
  zoom.final_size = std::min(ctx.zoom.final_size, ctx.k + options.steps * zoom.step);
  zoom.source_samples = options.source_samples;
  zoom.target_samples = options.target_samples;
  const std::vector<int>& samples = src.extremities.samples;
  std::vector<int> target_rows(tgt.spectrum.vectors.rows());
  for (std::size_t v = 0; v < target_rows.size(); ++v) target_rows[v] = static_cast<int>(v);
  // The same samples for all 24 starts: their least-squares factorizations are made once.
  const ZoomOutPlan plan =
      zoomout_plan(src.spectrum.vectors, tgt.spectrum.vectors.rows(), ctx.k, zoom);
  std::vector<std::pair<double, int>> scored;
  double bound = std::numeric_limits<double>::infinity();  // the reference starts' best
  for (std::size_t f = 0; f < starts.size(); ++f) {
    // The first functional map from the start's nearest points on the whole proxies (both
    // moved into the start's frames).
    const ExtrinsicFit start = fit_applied_to(starts[f].frames, src.proxy.mesh, tgt.proxy.mesh);
    const Eigen::MatrixXd initial =
        functional_map_of(nearest_points(start.target, start.source), src.spectrum.vectors,
                          src.mass, tgt.spectrum.vectors, ctx.k);
    const Eigen::MatrixXd c = zoomout(initial, src.spectrum.vectors, tgt.spectrum.vectors, plan,
                                      ctx.source_extra, ctx.target_extra);
    // The images of the distortion's samples only: the rest of the map is not read.
    std::vector<int> map(src.spectrum.vectors.rows(), 0);
    const std::vector<int> images =
        pointwise_map(src.spectrum.vectors, samples, tgt.spectrum.vectors, target_rows, c,
                      ctx.source_extra, ctx.target_extra);
    for (std::size_t i = 0; i < samples.size(); ++i) map[samples[i]] = images[i];
    const double distortion = geodesic_distortion(src, tgt, map, bound);
    if (static_cast<int>(f) < reference)
      bound = std::min(bound, distortion);
    else if (distortion < bound)
      scored.push_back({distortion, static_cast<int>(f)});
  }
  std::stable_sort(scored.begin(), scored.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<int> out;
  for (const auto& [score, f] : scored)
    if (score < bound) out.push_back(f);
  return out;
}

}  // namespace metamorph
