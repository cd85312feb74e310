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
  UniformGrid grid_;
  // The indexed points and their indices in the grid's item order (cell after cell): a query
  // scans its cells' points contiguously instead of looking each one up in the caller's array
  // (those random reads were half of the 500k matching's nearest-point time).
  std::vector<Point2> cell_points_;
  std::vector<int> cell_ids_;
};

}  // namespace metamorph
