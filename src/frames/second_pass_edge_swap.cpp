#include "frames/second_pass_edge_swap.h"

#include <array>

#include "transform/transform_context.h"

namespace metamorph {

int second_pass_edge_swap(Triangulation& frame, const MorphProblem& problem, double t,
                          const std::vector<Vec3>& positions) {
  auto quality = [&](int a, int b, int c) { return triangle_quality(positions[a], positions[b], positions[c]); };
  std::vector<std::array<int, 2>> stack;
  for (int tri = 0; tri < frame.triangle_capacity(); ++tri) {
    if (!frame.is_alive(tri)) continue;
    const auto& tr = frame.triangle(tri);
    for (int i = 0; i < 3; ++i) {
      const int p = tr.v[(i + 1) % 3], q = tr.v[(i + 2) % 3];
      if (tr.n[i] > tri && problem.is_free_edge(p, q, t)) stack.push_back({p, q});
    }
  }
  // Process in a fixed order so the result depends only on the frame's state.
  std::reverse(stack.begin(), stack.end());
  int swaps = 0;
  const std::size_t budget = 4 * stack.size() + 16;
  for (std::size_t attempts = 0; !stack.empty() && attempts < budget; ++attempts) {
    const auto [p, q] = stack.back();
    stack.pop_back();
    if (!problem.is_free_edge(p, q, t)) continue;
    const auto e = frame.find_edge(p, q);
    if (!e || frame.is_boundary_edge(*e) || !frame.is_flip_ok(*e)) continue;
    const auto& tr = frame.triangle(e->tri);
    const int x = tr.v[e->i], from = frame.edge_from(*e), to = frame.edge_to(*e);
    int y = -1;
    for (int v : frame.triangle(tr.n[e->i]).v)
      if (v != from && v != to) y = v;
    if (!flip_improves(x, from, y, to, quality)) continue;
    frame.flip(*e);
    ++swaps;
    for (const auto& edge : {std::array<int, 2>{x, from}, {from, y}, {y, to}, {to, x}}) stack.push_back(edge);
  }
  return swaps;
}

}  // namespace metamorph
