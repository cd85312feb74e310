#include "transform/first_pass_edge_swap.h"

#include <deque>
#include <string>

#include "core/errors.h"
#include "transform/edge_swap.h"
#include "transform/vertex_removal.h"

namespace metamorph {

EdgeInsertion insert_target_edge(TransformContext& ctx, int a, int b) {
  Triangulation& tri = ctx.triangulation;
  // Most target edges already exist when their turn comes (matched edges, edges a VSO created):
  // an incidence lookup answers that without orientation tests.
  if (tri.find_edge(a, b)) return {true, 0.0};
  for (;;) {
    const Triangulation::Trace trace = tri.trace_segment(a, b);
    if (trace.edge_exists) return {true, 0.0};
    if (trace.vertex_on_segment >= 0) {
      const int x = trace.vertex_on_segment;
      if (ctx.problem.vertices[x].target_index >= 0)
        throw InternalError("target vertex " + std::to_string(x) + " lies on target edge (" +
                            std::to_string(a) + ", " + std::to_string(b) + ")");
      // The vertex leaves at its own stamp, and the edge waits for it (on a domain side this is
      // the rule, not the exception: the source's boundary vertices lie exactly on the target's
      // boundary edges). A vertex already due goes now, unless that would drop the mesh below
      // min(m, n) vertices.
      const double scheduled = ctx.problem.vertices[x].removal;
      if (scheduled > ctx.now) {
        ++ctx.stats.postponed_edges;
        return {false, scheduled};
      }
      const double allowed = ctx.removal_allowed_at();
      if (allowed > ctx.now) {
        ++ctx.stats.deferred_vro;
        return {false, allowed};
      }
      vertex_removal(ctx, x);
      ++ctx.stats.forced_vro;
      continue;
    }
    double protected_until = ctx.now;
    for (const auto& [p, q] : trace.crossed)
      if (!ctx.problem.is_target_edge(p, q))
        protected_until = std::max(protected_until, ctx.problem.dissolve_stamp(p, q));
      else
        throw InternalError("target edges cross in the domain");
    if (protected_until > ctx.now) {
      ++ctx.stats.postponed_edges;
      return {false, protected_until};
    }
    const Point2 pa = tri.position(a), pb = tri.position(b);
    std::deque<std::array<int, 2>> crossing(trace.crossed.begin(), trace.crossed.end());
    std::size_t stalled = 0;                  // consecutive non-flippable edges
    std::vector<std::array<int, 2>> created;  // new edges that no longer cross (a, b)
    while (!crossing.empty()) {
      if (stalled > crossing.size())
        throw InternalError("FirstPassEdgeSwap: no crossing edge can be swapped");
      const auto [p, q] = crossing.front();
      crossing.pop_front();
      const auto e = tri.find_edge(p, q);
      if (!e) throw InternalError("FirstPassEdgeSwap lost a crossing edge");
      if (!tri.is_flip_ok(*e)) {
        crossing.push_back({p, q});
        ++stalled;
        continue;
      }
      stalled = 0;
      const auto [x, y] = ctx.swap(*e, OperationKind::eso_first_pass);
      ++ctx.stats.eso_first_pass;
      if (segments_cross_properly(pa, pb, tri.position(x), tri.position(y)))
        crossing.push_back({x, y});
      else
        created.push_back({x, y});
    }
    if (!tri.find_edge(a, b)) throw InternalError("FirstPassEdgeSwap finished without the edge");
    // The swap sequence leaves long thin triangles beside the new edge; the edges it created are
    // new (free), so local refinement may improve them. The target edge itself is protected.
    ctx.stats.eso_refine += refine_by_swaps(ctx, std::move(created), OperationKind::eso_refine);
    return {true, 0.0};
  }
}

}  // namespace metamorph
