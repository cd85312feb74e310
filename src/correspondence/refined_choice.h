#pragma once
// The choice among near-tied candidate maps by what a non-rigid refinement of each leaves
// (refinement_score.h): the ranking (candidate_maps.h) cannot tell a map from its turned twin
// when their distortions are within its noise; the refinement of each can.

#include <vector>

#include "correspondence/candidate_maps.h"
#include "correspondence/refinement_score.h"

namespace metamorph {

/// The point map on every source proxy vertex that the refinement of `c` starts from: the
/// candidate's map itself when pointwise, else its functional map read on every target vertex.
std::vector<int> candidate_point_map(const MapContext& ctx, const Candidate& c);

/// One refined contender.
struct RefinedContender {
  const Candidate* candidate = nullptr;
  std::vector<int> start_map;  ///< candidate_point_map: what the refinement started from
  RefinedMap refined;
  RefinementScore score;
};

/// The contenders, best refinement first (better_refinement), except that the ranking's best
/// stays first unless the best refinement is clearly better than its own (clearly_better): the
/// ranking's best and the valid candidates whose distortion is within the ranking's noise band of
/// the lowest (alike) and that are different maps, at most options.contenders, each refined from
/// its point map with `landmarks` pulling. One contender, not refined here, when nothing is alike
/// (the ranking is clear). \pre ranked is not empty (rank's valid candidates, best first)
std::vector<RefinedContender> refined_contenders(const MapContext& ctx,
                                                 const std::vector<const Candidate*>& ranked,
                                                 const std::vector<Landmark>& landmarks,
                                                 const NonrigidOptions& nonrigid,
                                                 const RefinedChoiceOptions& options = {});

/// Per candidate (in order) its refinement when there is one: a refined contender's, else, with
/// `every` (benchmarks), its own when it is valid (one refinement each); else an empty map.
std::vector<RefinedContender> candidate_refinements(const MapContext& ctx,
                                                    const std::vector<Candidate>& candidates,
                                                    const std::vector<RefinedContender>& contenders,
                                                    const NonrigidOptions& nonrigid, bool every);

}  // namespace metamorph
