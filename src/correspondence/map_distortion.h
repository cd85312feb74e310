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

/// Edge-graph distances from `from` to each of `to` (infinity where unreachable): Dijkstra
/// stopped once every vertex of `to` is settled, so a few nearby targets cost a fraction of a
/// whole field.
std::vector<double> geodesic_distances_to(const EdgeGraph& graph, int from,
                                          const std::vector<int>& to);

}  // namespace metamorph
