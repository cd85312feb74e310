#include "transform/transform_context.h"

#include <cmath>

namespace metamorph {

TransformContext::TransformContext(const MorphProblem& p, CheckLevel level)
    : problem(p),
      triangulation(
          [&] {
            std::vector<Point2> positions;
            positions.reserve(p.vertices.size());
            for (const MorphVertex& v : p.vertices) positions.push_back(v.domain);
            return positions;
          }(),
          p.source_faces),
      check_level(level) {
  if (check_level == CheckLevel::full) triangulation.check_consistency();
}

std::span<const int> TransformContext::apply(OperationKind kind, int vertex,
                                             std::span<const int> old_tris,
                                             std::span<const Face> new_tris) {
  log.append(now, kind, vertex, old_tris, new_tris);
  triangulation.replace(old_tris, new_tris, &scratch_ids_);
  if (check_level == CheckLevel::local) triangulation.check_local(scratch_ids_);
  if (check_level == CheckLevel::full) triangulation.check_consistency();
  return scratch_ids_;
}

double triangle_quality(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double area2 = (b - a).cross(c - a).norm();  // twice the area
  const double perimeter = (b - a).norm() + (c - b).norm() + (a - c).norm();
  if (perimeter <= 0.0) return 0.0;
  // Equilateral: area / perimeter^2 = sqrt(3) / 36; scale so that it scores 1.
  return area2 * 0.5 / (perimeter * perimeter) * (36.0 / std::sqrt(3.0));
}

double TransformContext::quality(int a, int b, int c) const {
  return triangle_quality(problem.position_at(a, now), problem.position_at(b, now),
                          problem.position_at(c, now));
}

bool TransformContext::try_improving_flip(Triangulation::EdgeRef e, OperationKind kind) {
  const Triangulation& tri = triangulation;
  if (tri.is_boundary_edge(e)) return false;
  const int p = tri.edge_from(e), q = tri.edge_to(e);
  if (!problem.is_free_edge(p, q, now)) return false;
  if (!tri.is_flip_ok(e)) return false;
  const auto& t = tri.triangle(e.tri);
  const int x = t.v[e.i];
  const auto& o = tri.triangle(t.n[e.i]);
  int y = -1;
  for (int v : o.v)
    if (v != p && v != q) y = v;
  auto q3 = [this](int a, int b, int c) { return quality(a, b, c); };
  if (!flip_improves(x, p, y, q, q3)) return false;
  const int old_ids[2] = {e.tri, t.n[e.i]};
  const Face faces[2] = {{x, p, y}, {x, y, q}};
  apply(kind, -1, old_ids, faces);
  return true;
}

}  // namespace metamorph
