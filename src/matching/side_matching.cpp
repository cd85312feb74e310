#include "matching/side_matching.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "core/predicates.h"
#include "mesh/mesh_topology.h"

namespace metamorph {
namespace {

/// Index of the interior entry (1 .. size-2) of the strictly increasing `params` nearest to x,
/// or -1.
int nearest(const std::vector<double>& params, double x) {
  const auto it = std::lower_bound(params.begin() + 1, params.end() - 1, x);
  int best = -1;
  double best_d = 0.0;
  for (auto c : {it - 1, it}) {
    const int i = static_cast<int>(c - params.begin());
    if (i < 1 || i > static_cast<int>(params.size()) - 2) continue;
    const double d = std::abs(params[i] - x);
    if (best < 0 || d < best_d) best = i, best_d = d;
  }
  return best;
}

struct SideCandidate {
  double distance;
  int source_i, target_j;
};

/// Mutual nearest pairs of interior path vertices by side parameter, closest first.
std::vector<SideCandidate> side_candidates(const SharedSide& side) {
  const auto& ss = *side.source_params;
  const auto& ts = *side.target_params;
  std::vector<SideCandidate> candidates;
  for (int i = 1; i + 1 < static_cast<int>(side.source_path->size()); ++i) {
    const int j = nearest(ts, ss[i]);
    if (j >= 0 && nearest(ss, ts[j]) == i) candidates.push_back({std::abs(ss[i] - ts[j]), i, j});
  }
  std::sort(candidates.begin(), candidates.end(),
            [](const SideCandidate& x, const SideCandidate& y) {
              return x.distance != y.distance ? x.distance < y.distance : x.source_i < y.source_i;
            });
  return candidates;
}

}  // namespace

void match_side_vertices(const std::vector<SidePatch>& patches,
                         const std::vector<SharedSide>& sides) {
  const int np = static_cast<int>(patches.size());
  // Per patch: mesh vertex -> local id of its boundary vertices, and the faces around each
  // local source vertex.
  std::vector<std::unordered_map<int, int>> source_local(np), target_local(np);
  std::vector<VertexFaces> around(np);
  for (int p = 0; p < np; ++p) {
    const SidePatch& patch = patches[p];
    for (int l = 0; l < static_cast<int>(patch.source_vertex->size()); ++l)
      if (patch.source_layout->is_boundary(l)) source_local[p][(*patch.source_vertex)[l]] = l;
    for (int l = 0; l < static_cast<int>(patch.target_vertex->size()); ++l)
      if (patch.target_layout->is_boundary(l)) target_local[p][(*patch.target_vertex)[l]] = l;
    around[p] = vertex_faces(*patch.source_mesh);
  }
  for (const SharedSide& side : sides) {
    const auto& sp = *side.source_path;
    const auto& tp = *side.target_path;
    for (const SideCandidate& c : side_candidates(side)) {
      bool valid = true;
      std::array<int, 2> ls{}, lt{};
      for (int k = 0; k < 2 && valid; ++k) {
        const int p = side.patches[k];
        const SidePatch& patch = patches[p];
        ls[k] = source_local[p].at(sp[c.source_i]);
        lt[k] = target_local[p].at(tp[c.target_j]);
        std::vector<Point2>& pos = patch.matching->snapped_source;
        const Point2 old = pos[ls[k]];
        pos[ls[k]] = (*patch.target_positions)[lt[k]];
        for (int f = around[p].offsets[ls[k]]; f < around[p].offsets[ls[k] + 1] && valid; ++f) {
          const Face& face = patch.source_mesh->faces[around[p].faces[f]];
          valid = orient2d(pos[face[0]], pos[face[1]], pos[face[2]]) > 0;
        }
        pos[ls[k]] = old;
      }
      if (!valid) continue;
      for (int k = 0; k < 2; ++k) {
        const SidePatch& patch = patches[side.patches[k]];
        VertexMatching& m = *patch.matching;
        m.snapped_source[ls[k]] = (*patch.target_positions)[lt[k]];
        m.source_to_target[ls[k]] = lt[k];
        m.target_to_source[lt[k]] = ls[k];
        ++m.matched;
      }
    }
  }
}

}  // namespace metamorph
