#include "matching/point_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace metamorph {

PointGrid::PointGrid(const std::vector<Point2>& points, const std::function<bool(int)>& include)
    : points_(points) {
  std::vector<int> ids;
  double max_x = -std::numeric_limits<double>::infinity(), max_y = max_x;
  min_x_ = min_y_ = std::numeric_limits<double>::infinity();
  for (int i = 0; i < static_cast<int>(points.size()); ++i) {
    if (!include(i)) continue;
    ids.push_back(i);
    min_x_ = std::min(min_x_, points[i].x);
    min_y_ = std::min(min_y_, points[i].y);
    max_x = std::max(max_x, points[i].x);
    max_y = std::max(max_y, points[i].y);
  }
  if (ids.empty()) {
    cell_start_.assign(2, 0);
    return;
  }
  const double extent = std::max({max_x - min_x_, max_y - min_y_, 1e-12});
  const int per_side =
      std::max(1, static_cast<int>(std::sqrt(static_cast<double>(ids.size()) / 2.0)));
  cell_size_ = extent / per_side * (1.0 + 1e-9);
  nx_ = std::max(1, static_cast<int>((max_x - min_x_) / cell_size_) + 1);
  ny_ = std::max(1, static_cast<int>((max_y - min_y_) / cell_size_) + 1);
  cell_start_.assign(static_cast<std::size_t>(nx_) * ny_ + 1, 0);
  for (int i : ids) ++cell_start_[cell_y(points[i].y) * nx_ + cell_x(points[i].x) + 1];
  for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
  items_.resize(ids.size());
  std::vector<int> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (int i : ids) items_[fill[cell_y(points[i].y) * nx_ + cell_x(points[i].x)]++] = i;
}

int PointGrid::cell_x(double x) const {
  return std::clamp(static_cast<int>((x - min_x_) / cell_size_), 0, nx_ - 1);
}
int PointGrid::cell_y(double y) const {
  return std::clamp(static_cast<int>((y - min_y_) / cell_size_), 0, ny_ - 1);
}

int PointGrid::nearest(const Point2& q) const {
  if (items_.empty()) return -1;
  const int cx = cell_x(q.x), cy = cell_y(q.y);
  int best = -1;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (int ring = 0; ring <= std::max(nx_, ny_); ++ring) {
    // Every point outside this ring is at least (ring - 1) cells away... stop once beyond best.
    const double reach = (ring - 1) * cell_size_;
    if (best >= 0 && reach > 0 && reach * reach > best_d2) break;
    for (int y = cy - ring; y <= cy + ring; ++y) {
      if (y < 0 || y >= ny_) continue;
      for (int x = cx - ring; x <= cx + ring; ++x) {
        if (x < 0 || x >= nx_) continue;
        if (std::max(std::abs(x - cx), std::abs(y - cy)) != ring) continue;
        const int c = y * nx_ + x;
        for (int k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
          const int i = items_[k];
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
