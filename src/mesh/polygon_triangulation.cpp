#include "mesh/polygon_triangulation.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "core/ear_clipping.h"

namespace metamorph {
namespace {

using Vec2 = Eigen::Vector2d;

double cross(const Vec2& a, const Vec2& b, const Vec2& c) {
  return (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
}

/// Closed containment: a vertex on an ear's boundary also blocks it (it would make a
/// zero-area triangle or a T-junction).
bool in_triangle(const Vec2& p, const Vec2& a, const Vec2& b, const Vec2& c) {
  return cross(a, b, p) >= 0 && cross(b, c, p) >= 0 && cross(c, a, p) >= 0;
}

double smallest_angle(const Vec2& a, const Vec2& b, const Vec2& c) {
  auto angle = [](const Vec2& at, const Vec2& u, const Vec2& v) {
    const Vec2 x = u - at, y = v - at;
    return std::atan2(std::abs(x.x() * y.y() - x.y() * y.x()), x.dot(y));
  };
  return std::min({angle(a, b, c), angle(b, c, a), angle(c, a, b)});
}

}  // namespace

std::optional<std::vector<Face>> triangulate_polygon(const std::vector<Vec3>& positions,
                                                     const std::vector<int>& polygon) {
  const int n = static_cast<int>(polygon.size());
  if (std::set<int>(polygon.begin(), polygon.end()).size() != polygon.size()) return std::nullopt;
  // Newell's normal: the polygon's area vector, robust for non-planar and non-convex polygons.
  Vec3 normal = Vec3::Zero();
  for (int i = 0; i < n; ++i) {
    const Vec3& p = positions[polygon[i]];
    const Vec3& q = positions[polygon[(i + 1) % n]];
    normal += Vec3((p.y() - q.y()) * (p.z() + q.z()), (p.z() - q.z()) * (p.x() + q.x()),
                   (p.x() - q.x()) * (p.y() + q.y()));
  }
  if (!(normal.norm() > 0) || !std::isfinite(normal.norm())) return std::nullopt;
  normal.normalize();
  const Vec3 u = normal.unitOrthogonal(), v = normal.cross(u);
  std::vector<Vec2> plane(n);
  for (int i = 0; i < n; ++i) {
    const Vec3 d = positions[polygon[i]] - positions[polygon[0]];
    plane[i] = Vec2(d.dot(u), d.dot(v));
  }

  // Positions in the polygon stand for its vertices while clipping; mapped back at the end.
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  std::vector<Face> triangles;
  const bool ok = clip_best_ears(
      std::move(order),
      [&](int a, int b, int c) { return cross(plane[a], plane[b], plane[c]) > 0; },
      [&](int a, int b, int c, int w) {
        return in_triangle(plane[w], plane[a], plane[b], plane[c]);
      },
      [&](int a, int b, int c) { return smallest_angle(plane[a], plane[b], plane[c]); }, triangles);
  if (!ok) return std::nullopt;  // self-intersecting or degenerate (a simple polygon has ears)
  for (Face& f : triangles)
    for (int& corner : f) corner = polygon[corner];
  return triangles;
}

}  // namespace metamorph
