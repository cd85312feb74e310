#include "frames/second_pass_edge_swap.h"

#include <array>

#include "transform/transform_context.h"

namespace metamorph {

int second_pass_edge_swap(Triangulation& frame, const MorphProblem& problem, double t,
                          const std::vector<Vec3>& positions) {
  auto quality = [&](int a, int b, int c) {
    return triangle_quality(positions[a], positions[b], positions[c]);
  };
  std::vector<std::array<int, 2>> stack;  // edges exposed by a swap, tried again
  int swaps = 0;
  // Tries one edge; on a swap, queues the four edges of its quadrilateral.
  auto attempt = [&](Triangulation::EdgeRef e) {
    const Triangulation::Quad k = frame.quad(e);
    if (k.other < 0 || !problem.is_free_edge(k.p, k.q, t) || !frame.is_flip_ok(e)) return;
    if (!flip_improves(k.x, k.p, k.y, k.q, quality)) return;
    frame.flip(e);
    ++swaps;
    for (const auto& edge : {std::array<int, 2>{k.q, k.x}, {k.y, k.q}, {k.p, k.y}, {k.x, k.p}})
      stack.push_back(edge);
  };
  auto drain = [&](std::size_t budget) {
    for (std::size_t attempts = 0; !stack.empty() && attempts < budget; ++attempts) {
      const auto [p, q] = stack.back();
      stack.pop_back();
      if (const auto e = frame.find_edge(p, q)) attempt(*e);
    }
    stack.clear();
  };
  // One sweep over the triangles in id order (a fixed order, so the result depends only on the
  // frame's state), each interior edge once, following up on the edges each swap exposes.
  const int capacity = frame.triangle_capacity();
  for (int tri = 0; tri < capacity; ++tri) {
    for (int i = 0; i < 3; ++i) {
      if (!frame.is_alive(tri)) break;
      const int nb = frame.triangle(tri).n[i];
      if (nb > tri) attempt({tri, i});
      if (!stack.empty()) drain(64);
    }
  }
  return swaps;
}

}  // namespace metamorph
