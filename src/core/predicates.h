#pragma once
// Exact 2D orientation test. Every fold-over and point-location decision in metamorph goes
// through orient2d(), so a "positive" triangle is positive in exact arithmetic, not merely in
// floating point. A cheap static filter (Shewchuk's error bound) answers the easy cases inline;
// only the near-degenerate ones reach CGAL's exact predicate, which is compiled in predicates.cpp
// alone so that CGAL's headers do not slow down every translation unit.

namespace metamorph {

struct Point2 {
  double x = 0.0;
  double y = 0.0;
  friend bool operator==(const Point2&, const Point2&) = default;
};

namespace detail {
int orient2d_exact(const Point2& a, const Point2& b, const Point2& c);
}

/// Sign of the signed area of (a, b, c): +1 counter-clockwise, -1 clockwise, 0 collinear, exactly.
inline int orient2d(const Point2& a, const Point2& b, const Point2& c) {
  const double det_left = (a.x - c.x) * (b.y - c.y);
  const double det_right = (a.y - c.y) * (b.x - c.x);
  const double det = det_left - det_right;
  double det_sum;
  if (det_left > 0.0) {
    if (det_right <= 0.0) return det > 0.0 ? 1 : (det < 0.0 ? -1 : 0);
    det_sum = det_left + det_right;
  } else if (det_left < 0.0) {
    if (det_right >= 0.0) return det > 0.0 ? 1 : (det < 0.0 ? -1 : 0);
    det_sum = -det_left - det_right;
  } else {
    return det > 0.0 ? 1 : (det < 0.0 ? -1 : 0);
  }
  // Shewchuk's ccwerrboundA = (3 + 16 eps) eps with eps = 2^-53.
  constexpr double kEps = 1.1102230246251565e-16;
  constexpr double kErrBound = (3.0 + 16.0 * kEps) * kEps;
  if (det >= kErrBound * det_sum || -det >= kErrBound * det_sum) return det > 0.0 ? 1 : -1;
  return detail::orient2d_exact(a, b, c);
}

/// True when p lies in the closed triangle (a, b, c), which must be counter-clockwise.
inline bool in_closed_triangle(const Point2& a, const Point2& b, const Point2& c, const Point2& p) {
  return orient2d(a, b, p) >= 0 && orient2d(b, c, p) >= 0 && orient2d(c, a, p) >= 0;
}

/// True when segments (a, b) and (c, d) cross at a single point interior to both.
inline bool segments_cross_properly(const Point2& a, const Point2& b, const Point2& c,
                                    const Point2& d) {
  const int o1 = orient2d(a, b, c);
  const int o2 = orient2d(a, b, d);
  if (o1 == 0 || o2 == 0 || o1 == o2) return false;
  const int o3 = orient2d(c, d, a);
  const int o4 = orient2d(c, d, b);
  return o3 != 0 && o4 != 0 && o3 != o4;
}

}  // namespace metamorph
