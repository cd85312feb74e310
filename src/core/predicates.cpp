#include "core/predicates.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

namespace metamorph::detail {

int orient2d_exact(const Point2& a, const Point2& b, const Point2& c) {
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  const Kernel::Point_2 pa(a.x, a.y), pb(b.x, b.y), pc(c.x, c.y);
  switch (CGAL::orientation(pa, pb, pc)) {
    case CGAL::LEFT_TURN:
      return 1;
    case CGAL::RIGHT_TURN:
      return -1;
    default:
      return 0;
  }
}

}  // namespace metamorph::detail
