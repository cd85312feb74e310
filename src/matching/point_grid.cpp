#include "matching/point_grid.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace metamorph {

PointGrid::PointGrid(const std::vector<Point2>& points, const std::function<bool(int)>& include) {
  std::vector<int> ids;  ///< indexed points; grid items are positions in this list
  for (int i = 0; i < static_cast<int>(points.size()); ++i)
    if (include(i)) ids.push_back(i);
  grid_ = UniformGrid(static_cast<int>(ids.size()), ids.size() / 2,
                      [&](int item, Point2& lo, Point2& hi) { lo = hi = points[ids[item]]; });
  const std::span<const int> items = grid_.items();
  cell_points_.reserve(items.size());
  cell_ids_.reserve(items.size());
  for (int item : items) {
    cell_ids_.push_back(ids[item]);
    cell_points_.push_back(points[ids[item]]);
  }
}

int PointGrid::nearest(const Point2& q) const {
  if (cell_ids_.empty()) return -1;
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
        for (int k = grid_.bucket_begin(x, y), end = grid_.bucket_end(x, y); k < end; ++k) {
          const int i = cell_ids_[k];
          const double dx = cell_points_[k].x - q.x, dy = cell_points_[k].y - q.y;
          const double d2 = dx * dx + dy * dy;
          if (d2 < best_d2 || (d2 == best_d2 && i < best)) best_d2 = d2, best = i;
        }
      }
    }
  }
  return best;
}

}  // namespace metamorph
