#include "transform/vertex_split.h"

#include <string>

#include "core/errors.h"
#include "transform/edge_swap.h"
#include "transform/vertex_removal.h"

namespace metamorph {

Triangulation::Location locate_vertex_split(const TransformContext& ctx, int v, int hint) {
  const Triangulation& tri = ctx.triangulation;
  if (hint < 0 || !tri.has_vertex(hint))
    hint = tri.has_vertex(ctx.last_touched_vertex) ? ctx.last_touched_vertex : -1;
  if (hint < 0)
    for (int u = 0; u < tri.vertex_capacity() && hint < 0; ++u)
      if (tri.has_vertex(u)) hint = u;
  return tri.locate(tri.position(v), hint);
}

void vertex_split(TransformContext& ctx, int v, int hint) {
  Triangulation& tri = ctx.triangulation;
  Triangulation::Location loc = locate_vertex_split(ctx, v, hint);
  if (loc.kind == Triangulation::Location::Kind::on_vertex) {
    const int x = loc.vertex;
    if (ctx.problem.vertices[x].target_index >= 0)
      throw InternalError("VSO of vertex " + std::to_string(v) + " lands on target vertex " +
                          std::to_string(x));
    // A source vertex sits exactly where the target vertex goes: it has to go first.
    vertex_removal(ctx, x);
    ++ctx.stats.forced_vro;
    loc = locate_vertex_split(ctx, v, hint);
    if (loc.kind == Triangulation::Location::Kind::on_vertex)
      throw InternalError("VSO point still occupied after removal");
  }
  const Triangulation::Triangle t = tri.triangle(loc.tri);
  std::vector<std::array<int, 2>> link;
  if (loc.kind == Triangulation::Location::Kind::in_face) {
    const int a = t.v[0], b = t.v[1], c = t.v[2];
    const int old_ids[1] = {loc.tri};
    const Face faces[3] = {{a, b, v}, {b, c, v}, {c, a, v}};
    ctx.apply(OperationKind::vso, v, old_ids, faces);
    link = {{a, b}, {b, c}, {c, a}};
  } else {
    const int x = t.v[loc.i], p = t.v[(loc.i + 1) % 3], q = t.v[(loc.i + 2) % 3];
    const int other = t.n[loc.i];
    if (other < 0) {  // 1:2 on the domain boundary
      const int old_ids[1] = {loc.tri};
      const Face faces[2] = {{x, p, v}, {x, v, q}};
      ctx.apply(OperationKind::vso, v, old_ids, faces);
      link = {{x, p}, {q, x}};
    } else {  // 2:4 on an interior edge
      const int y = tri.quad({loc.tri, loc.i}).y;
      const int old_ids[2] = {loc.tri, other};
      const Face faces[4] = {{x, p, v}, {x, v, q}, {y, q, v}, {y, v, p}};
      ctx.apply(OperationKind::vso, v, old_ids, faces);
      link = {{x, p}, {q, x}, {y, q}, {p, y}};
    }
  }
  ++ctx.stats.vso;
  ctx.last_touched_vertex = v;
  ctx.stats.eso_refine += refine_by_swaps(ctx, std::move(link), OperationKind::eso_refine);
}

}  // namespace metamorph
