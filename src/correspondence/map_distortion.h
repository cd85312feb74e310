#pragma once
// The geodesic distortion by which the correspondence stage judges a map (candidate_maps.h):
// how much the map changes the geodesic distances between the source's farthest-point samples.

#include <limits>
#include <vector>

#include "correspondence/spectral_shape.h"

namespace metamorph {

/// Mean |d_s(a, b) - d_t(T a, T b)| over the pairs of the source's farthest-point samples
/// (`src.extremities.samples`), each distance over its mesh's geodesic diameter. With
/// `stop_above`, the search stops once the mean is sure to exceed it (every term is >= 0) and
/// returns that lower bound, a value above `stop_above`: a screen that only asks "below this?"
/// need not finish the losers.
/// \pre map has one target proxy vertex per source proxy vertex
double geodesic_distortion(const SpectralShape& src, const SpectralShape& tgt,
                           const std::vector<int>& map,
                           double stop_above = std::numeric_limits<double>::infinity());

/// The fraction of the source's geodesic extremities (tips: feet, head, tail, ears) that the
/// map sends within `radius` (a fraction of the target's geodesic diameter) of a target tip.
/// Between two shapes of one kind the extremities are parts that correspond (legs to legs), so
/// a map that sends most tips onto the body or a flank matches no parts, however well it keeps
/// the distances (bunny -> horse: the ears onto the horse's back).
/// \pre map has one target proxy vertex per source proxy vertex
double tips_kept(const SpectralShape& src, const SpectralShape& tgt, const std::vector<int>& map,
                 double radius);

/// Edge-graph distances from `from` to each of `to` (infinity where unreachable): Dijkstra
/// stopped once every vertex of `to` is settled, so a few nearby targets cost a fraction of a
/// whole field.
std::vector<double> geodesic_distances_to(const EdgeGraph& graph, int from,
                                          const std::vector<int>& to);

}  // namespace metamorph
