#include "transform/edge_swap.h"

namespace metamorph {

int refine_by_swaps(TransformContext& ctx, std::vector<std::array<int, 2>> edges,
                    OperationKind kind) {
  int swaps = 0;
  const std::size_t budget = 8 * edges.size() + 64;
  for (std::size_t attempts = 0; !edges.empty() && attempts < budget; ++attempts) {
    const auto [p, q] = edges.back();
    edges.pop_back();
    const auto e = ctx.triangulation.find_edge(p, q);
    if (!e) continue;
    const Triangulation::Quad k = ctx.triangulation.quad(*e);
    if (!ctx.try_improving_flip(*e, kind)) continue;
    ++swaps;
    edges.push_back({k.x, k.p});
    edges.push_back({k.p, k.y});
    edges.push_back({k.y, k.q});
    edges.push_back({k.q, k.x});
  }
  return swaps;
}

}  // namespace metamorph
