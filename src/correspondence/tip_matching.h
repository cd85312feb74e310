#pragma once
// Extremities matched with pairwise-geodesic consistency: a small assignment search over the
// tips (legs, head, tail, ears) in which each source tip takes one of the few target tips that
// resemble it most, or none, so that the geodesic distances between the chosen tips agree on
// both meshes (relative to each geodesic diameter). Two hooves swapped, or head and tail,
// break the distances to the other tips; a left/right mirror does not (it is an intrinsic
// symmetry), which is why the search returns several assignments and the orientation of the
// maps they seed decides (correspondence.h).

#include <vector>

namespace metamorph {

struct TipMatchingOptions {
  int candidates = 4;  ///< target tips tried per source tip (lowest unary cost first)
  /// Cost of leaving a source tip unmatched, in units of the diameter: a tip is only matched
  /// when its unary cost plus its mean geodesic disagreement with the other matched tips is
  /// below this (the pairwise terms weigh 2 / (tips - 1) each).
  double unmatched_cost = 0.3;
  int assignments = 2;  ///< distinct assignments returned, best first (a map and its mirror)
};

struct TipAssignment {
  std::vector<int> target_of;   ///< per source tip: the target tip, or -1
  std::vector<double> cost_of;  ///< per matched source tip: its share of the cost
  double cost = 0.0;
};

/// \param unary  [source tip][target tip]: how unlike the two tips are (diameter units)
/// \param source_between, target_between  tip-to-tip geodesic distances (/ diameter)
/// \return up to options.assignments assignments, lowest cost first, any two differing in at
///         least two matched tips
std::vector<TipAssignment> match_tips(const std::vector<std::vector<double>>& unary,
                                      const std::vector<std::vector<double>>& source_between,
                                      const std::vector<std::vector<double>>& target_between,
                                      const TipMatchingOptions& options = {});

}  // namespace metamorph
