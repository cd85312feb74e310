#include "transform/edge_swap.h"

namespace metamorph {

int refine_by_swaps(TransformContext& ctx, std::vector<std::array<int, 2>> edges, OperationKind kind) {
  int swaps = 0;
  const std::size_t budget = 8 * edges.size() + 64;
  for (std::size_t attempts = 0; !edges.empty() && attempts < budget; ++attempts) {
    const auto [p, q] = edges.back();
    edges.pop_back();
    const auto e = ctx.triangulation.find_edge(p, q);
    if (!e) continue;
    const auto& t = ctx.triangulation.triangle(e->tri);
    const int x = t.v[e->i];
    const int from = ctx.triangulation.edge_from(*e), to = ctx.triangulation.edge_to(*e);
    int y = -1;
    if (t.n[e->i] >= 0)
      for (int v : ctx.triangulation.triangle(t.n[e->i]).v)
        if (v != from && v != to) y = v;
    if (!ctx.try_improving_flip(*e, kind)) continue;
    ++swaps;
    edges.push_back({x, from});
    edges.push_back({from, y});
    edges.push_back({y, to});
    edges.push_back({to, x});
  }
  return swaps;
}

}  // namespace metamorph
