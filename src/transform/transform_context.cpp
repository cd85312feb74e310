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
      check_level(level),
      shapes_(vertex_shapes(p)) {
  if (check_level == CheckLevel::full) triangulation.check_consistency();
}

std::span<const int> TransformContext::apply(OperationKind kind, int vertex,
                                             std::span<const int> old_tris,
                                             std::span<const Face> new_tris) {
  log.append(now, kind, vertex, old_tris, new_tris);
  triangulation.replace(old_tris, new_tris, &scratch_ids_);
  check_edit();
  return scratch_ids_;
}

void TransformContext::check_edit() const {
  if (check_level == CheckLevel::local) triangulation.check_local(scratch_ids_);
  if (check_level == CheckLevel::full) triangulation.check_consistency();
}

double triangle_quality(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double area2 = (b - a).cross(c - a).norm();  // twice the area
  const double perimeter = (b - a).norm() + (c - b).norm() + (a - c).norm();
  if (perimeter <= 0.0) return 0.0;
  // Equilateral: area / perimeter^2 = sqrt(3) / 36; scale so that it scores 1.
  return area2 * 0.5 / (perimeter * perimeter) * (36.0 / std::sqrt(3.0));
}

double TransformContext::quality(int a, int b, int c) const {
  if (!motion_at_now || motion_at_now->t != now) motion_at_now = problem.motion_frame(now);
  const MorphProblem::MotionFrame& frame = *motion_at_now;
  return triangle_quality(problem.position_at(a, frame, shapes_),
                          problem.position_at(b, frame, shapes_),
                          problem.position_at(c, frame, shapes_));
}

std::array<int, 2> TransformContext::swap(Triangulation::EdgeRef e, OperationKind kind) {
  const Triangulation::Quad k = triangulation.quad(e);
  const int old_ids[2] = {k.tri, k.other};
  const Face faces[2] = {{k.x, k.p, k.y}, {k.x, k.y, k.q}};
  // apply() with the flip's own fast path (the same state as replace(), see Triangulation::flip).
  log.append(now, kind, -1, old_ids, faces);
  triangulation.flip(e, &scratch_ids_);
  check_edit();
  return {k.x, k.y};
}

bool TransformContext::try_improving_flip(Triangulation::EdgeRef e, OperationKind kind) {
  const Triangulation::Quad k = triangulation.quad(e);
  if (k.other < 0) return false;
  // Cheapest test first: most candidates do not improve. The four corners are interpolated
  // once, not once per triangle.
  if (!motion_at_now || motion_at_now->t != now) motion_at_now = problem.motion_frame(now);
  const Vec3 corner[4] = {problem.position_at(k.x, *motion_at_now, shapes_),
                          problem.position_at(k.p, *motion_at_now, shapes_),
                          problem.position_at(k.y, *motion_at_now, shapes_),
                          problem.position_at(k.q, *motion_at_now, shapes_)};
  auto at = [&](int v) -> const Vec3& {
    return corner[v == k.x ? 0 : v == k.p ? 1 : v == k.y ? 2 : 3];
  };
  auto q3 = [&](int a, int b, int c) { return triangle_quality(at(a), at(b), at(c)); };
  if (!flip_improves(k.x, k.p, k.y, k.q, q3)) return false;
  if (!problem.is_free_edge(k.p, k.q, now) || !triangulation.is_flip_ok(e)) return false;
  swap(e, kind);
  return true;
}

}  // namespace metamorph
