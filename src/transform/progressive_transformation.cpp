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

/// The target's adjacency, one flat list per vertex: each VSO's walk starts next to it.
struct TargetAdjacency {
  std::vector<int> offset;  ///< vertex v's neighbours: neighbours[offset[v] .. offset[v + 1])
  std::vector<int> neighbours;
};

TargetAdjacency target_adjacency(const MorphProblem& problem) {
  const int nv = problem.morph_vertex_count();
  TargetAdjacency adj{std::vector<int>(nv + 1, 0), {}};
  for (const auto& [a, b] : problem.target_edges) ++adj.offset[a + 1], ++adj.offset[b + 1];
  for (int v = 0; v < nv; ++v) adj.offset[v + 1] += adj.offset[v];
  adj.neighbours.resize(adj.offset.back());
  std::vector<int> fill(adj.offset.begin(), adj.offset.end() - 1);
  for (const auto& [a, b] : problem.target_edges) {
    adj.neighbours[fill[a]++] = b;
    adj.neighbours[fill[b]++] = a;
  }
  return adj;
}

/// Every initial event (each VRO, VSO and target edge at its stamp), sorted; the VSO stamps
/// are recorded in ctx and the target edges the source already has counted as matched.
std::vector<Event> initial_events(const MorphProblem& problem, TransformContext& ctx) {
  const int nv = problem.morph_vertex_count();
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
  return initial;
}

/// Every initial event is known up front and sorted once; only postponed and deferred events go
/// through a heap, and the two streams are merged in event order.
class EventStream {
 public:
  /// \param first_requeued  the order of the first re-queued event (after every initial one)
  EventStream(std::vector<Event> initial, long long first_requeued)
      : initial_(std::move(initial)), requeued_(first_requeued) {}
  bool empty() const { return next_initial_ == initial_.size() && events_.empty(); }
  /// \pre !empty()
  Event next() {
    if (events_.empty() ||
        (next_initial_ < initial_.size() && events_.top() > initial_[next_initial_]))
      return initial_[next_initial_++];
    Event ev = events_.top();
    events_.pop();
    return ev;
  }
  void requeue(double time, EventKind kind, int id) { events_.push({time, kind, requeued_++, id}); }

 private:
  std::vector<Event> initial_;
  std::size_t next_initial_ = 0;
  std::priority_queue<Event, std::vector<Event>, std::greater<>> events_;  // re-queued ones
  long long requeued_;
};

/// One event: a VRO (deferred while it would take the frame below its vertex floor), a VSO
/// walking from a present target neighbour, or a target edge (postponed when blocked).
void apply_event(const Event& ev, const MorphProblem& problem, const TargetAdjacency& adjacency,
                 TransformContext& ctx, EventStream& stream) {
  switch (ev.kind) {
    case EventKind::vro:
    case EventKind::deferred_vro: {
      if (!ctx.triangulation.has_vertex(ev.id)) break;  // already removed (forced earlier)
      const double allowed = ctx.removal_allowed_at();
      if (allowed > ctx.now) {
        ++ctx.stats.deferred_vro;
        stream.requeue(allowed, EventKind::deferred_vro, ev.id);
        break;
      }
      vertex_removal(ctx, ev.id);
      break;
    }
    case EventKind::vso: {
      int hint = -1;
      for (int k = adjacency.offset[ev.id]; k < adjacency.offset[ev.id + 1]; ++k)
        if (ctx.triangulation.has_vertex(adjacency.neighbours[k])) {
          hint = adjacency.neighbours[k];
          break;
        }
      vertex_split(ctx, ev.id, hint);
      ++ctx.vsos_done;
      break;
    }
    case EventKind::edge: {
      const auto [a, b] = problem.target_edges[ev.id];
      const EdgeInsertion result = insert_target_edge(ctx, a, b);
      if (!result.inserted) stream.requeue(result.postpone_to, EventKind::edge, ev.id);
      break;
    }
  }
}

}  // namespace

Transformation build_transformation(const MorphProblem& problem, const TransformOptions& options) {
  TransformContext ctx(problem, options.check_level);
  ctx.min_present_vertices =
      options.min_present_vertices >= 0
          ? options.min_present_vertices
          : std::min(problem.source_vertex_count, problem.target_vertex_count);
  const TargetAdjacency adjacency = target_adjacency(problem);
  EventStream stream(initial_events(problem, ctx),
                     static_cast<long long>(problem.morph_vertex_count()) +
                         static_cast<long long>(problem.target_edges.size()));
  while (!stream.empty()) {
    const Event ev = stream.next();
    if (ev.time > 1.0 || !(ev.time > 0.0)) throw InternalError("operation stamp outside (0, 1]");
    ctx.now = ev.time;
    apply_event(ev, problem, adjacency, ctx, stream);
  }
  if (options.check_level != CheckLevel::none) ctx.triangulation.check_consistency();
  verify_final_state(problem, ctx.triangulation);
  return {std::move(ctx.log), ctx.stats};
}

}  // namespace metamorph
