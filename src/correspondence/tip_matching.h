#pragma once
// Extremities matched with pairwise-geodesic consistency: a small assignment search over the
// tips (legs, head, tail, ears) in which each source tip takes one of the few target tips
// nearest to where the dense map sends it, or none, so that the geodesic distances between
// the chosen tips agree on both meshes (relative to each geodesic diameter). A dense map that
// is right on the body and off by a bit at a thin leg still picks the right hoof; two hooves
// swapped would break the distances to the other tips.

#include <vector>

namespace metamorph {

struct TipMatchingOptions {
  int candidates = 3;  ///< target tips tried per source tip (nearest to its dense image)
  /// Cost of leaving a source tip unmatched, in units of the diameter: a tip whose best
  /// target tip is farther from its dense image than this is better left out.
  double unmatched_cost = 0.15;
};

struct TipMatch {
  int source_tip, target_tip;  ///< indices into the two tip lists
  double cost;                 ///< its own share of the cost (diameter units)
};

/// \param map_distance  [source tip][target tip]: geodesic distance (target, / diameter) from
///        the dense image of the source tip to the target tip
/// \param source_between, target_between  tip-to-tip geodesic distances (/ diameter)
std::vector<TipMatch> match_tips(const std::vector<std::vector<double>>& map_distance,
                                 const std::vector<std::vector<double>>& source_between,
                                 const std::vector<std::vector<double>>& target_between,
                                 const TipMatchingOptions& options = {});

}  // namespace metamorph
