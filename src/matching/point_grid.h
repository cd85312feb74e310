#pragma once
// Nearest-neighbour queries among 2D points (vertex matching), on a UniformGrid.

#include <functional>
#include <vector>

#include "core/predicates.h"
#include "core/uniform_grid.h"

namespace metamorph {

class PointGrid {
 public:
  /// Indexes `points[i]` for every i with include(i).
  PointGrid(const std::vector<Point2>& points, const std::function<bool(int)>& include);
  /// Nearest indexed point to q (ties: smaller index), or -1 when the grid is empty.
  int nearest(const Point2& q) const;

 private:
  const std::vector<Point2>& points_;
  std::vector<int> ids_;  ///< indexed points; grid items are positions in this list
  UniformGrid grid_;
};

}  // namespace metamorph
