#include "transform/vertex_removal.h"

#include <string>

#include "core/ear_clipping.h"
#include "core/errors.h"
#include "transform/edge_swap.h"

namespace metamorph {
namespace {

void link_polygon(const Triangulation& tri, int v, std::vector<Triangulation::Corner>& fan,
                  std::vector<int>& polygon) {
  tri.star(v, fan);
  polygon.clear();
  for (const auto& c : fan) polygon.push_back(tri.triangle(c.tri).v[(c.i + 1) % 3]);
  // A side vertex's hole is closed by the straight side: its last link vertex ends the polygon.
  if (tri.is_open_fan(fan))
    polygon.push_back(tri.triangle(fan.back().tri).v[(fan.back().i + 2) % 3]);
}

}  // namespace

RemovalHole triangulate_removal_hole(const TransformContext& ctx, int v) {
  const Triangulation& tri = ctx.triangulation;
  std::vector<Triangulation::Corner> fan;
  std::vector<int> polygon;
  link_polygon(tri, v, fan, polygon);
  RemovalHole hole;
  for (const auto& c : fan) hole.star.push_back(c.tri);
  const auto at = [&](int w) -> const Point2& { return tri.position(w); };
  const bool ok = clip_best_ears(
      std::move(polygon), [&](int a, int b, int c) { return orient2d(at(a), at(b), at(c)) > 0; },
      [&](int a, int b, int c, int w) { return in_closed_triangle(at(a), at(b), at(c), at(w)); },
      [&](int a, int b, int c) { return ctx.quality(a, b, c); }, hole.faces);
  if (!ok)
    throw InternalError("VRO: the hole of vertex " + std::to_string(v) +
                        " has no valid ear or a degenerate last triangle");
  return hole;
}

void vertex_removal(TransformContext& ctx, int v) {
  if (ctx.problem.vertices[v].target_index >= 0)
    throw InternalError("VRO of vertex " + std::to_string(v) + ", which the target needs");
  const RemovalHole hole = triangulate_removal_hole(ctx, v);
  // Every edge of the new triangles (the hole's diagonals and its rim) is a candidate for a
  // distortion-reducing swap; refine_by_swaps only takes the free ones.
  std::vector<std::array<int, 2>> candidates;
  for (const Face& f : hole.faces)
    for (int i = 0; i < 3; ++i) candidates.push_back({f[i], f[(i + 1) % 3]});
  ctx.last_touched_vertex = hole.faces.front()[0];
  ctx.apply(OperationKind::vro, v, hole.star, hole.faces);
  ++ctx.stats.vro;
  ctx.stats.eso_vro += refine_by_swaps(ctx, std::move(candidates), OperationKind::eso_vro);
}

}  // namespace metamorph
