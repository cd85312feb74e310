#pragma once
// Geodesic distances on a mesh's edge graph and the extremities they reveal: the tips of legs,
// ears, tails, noses are the local maxima of the average geodesic distance (Hilaga et al.
// 2001; Zhang, Mischaikow & Turk 2005), a quantity invariant to pose and scale (divided by the
// geodesic diameter), the same on two quadrupeds in any position.

#include <limits>
#include <vector>

#include "mesh/triangle_mesh.h"

namespace metamorph {

/// Adjacency with edge lengths, for Dijkstra.
struct EdgeGraph {
  std::vector<int> offsets;  ///< per vertex, into neighbours / lengths
  std::vector<int> neighbours;
  std::vector<double> lengths;
};
EdgeGraph edge_graph(const TriangleMesh& mesh);

/// Shortest edge-path distance from `from` to every vertex (infinity where unreachable or
/// beyond `radius`).
std::vector<double> geodesic_distances(const EdgeGraph& graph, int from,
                                       double radius = std::numeric_limits<double>::infinity());

struct ExtremityOptions {
  int samples = 16;         ///< farthest-point samples the average distance is taken over
  double tip_radius = 0.1;  ///< a tip is the largest within this geodesic radius (of diameter)
  int max_tips = 10;        ///< most prominent first (four legs, head, tail, ears, horns)
};

struct Extremities {
  std::vector<int> tips;                      ///< vertices, most prominent (largest AGD) first
  std::vector<double> average;                ///< per vertex: average geodesic distance / diameter
  double diameter = 0.0;                      ///< largest geodesic distance found (edge graph)
  std::vector<std::vector<double>> from_tip;  ///< per tip: distances to every vertex / diameter
  std::vector<int> samples;                   ///< the farthest-point samples
  std::vector<std::vector<double>> from_sample;  ///< per sample: distances / diameter
};

/// \pre mesh connected
Extremities geodesic_extremities(const TriangleMesh& mesh, const EdgeGraph& graph,
                                 const ExtremityOptions& options = {});

}  // namespace metamorph
