#include "frames/second_pass_edge_swap.h"

#include <algorithm>
#include <array>

#include "transform/transform_context.h"

namespace metamorph {

namespace {
// The pass refines narrow triangles (the paper: interpolation "may result in several narrow
// triangles"); an edge between two triangles that are both at least this good is left alone,
// which skips most edges of a frame without looking them up.
constexpr double kNarrow = 0.35;
}  // namespace

int second_pass_edge_swap(Triangulation& frame, const MorphProblem& problem, double t,
                          const std::vector<Vec3>& positions) {
  auto quality = [&](int a, int b, int c) {
    return triangle_quality(positions[a], positions[b], positions[c]);
  };
  const int capacity = frame.triangle_capacity();
  std::vector<double> triangle_quality_of(capacity, 1.0);
  auto update_quality = [&](int tri) {
    const auto& v = frame.triangle(tri).v;
    triangle_quality_of[tri] = quality(v[0], v[1], v[2]);
  };
  for (int tri = 0; tri < capacity; ++tri)
    if (frame.is_alive(tri)) update_quality(tri);

  std::vector<std::array<int, 2>> stack;  // edges exposed by a swap, tried again
  std::vector<int> new_ids;
  int swaps = 0;
  // Tries one edge; on a swap, queues the four edges of its quadrilateral.
  auto attempt = [&](Triangulation::EdgeRef e) {
    const Triangulation::Quad k = frame.quad(e);
    if (k.other < 0 ||
        std::min(triangle_quality_of[k.tri], triangle_quality_of[k.other]) >= kNarrow)
      return;
    if (!problem.is_free_edge(k.p, k.q, t) || !frame.is_flip_ok(e)) return;
    if (!flip_improves(k.x, k.p, k.y, k.q, quality)) return;
    frame.flip(e, &new_ids);
    for (int id : new_ids) update_quality(id);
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
  for (int tri = 0; tri < capacity; ++tri) {
    for (int i = 0; i < 3; ++i) {
      if (!frame.is_alive(tri)) break;
      const int nb = frame.triangle(tri).n[i];
      // (The narrow test first: it is what skips most edges, before quad() is built.)
      if (nb > tri && std::min(triangle_quality_of[tri], triangle_quality_of[nb]) < kNarrow)
        attempt({tri, i});
      if (!stack.empty()) drain(64);
    }
  }
  return swaps;
}

}  // namespace metamorph
