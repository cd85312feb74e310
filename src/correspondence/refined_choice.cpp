#include "correspondence/refined_choice.h"

#include <algorithm>

#include "correspondence/zoomout.h"

namespace metamorph {

std::vector<int> candidate_point_map(const MapContext& ctx, const Candidate& c) {
  if (c.pointwise) return c.map;
  const bool own_extra = c.source_extra.size() > 0;
  return pointwise_map(ctx.src.spectrum.vectors, ctx.tgt.spectrum.vectors, c.fmap,
                       own_extra ? c.source_extra : ctx.source_extra,
                       own_extra ? c.target_extra : ctx.target_extra);
}

std::vector<RefinedContender> refined_contenders(const MapContext& ctx,
                                                 const std::vector<const Candidate*>& ranked,
                                                 const std::vector<Landmark>& landmarks,
                                                 const NonrigidOptions& nonrigid,
                                                 const RefinedChoiceOptions& options) {
  double lowest = ranked[0]->distortion;
  for (const Candidate* c : ranked) lowest = std::min(lowest, c->distortion);
  const double alike = lowest + distortion_noise(lowest);
  std::vector<const Candidate*> chosen = {ranked[0]};
  for (const Candidate* c : ranked) {
    if (static_cast<int>(chosen.size()) >= options.contenders) break;
    if (c == ranked[0] || c->distortion > alike) continue;
    const bool different = std::all_of(chosen.begin(), chosen.end(), [&](const Candidate* d) {
      return map_difference(ctx.tgt, c->map, d->map, ctx.src.extremities.samples) >
             options.different;
    });
    if (different) chosen.push_back(c);
  }
  std::vector<RefinedContender> out;
  for (const Candidate* c : chosen) {
    RefinedContender r;
    r.candidate = c;
    r.start_map = candidate_point_map(ctx, *c);
    if (chosen.size() > 1) {
      r.refined = refine_nonrigid(ctx.src, ctx.tgt, r.start_map, landmarks, nonrigid);
      r.score = refinement_score(ctx.src, ctx.tgt, r.refined);
    }
    out.push_back(std::move(r));
  }
  if (out.size() < 2) return out;
  const RefinementScore first = out[0].score;
  // The ranking's own order breaks an exact tie (stable).
  std::stable_sort(out.begin(), out.end(),
                   [&](const RefinedContender& a, const RefinedContender& b) {
                     return better_refinement(a.score, b.score, options);
                   });
  // A refinement that is better only by the score's own spread does not overrule the ranking.
  if (out[0].candidate != ranked[0] && !clearly_better(out[0].score, first, options)) {
    const auto own = std::find_if(out.begin(), out.end(), [&](const RefinedContender& r) {
      return r.candidate == ranked[0];
    });
    std::rotate(out.begin(), own, own + 1);
  }
  return out;
}

std::vector<RefinedContender> candidate_refinements(const MapContext& ctx,
                                                    const std::vector<Candidate>& candidates,
                                                    const std::vector<RefinedContender>& contenders,
                                                    const NonrigidOptions& nonrigid, bool every) {
  std::vector<RefinedContender> out(candidates.size());
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    const Candidate& c = candidates[i];
    out[i].candidate = &c;
    for (const RefinedContender& r : contenders)
      if (r.candidate == &c && !r.refined.map.empty()) out[i] = r;
    if (out[i].refined.map.empty() && every && c.flipped < 0.5) {
      out[i].refined = refine_nonrigid(ctx.src, ctx.tgt, candidate_point_map(ctx, c), {}, nonrigid);
      out[i].score = refinement_score(ctx.src, ctx.tgt, out[i].refined);
    }
  }
  return out;
}

}  // namespace metamorph
