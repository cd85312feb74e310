#include "matching/vertex_matching.h"

#include <algorithm>
#include <numeric>

#include "matching/point_grid.h"
#include "mesh/mesh_topology.h"

namespace metamorph {
namespace {

struct Candidate {
  double distance2;
  int source;
  int target;
};

double distance2(const Point2& a, const Point2& b) {
  const double dx = a.x - b.x, dy = a.y - b.y;
  return dx * dx + dy * dy;
}

/// Mutual nearest neighbours along one side, by side parameter.
void side_candidates(const EmbeddedMesh& s, const EmbeddedMesh& t, int side,
                     std::vector<Candidate>& out) {
  auto on_side = [side](const BoundaryLayout& l) {
    std::vector<int> ids;
    for (int v : l.loop)
      if (l.side_of[v] == side && l.corner_index_of[v] < 0) ids.push_back(v);
    return ids;  // loop order = increasing parameter
  };
  const std::vector<int> sv = on_side(*s.layout), tv = on_side(*t.layout);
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

}  // namespace

VertexMatching match_vertices(const EmbeddedMesh& source, const EmbeddedMesh& target) {
  const TriangleMesh& sm = *source.mesh;
  const int ns = sm.num_vertices(), nt = target.mesh->num_vertices();
  VertexMatching result;
  result.source_to_target.assign(ns, -1);
  result.target_to_source.assign(nt, -1);
  result.snapped_source = source.domain;

  const BoundaryLayout& sl = *source.layout;
  const BoundaryLayout& tl = *target.layout;
  for (int c = 0; c < sl.corner_count(); ++c) {
    const int a = sl.corner_vertices[c], b = tl.corner_vertices[c];
    result.source_to_target[a] = b;
    result.target_to_source[b] = a;
    ++result.matched;
  }

  std::vector<Candidate> candidates;
  const PointGrid target_grid(target.domain, [&](int v) { return !tl.is_boundary(v); });
  const PointGrid source_grid(source.domain, [&](int v) { return !sl.is_boundary(v); });
  for (int a = 0; a < ns; ++a) {
    if (sl.is_boundary(a)) continue;
    const int b = target_grid.nearest(source.domain[a]);
    if (b >= 0 && source_grid.nearest(target.domain[b]) == a)
      candidates.push_back({distance2(source.domain[a], target.domain[b]), a, b});
  }
  for (int side = 0; side < sl.corner_count(); ++side)
    side_candidates(source, target, side, candidates);
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& x, const Candidate& y) {
    return x.distance2 != y.distance2 ? x.distance2 < y.distance2 : x.source < y.source;
  });

  // Faces around each source vertex, for the fold-over test of a move.
  const VertexFaces around = vertex_faces(sm);

  std::vector<Point2>& pos = result.snapped_source;
  for (const Candidate& c : candidates) {
    if (result.source_to_target[c.source] >= 0 || result.target_to_source[c.target] >= 0) continue;
    const Point2 old = pos[c.source];
    pos[c.source] = target.domain[c.target];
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
  return result;
}

}  // namespace metamorph
