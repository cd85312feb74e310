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

/// Whether the seeds ask for a reflection: a reflection fitted the same way (seed_reflection.h)
/// sends a seed at least a quarter nearer its partner than the map the surfaces alone choose (the
/// best unseeded candidate, ranked as without seeds) does, which misses it (>= 0.1 of the
/// diameter). Not "no candidate keeps them": on two different shapes right seeds are missed by a
/// tenth of the diameter or more (cow -> horse, nose and tail: 0.16). Not the seeded candidates:
/// they bend to keep mirrored seeds too (cow -> horse, nose and the right front hoof onto the
/// left: kept, by a twisted map). Not the best of all unseeded candidates: some are themselves
/// turned (pig -> triceratops: one sends the left front hoof 0.03 from the right one). Seed by
/// seed: seeds on the mirror plane are kept alike by both and would dilute a mean.
bool asks_for_reflection(const std::vector<std::array<int, 2>>& seeds,
                         const std::vector<const Candidate*>& ranked, const MapContext& ctx,
                         const TriangleMesh& source, const TriangleMesh& target,
                         const SeedJudgement& judgement) {
  std::vector<Candidate> unseeded;
  for (const Candidate* c : ranked)
    if (!c->seeded) unseeded.push_back(*c), unseeded.back().seed_error = 0.0;
  const std::vector<const Candidate*> alone = rank(unseeded, ctx.affine_floor);
  if (alone.empty()) return false;
  const Candidate reversing = reflected_candidate(ctx, source, target);
  const double diameter = ctx.tgt.extremities.diameter;
  for (const auto& [s, t] : seeds) {
    const std::vector<double> d =
        geodesic_distances_to(ctx.tgt.graph, t, {alone[0]->map[s], reversing.map[s]});
    if (d[0] / diameter >= 0.1 && d[1] <= judgement.reflection_ratio * d[0]) return true;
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
