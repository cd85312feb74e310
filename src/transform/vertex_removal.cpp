#include "transform/vertex_removal.h"

#include <string>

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
  std::vector<Face>& faces = hole.faces;
  while (polygon.size() > 3) {
    const int n = static_cast<int>(polygon.size());
    int best = -1;
    double best_quality = -1.0;
    for (int k = 0; k < n; ++k) {
      const int a = polygon[(k + n - 1) % n], b = polygon[k], c = polygon[(k + 1) % n];
      const Point2 &pa = tri.position(a), &pb = tri.position(b), &pc = tri.position(c);
      if (orient2d(pa, pb, pc) <= 0) continue;
      bool empty = true;
      for (int j = 0; j < n && empty; ++j) {
        const int w = polygon[j];
        if (w != a && w != b && w != c && in_closed_triangle(pa, pb, pc, tri.position(w)))
          empty = false;
      }
      if (!empty) continue;
      const double q = ctx.quality(a, b, c);
      if (q > best_quality) best_quality = q, best = k;
    }
    if (best < 0)
      throw InternalError("VRO: the hole of vertex " + std::to_string(v) + " has no valid ear");
    faces.push_back({polygon[(best + n - 1) % n], polygon[best], polygon[(best + 1) % n]});
    polygon.erase(polygon.begin() + best);
  }
  if (orient2d(tri.position(polygon[0]), tri.position(polygon[1]), tri.position(polygon[2])) <= 0)
    throw InternalError("VRO: the last triangle of the hole of vertex " + std::to_string(v) +
                        " is degenerate");
  faces.push_back({polygon[0], polygon[1], polygon[2]});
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
