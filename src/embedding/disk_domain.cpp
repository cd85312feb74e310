#include "embedding/disk_domain.h"

#include <cmath>
#include <numbers>
#include <string>

#include "core/errors.h"

namespace metamorph {
namespace {
constexpr double kGridRadius = 4096.0;       // corners are integers in [-2^12, 2^12]
constexpr double kUnitScale = 1.0 / 4096.0;  // power of two: scaling is exact
}  // namespace

DiskDomain::DiskDomain(int corner_count) {
  if (corner_count < 3) throw InputError("a disk domain needs at least 3 corners");
  for (int i = 0; i < corner_count; ++i) {
    const double angle = 2.0 * std::numbers::pi * i / corner_count - std::numbers::pi / 2;
    const Point2 units{std::round(kGridRadius * std::cos(angle)),
                       std::round(kGridRadius * std::sin(angle))};
    corner_units_.push_back(units);
    corners_.push_back({units.x * kUnitScale, units.y * kUnitScale});
  }
  for (int i = 0; i < corner_count; ++i) {
    const Point2& a = corners_[i];
    const Point2& b = corners_[(i + 1) % corner_count];
    const Point2& c = corners_[(i + 2) % corner_count];
    if (orient2d(a, b, c) <= 0)
      throw InputError(std::to_string(corner_count) +
                       " corners are too many for an exact convex domain polygon");
  }
}

Point2 DiskDomain::point_on_side(int side, double s) const {
  const int k = corner_count();
  const Point2& a = corner_units_[side % k];
  const Point2& b = corner_units_[(side + 1) % k];
  // Each product s * (b - a) has at most 13 + 38 bits and the sum stays below 2^13 units at
  // 2^-38 resolution: 51 significant bits, so both operations are exact in double.
  return {(a.x + s * (b.x - a.x)) * kUnitScale, (a.y + s * (b.y - a.y)) * kUnitScale};
}

double snap_side_param(double fraction) {
  return std::round(fraction / kSideParamStep) * kSideParamStep;
}

}  // namespace metamorph
