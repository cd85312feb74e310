#include "correspondence/seed_checks.h"

#include <algorithm>
#include <string>

#include "core/errors.h"
#include "correspondence/geodesic_extremities.h"
#include "correspondence/map_distortion.h"
#include "correspondence/seed_reflection.h"
#include "layout/feature_selection.h"

namespace metamorph {

// Distances alone cannot say more than "side by side here, far apart there" (the shared horse's
// tail touches its hock: 8 % apart, while the cow's tail and hoof are 73 % apart).
void check_seed_distances(const SpectralShape& src, const SpectralShape& tgt,
                          const std::vector<std::array<int, 2>>& seeds,
                          const CorrespondenceOptions& options) {
  const double near = 0.03, far = 1.0 / 3.0;
  for (std::size_t i = 0; i < seeds.size(); ++i) {
    const std::vector<double> ds = geodesic_distances(src.graph, seeds[i][0]);
    const std::vector<double> dt = geodesic_distances(tgt.graph, seeds[i][1]);
    for (std::size_t j = i + 1; j < seeds.size(); ++j) {
      const double a = ds[seeds[j][0]] / src.extremities.diameter;
      const double b = dt[seeds[j][1]] / tgt.extremities.diameter;
      auto adjacent = [](const SpectralShape& shape, int u, int v) {
        const EdgeGraph& g = shape.graph;
        return u == v || std::count(g.neighbours.begin() + g.offsets[u],
                                    g.neighbours.begin() + g.offsets[u + 1], v) > 0;
      };
      const bool source_near = a < near || adjacent(src, seeds[i][0], seeds[j][0]);
      const bool target_near = b < near || adjacent(tgt, seeds[i][1], seeds[j][1]);
      if ((source_near && b > far) || (target_near && a > far))
        throw InputError(options.seeds_file, describe_pair(int(i), options.seeds[i]) + " and " +
                                                 describe_pair(int(j), options.seeds[j]) +
                                                 " contradict each other: side by side on the " +
                                                 (source_near ? "source" : "target") +
                                                 ", far apart on the " +
                                                 (source_near ? "target" : "source"));
    }
  }
}

namespace {

std::string pair_names(const CorrespondenceOptions& options) {
  std::string names;
  for (std::size_t i = 0; i < options.seeds.size(); ++i)
    names += (i ? ", " : "") + describe_pair(int(i), options.seeds[i]);
  return names;
}

/// Whether the seeds are kept much better by a reflection than by the orientation-preserving
/// maps fitted without them. On two different shapes right seeds are missed by a tenth of the
/// diameter or more (cow -> horse, nose and tail: 0.16), so how far is no test; and the maps
/// seeded by them bend to keep mirrored seeds too (cow -> horse, nose and the right front hoof
/// onto the left: kept, by a twisted map). Seed by seed: seeds on the mirror plane are kept
/// alike by both and would dilute a mean (cow -> horse, nose and tail with one hoof swapped:
/// means 0.28 against 0.15, the hoof 0.50 against 0.03), so one seed that every unseeded
/// preserving map misses and the reflection keeps at least twice as well asks for it.
bool asks_for_reflection(const std::vector<std::array<int, 2>>& seeds,
                         const std::vector<const Candidate*>& ranked, const MapContext& ctx,
                         const TriangleMesh& source, const TriangleMesh& target,
                         const SeedJudgement& judgement) {
  const Candidate reversing = reflected_candidate(ctx, source, target);
  const double diameter = ctx.tgt.extremities.diameter;
  for (const auto& [s, t] : seeds) {
    std::vector<int> images = {reversing.map[s]};
    for (const Candidate* c : ranked)
      if (!c->seeded) images.push_back(c->map[s]);
    const std::vector<double> d = geodesic_distances_to(ctx.tgt.graph, t, images);
    const double kept = *std::min_element(d.begin() + 1, d.end()) / diameter;
    if (images.size() > 1 && kept >= 0.1 && d[0] / diameter <= judgement.reflection_ratio * kept)
      return true;
  }
  return false;
}

}  // namespace

SeedsVerdict judge_seeds(const std::vector<std::array<int, 2>>& seeds,
                         const std::vector<const Candidate*>& ranked, const MapContext& ctx,
                         const TriangleMesh& source, const TriangleMesh& target,
                         const CorrespondenceOptions& options, const SeedJudgement& judgement) {
  const std::string refused =
      " ask for a mirrored (orientation-reversing) map; check left and right";
  if (!seeds.empty() && ranked.empty())
    throw InputError(options.seeds_file, pair_names(options) + refused);
  // A single point cannot ask for a reflection (a mirror through a plane containing it leaves it
  // in place, so one point cannot tell a mirrored map from a right one).
  if (seeds.size() >= 2 && asks_for_reflection(seeds, ranked, ctx, source, target, judgement))
    throw InputError(options.seeds_file, pair_names(options) + refused);
  // Kept: the mean distance of the seeds' images from their partners under a tenth of the
  // target's diameter (rank() puts such candidates first).
  if (seeds.empty() || ranked[0]->seed_error < 0.1) return SeedsVerdict::kept;
  return SeedsVerdict::seeds_moved;
}

std::string moved_seeds_reason(const CorrespondenceOptions& options) {
  return "no candidate map keeps " + pair_names(options) + "; pulled in";
}

}  // namespace metamorph
