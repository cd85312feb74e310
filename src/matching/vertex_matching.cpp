#include "matching/vertex_matching.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>

#include "core/errors.h"
#include "matching/point_grid.h"
#include "mesh/mesh_topology.h"

namespace metamorph {
namespace {

struct VertexCandidate {
  double distance2;
  int source;
  int target;
};

double distance2(const Point2& a, const Point2& b) {
  const double dx = a.x - b.x, dy = a.y - b.y;
  return dx * dx + dy * dy;
}

/// Mutual nearest neighbours along one side, by side parameter, among the vertices `free` allows.
void side_candidates(const EmbeddedMesh& s, const EmbeddedMesh& t, int side,
                     const std::function<bool(int)>& free_s, const std::function<bool(int)>& free_t,
                     std::vector<VertexCandidate>& out) {
  auto on_side = [side](const BoundaryLayout& l, const std::function<bool(int)>& free) {
    std::vector<int> ids;
    for (int v : l.loop)
      if (l.side_of[v] == side && l.corner_index_of[v] < 0 && free(v)) ids.push_back(v);
    return ids;  // loop order = increasing parameter
  };
  const std::vector<int> sv = on_side(*s.layout, free_s), tv = on_side(*t.layout, free_t);
  if (sv.empty() || tv.empty()) return;
  auto nearest = [](const std::vector<int>& ids, const BoundaryLayout& l, double param) {
    const auto it = std::lower_bound(ids.begin(), ids.end(), param,
                                     [&](int v, double p) { return l.param_of[v] < p; });
    int best = -1;
    double best_d = 2.0;
    for (auto j = it == ids.begin() ? it : it - 1; j != ids.end() && j <= it; ++j) {
      const double d = std::abs(l.param_of[*j] - param);
      if (d < best_d) best_d = d, best = *j;
    }
    return best;
  };
  for (int a : sv) {
    const int b = nearest(tv, *t.layout, s.layout->param_of[a]);
    if (b >= 0 && nearest(sv, *s.layout, t.layout->param_of[b]) == a)
      out.push_back({distance2(s.domain[a], t.domain[b]), a, b});
  }
}

// The corners, and the options' forced pairs, matched before any search.
/// \throw InternalError when a forced pair is not at one domain point or is matched twice.
void match_fixed(VertexMatching& result, const EmbeddedMesh& source, const EmbeddedMesh& target,
                 const MatchingOptions& options) {
  const BoundaryLayout& sl = *source.layout;
  const BoundaryLayout& tl = *target.layout;
  for (int c = 0; c < sl.corner_count(); ++c) {
    const int a = sl.corner_vertices[c], b = tl.corner_vertices[c];
    result.source_to_target[a] = b;
    result.target_to_source[b] = a;
    ++result.matched;
  }
  for (const auto& [a, b] : options.forced) {
    if (result.source_to_target[a] >= 0 || result.target_to_source[b] >= 0 ||
        source.domain[a].x != target.domain[b].x || source.domain[a].y != target.domain[b].y)
      throw InternalError("a forced vertex match is not at one domain point");
    result.source_to_target[a] = b;
    result.target_to_source[b] = a;
    ++result.matched;
  }
}

// The mean length of each vertex's edges in the domain, which bounds the moves of the later
// rounds.
std::vector<double> domain_spacing(const TriangleMesh& mesh, const VertexFaces& around,
                                   const std::vector<Point2>& domain) {
  std::vector<double> spacing(mesh.num_vertices(), 0.0);
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    int count = 0;
    for (int k = around.offsets[v]; k < around.offsets[v + 1]; ++k)
      for (int w : mesh.faces[around.faces[k]])
        if (w != v) spacing[v] += std::sqrt(distance2(domain[v], domain[w])), ++count;
    if (count > 0) spacing[v] /= count;
  }
  return spacing;
}

// One round's mutual nearest neighbours among the unmatched vertices (interior by domain
// position, side vertices by side parameter), nearest first; after round 0 only moves shorter
// than half the source vertex's spacing.
std::vector<VertexCandidate> round_candidates(const EmbeddedMesh& source,
                                              const EmbeddedMesh& target,
                                              const VertexMatching& result, int round,
                                              const std::vector<double>& spacing,
                                              const MatchingOptions& options) {
  const BoundaryLayout& sl = *source.layout;
  const BoundaryLayout& tl = *target.layout;
  auto free_source = [&](int v) { return result.source_to_target[v] < 0; };
  auto free_target = [&](int v) { return result.target_to_source[v] < 0; };
  std::vector<VertexCandidate> candidates;
  const PointGrid target_grid(target.domain,
                              [&](int v) { return !tl.is_boundary(v) && free_target(v); });
  const PointGrid source_grid(source.domain,
                              [&](int v) { return !sl.is_boundary(v) && free_source(v); });
  for (int v = 0; v < source.mesh->num_vertices(); ++v) {
    if (sl.is_boundary(v) || !free_source(v)) continue;
    const int w = target_grid.nearest(source.domain[v]);
    if (w >= 0 && source_grid.nearest(target.domain[w]) == v)
      candidates.push_back({distance2(source.domain[v], target.domain[w]), v, w});
  }
  for (int side = 0; side < sl.corner_count() && options.match_sides; ++side)
    side_candidates(source, target, side, free_source, free_target, candidates);
  if (round > 0)
    std::erase_if(candidates, [&](const VertexCandidate& c) {
      return !free_source(c.source) || !free_target(c.target) ||
             c.distance2 > 0.25 * spacing[c.source] * spacing[c.source];
    });
  std::sort(candidates.begin(), candidates.end(),
            [](const VertexCandidate& x, const VertexCandidate& y) {
              return x.distance2 != y.distance2 ? x.distance2 < y.distance2 : x.source < y.source;
            });
  return candidates;
}

// Each candidate in order, when both ends are still free and moving the source vertex onto its
// partner folds none of its faces over.
void accept_fold_free(const std::vector<VertexCandidate>& candidates, const TriangleMesh& sm,
                      const VertexFaces& around, const std::vector<Point2>& target_domain,
                      VertexMatching& result) {
  std::vector<Point2>& pos = result.snapped_source;
  for (const VertexCandidate& c : candidates) {
    if (result.source_to_target[c.source] >= 0 || result.target_to_source[c.target] >= 0) continue;
    const Point2 old = pos[c.source];
    pos[c.source] = target_domain[c.target];
    bool valid = true;
    for (int k = around.offsets[c.source]; k < around.offsets[c.source + 1] && valid; ++k) {
      const Face& f = sm.faces[around.faces[k]];
      valid = orient2d(pos[f[0]], pos[f[1]], pos[f[2]]) > 0;
    }
    if (!valid) {
      pos[c.source] = old;
      continue;
    }
    result.source_to_target[c.source] = c.target;
    result.target_to_source[c.target] = c.source;
    ++result.matched;
  }
}

}  // namespace

VertexMatching match_vertices(const EmbeddedMesh& source, const EmbeddedMesh& target,
                              const MatchingOptions& options) {
  const TriangleMesh& sm = *source.mesh;
  const int ns = sm.num_vertices(), nt = target.mesh->num_vertices();
  VertexMatching result;
  result.source_to_target.assign(ns, -1);
  result.target_to_source.assign(nt, -1);
  result.snapped_source = source.domain;
  match_fixed(result, source, target, options);
  // Faces around each source vertex, for the fold-over test of a move.
  const VertexFaces around = vertex_faces(sm);
  const std::vector<double> spacing = domain_spacing(sm, around, source.domain);
  // Round 1 is the paper's rule: mutual nearest neighbours. A vertex whose nearest partner went
  // to another vertex gets further rounds among the vertices still unmatched, but only for a
  // move shorter than half its typical edge, so the correspondence stays close: more matches
  // mean fewer VRO/VSO and less popping.
  constexpr int kRounds = 3;
  for (int round = 0; round < kRounds; ++round) {
    const int before = result.matched;
    accept_fold_free(round_candidates(source, target, result, round, spacing, options), sm, around,
                     target.domain, result);
    // Another round costs a full nearest-neighbour pass; stop when this one hardly paid.
    if ((result.matched - before) * 200 < std::min(ns, nt)) break;
  }
  return result;
}

}  // namespace metamorph
