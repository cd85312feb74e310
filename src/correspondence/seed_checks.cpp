#include "correspondence/seed_checks.h"

#include <algorithm>
#include <string>

#include "core/errors.h"
#include "correspondence/geodesic_extremities.h"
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

SeedsVerdict judge_seeds(const std::vector<std::array<int, 2>>& seeds,
                         const std::vector<const Candidate*>& ranked,
                         const CorrespondenceOptions& options) {
  // Kept: the mean distance of the seeds' images from their partners under a tenth of the
  // target's diameter (rank() puts such candidates first).
  if (seeds.empty() || (!ranked.empty() && ranked[0]->seed_error < 0.1)) return SeedsVerdict::kept;
  // A single point cannot ask for a reflection (a mirror through a plane containing it leaves it
  // in place, so one point cannot tell a mirrored map from a right one): one seed no candidate
  // keeps is no reason to refuse. The refinement pulls it onto its partner
  // (nonrigid_refinement's landmarks) and the map is flagged unsure. With more seeds a
  // reflection can be what keeps them.
  if (seeds.size() == 1 && !ranked.empty()) return SeedsVerdict::lone_seed_moved;
  std::string names;
  for (std::size_t i = 0; i < options.seeds.size(); ++i)
    names += (i ? ", " : "") + describe_pair(int(i), options.seeds[i]);
  throw InputError(options.seeds_file,
                   names + " ask for a mirrored (orientation-reversing) map or for one the " +
                       "shapes do not support; check left and right");
}

}  // namespace metamorph
