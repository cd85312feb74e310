#include "transform/progressive_transformation.h"

#include <algorithm>
#include <queue>
#include <string>

#include "core/errors.h"
#include "mesh/mesh_topology.h"
#include "transform/first_pass_edge_swap.h"
#include "transform/vertex_removal.h"
#include "transform/vertex_split.h"

namespace metamorph {
namespace {

enum class EventKind : int { vro = 0, vso = 1, deferred_vro = 2, edge = 3 };

struct Event {
  double time;
  EventKind kind;
  long long order;  ///< ties: initial events by id, re-queued events after them
  int id;           ///< vertex for vro/vso, target edge index for edge
  bool operator>(const Event& o) const {
    if (time != o.time) return time > o.time;
    if (kind != o.kind) return kind > o.kind;
    return order > o.order;
  }
};

void verify_final_state(const MorphProblem& problem, const Triangulation& tri) {
  std::vector<Face> have = tri.faces();
  if (!same_faces(have, problem.target_faces))
    throw InternalError("the transformation did not end at the target connectivity (" +
                        std::to_string(have.size()) + " faces vs " +
                        std::to_string(problem.target_faces.size()) + ")");
}

}  // namespace

Transformation build_transformation(const MorphProblem& problem, const TransformOptions& options) {
  TransformContext ctx(problem, options.check_level);
  ctx.min_present_vertices =
      options.min_present_vertices >= 0
          ? options.min_present_vertices
          : std::min(problem.source_vertex_count, problem.target_vertex_count);
  const int nv = problem.morph_vertex_count();

  // Target adjacency (one flat list per vertex) gives each VSO a nearby walk start.
  std::vector<int> neighbour_offset(nv + 1, 0);
  for (const auto& [a, b] : problem.target_edges)
    ++neighbour_offset[a + 1], ++neighbour_offset[b + 1];
  for (int v = 0; v < nv; ++v) neighbour_offset[v + 1] += neighbour_offset[v];
  std::vector<int> target_neighbours(neighbour_offset.back());
  {
    std::vector<int> fill(neighbour_offset.begin(), neighbour_offset.end() - 1);
    for (const auto& [a, b] : problem.target_edges) {
      target_neighbours[fill[a]++] = b;
      target_neighbours[fill[b]++] = a;
    }
  }

  // Every initial event is known up front: sort them once; only postponed and deferred events
  // go through a heap, and the two streams are merged in event order.
  std::vector<Event> initial;
  initial.reserve(nv + problem.target_edges.size());
  for (int v = 0; v < nv; ++v) {
    const MorphVertex& mv = problem.vertices[v];
    if (mv.source_index >= 0 && mv.target_index < 0)
      initial.push_back({mv.removal, EventKind::vro, v, v});
    if (mv.source_index < 0) {
      initial.push_back({mv.insertion, EventKind::vso, v, v});
      ctx.vso_stamps.push_back(mv.insertion);
    }
  }
  std::sort(ctx.vso_stamps.begin(), ctx.vso_stamps.end());
  for (int e = 0; e < static_cast<int>(problem.target_edges.size()); ++e) {
    const auto [a, b] = problem.target_edges[e];
    if (problem.vertices[a].source_index >= 0 && problem.vertices[b].source_index >= 0 &&
        ctx.triangulation.find_edge(a, b))
      ++ctx.stats.matched_edges;
    initial.push_back({problem.target_edge_creation[e], EventKind::edge, e, e});
  }
  std::sort(initial.begin(), initial.end(), [](const Event& a, const Event& b) { return b > a; });
  std::priority_queue<Event, std::vector<Event>, std::greater<>> events;  // re-queued ones
  std::size_t next_initial = 0;
  long long requeued =
      static_cast<long long>(nv) + static_cast<long long>(problem.target_edges.size());

  while (next_initial < initial.size() || !events.empty()) {
    Event ev;
    if (events.empty() || (next_initial < initial.size() && events.top() > initial[next_initial])) {
      ev = initial[next_initial++];
    } else {
      ev = events.top();
      events.pop();
    }
    if (ev.time > 1.0 || !(ev.time > 0.0)) throw InternalError("operation stamp outside (0, 1]");
    ctx.now = ev.time;
    switch (ev.kind) {
      case EventKind::vro:
      case EventKind::deferred_vro: {
        if (!ctx.triangulation.has_vertex(ev.id)) break;  // already removed (forced earlier)
        const double allowed = ctx.removal_allowed_at();
        if (allowed > ctx.now) {
          ++ctx.stats.deferred_vro;
          events.push({allowed, EventKind::deferred_vro, requeued++, ev.id});
          break;
        }
        vertex_removal(ctx, ev.id);
        break;
      }
      case EventKind::vso: {
        int hint = -1;
        for (int k = neighbour_offset[ev.id]; k < neighbour_offset[ev.id + 1]; ++k)
          if (ctx.triangulation.has_vertex(target_neighbours[k])) {
            hint = target_neighbours[k];
            break;
          }
        vertex_split(ctx, ev.id, hint);
        ++ctx.vsos_done;
        break;
      }
      case EventKind::edge: {
        const auto [a, b] = problem.target_edges[ev.id];
        const EdgeInsertion result = insert_target_edge(ctx, a, b);
        if (!result.inserted) events.push({result.postpone_to, EventKind::edge, requeued++, ev.id});
        break;
      }
    }
  }
  if (options.check_level != CheckLevel::none) ctx.triangulation.check_consistency();
  verify_final_state(problem, ctx.triangulation);
  return {std::move(ctx.log), ctx.stats};
}

}  // namespace metamorph
