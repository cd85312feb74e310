#pragma once
// A uniform grid over 2D points for nearest-neighbour queries (vertex matching).

#include <functional>
#include <vector>

#include "core/predicates.h"

namespace metamorph {

class PointGrid {
 public:
  /// Indexes `points[i]` for every i with include(i).
  PointGrid(const std::vector<Point2>& points, const std::function<bool(int)>& include);
  /// Nearest indexed point to q (ties: smaller index), or -1 when the grid is empty.
  int nearest(const Point2& q) const;

 private:
  int cell_x(double x) const;
  int cell_y(double y) const;

  const std::vector<Point2>& points_;
  double min_x_ = 0, min_y_ = 0, cell_size_ = 1;
  int nx_ = 1, ny_ = 1;
  std::vector<int> cell_start_;
  std::vector<int> items_;
};

}  // namespace metamorph
