#include "matching/point_grid.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace metamorph {

PointGrid::PointGrid(const std::vector<Point2>& points, const std::function<bool(int)>& include)
    : points_(points) {
  for (int i = 0; i < static_cast<int>(points.size()); ++i)
    if (include(i)) ids_.push_back(i);
  grid_ = UniformGrid(static_cast<int>(ids_.size()), ids_.size() / 2,
                      [&](int item, Point2& lo, Point2& hi) { lo = hi = points_[ids_[item]]; });
}

int PointGrid::nearest(const Point2& q) const {
  if (ids_.empty()) return -1;
  const int cx = grid_.cell_x(q.x), cy = grid_.cell_y(q.y);
  int best = -1;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (int ring = 0; ring <= std::max(grid_.nx(), grid_.ny()); ++ring) {
    // Points beyond this ring are at least (ring - 1) cells away: stop once that exceeds the best.
    const double reach = (ring - 1) * grid_.cell_size();
    if (best >= 0 && reach > 0 && reach * reach > best_d2) break;
    for (int y = cy - ring; y <= cy + ring; ++y) {
      if (y < 0 || y >= grid_.ny()) continue;
      for (int x = cx - ring; x <= cx + ring; ++x) {
        if (x < 0 || x >= grid_.nx() || std::max(std::abs(x - cx), std::abs(y - cy)) != ring)
          continue;
        for (int item : grid_.bucket(x, y)) {
          const int i = ids_[item];
          const double dx = points_[i].x - q.x, dy = points_[i].y - q.y;
          const double d2 = dx * dx + dy * dy;
          if (d2 < best_d2 || (d2 == best_d2 && i < best)) best_d2 = d2, best = i;
        }
      }
    }
  }
  return best;
}

}  // namespace metamorph
