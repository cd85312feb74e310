#pragma once
// The common 2D domain of a disk patch pair: a strictly convex polygon with one vertex per
// corner. Its vertices are integers times 2^-12 and side parameters are multiples of 2^-38, so
// every point computed on a side is exactly collinear with the side's corners (no rounding), and
// exact orientation tests see boundary points as exactly on the boundary.

#include <vector>

#include "core/predicates.h"

namespace metamorph {

/// Resolution of side parameters: every parameter is a multiple of this.
inline constexpr double kSideParamStep = 1.0 / 274877906944.0;  // 2^-38

class DiskDomain {
 public:
  /// A polygon approximating the unit circle with `corner_count` vertices, counter-clockwise.
  /// \pre corner_count >= 3
  /// \throw InputError when so many corners cannot form a strictly convex exact polygon.
  explicit DiskDomain(int corner_count);

  int corner_count() const { return static_cast<int>(corners_.size()); }
  const Point2& corner(int i) const { return corners_[i]; }

  /// Point at parameter s in [0, 1] along side i (from corner i to corner i+1), exactly.
  /// \pre s is a multiple of kSideParamStep
  Point2 point_on_side(int side, double s) const;

 private:
  std::vector<Point2> corners_;       // in domain units
  std::vector<Point2> corner_units_;  // the same in integer grid units
};

/// Snaps a fraction in [0, 1] to the parameter grid.
double snap_side_param(double fraction);

}  // namespace metamorph
