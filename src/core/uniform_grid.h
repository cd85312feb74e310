#pragma once
// A uniform grid of square cells over a 2D box with one bucket of item ids per cell (compressed
// rows). Vertex matching buckets points for nearest-neighbour search; the surface maps bucket
// triangles for point location.

#include <algorithm>
#include <cmath>
#include <functional>
#include <span>
#include <vector>

#include "core/predicates.h"

namespace metamorph {

class UniformGrid {
 public:
  /// Bounds of item i (a point: lo == hi).
  using ItemBounds = std::function<void(int item, Point2& lo, Point2& hi)>;

  UniformGrid() = default;
  /// Buckets `items` items into about `cells` cells over the union of their bounds.
  UniformGrid(int items, std::size_t cells, const ItemBounds& bounds) {
    Point2 lo{0, 0}, hi{0, 0};
    bool first = true;
    for (int i = 0; i < items; ++i) {
      Point2 a, b;
      bounds(i, a, b);
      if (first) lo = a, hi = b, first = false;
      lo = {std::min(lo.x, a.x), std::min(lo.y, a.y)};
      hi = {std::max(hi.x, b.x), std::max(hi.y, b.y)};
    }
    min_ = lo;
    const double extent = std::max({hi.x - lo.x, hi.y - lo.y, 1e-12});
    const int per_side = std::max(
        1, static_cast<int>(std::sqrt(static_cast<double>(std::max<std::size_t>(cells, 1)))));
    cell_size_ = extent / per_side * (1.0 + 1e-9);
    nx_ = std::max(1, static_cast<int>((hi.x - lo.x) / cell_size_) + 1);
    ny_ = std::max(1, static_cast<int>((hi.y - lo.y) / cell_size_) + 1);
    start_.assign(static_cast<std::size_t>(nx_) * ny_ + 1, 0);
    for (int pass = 0; pass < 2; ++pass) {
      std::vector<int> fill;
      if (pass == 1) {
        for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
        items_.resize(start_.back());
        fill.assign(start_.begin(), start_.end() - 1);
      }
      for (int i = 0; i < items; ++i) {
        Point2 a, b;
        bounds(i, a, b);
        for (int y = cell_y(a.y); y <= cell_y(b.y); ++y)
          for (int x = cell_x(a.x); x <= cell_x(b.x); ++x) {
            if (pass == 0)
              ++start_[index(x, y) + 1];
            else
              items_[fill[index(x, y)]++] = i;
          }
      }
    }
  }

  int nx() const { return nx_; }
  int ny() const { return ny_; }
  double cell_size() const { return cell_size_; }
  int cell_x(double x) const { return cell_of((x - min_.x) / cell_size_, nx_); }
  int cell_y(double y) const { return cell_of((y - min_.y) / cell_size_, ny_); }
  int index(int x, int y) const { return y * nx_ + x; }
  /// Items whose bounds touch cell (x, y).
  std::span<const int> bucket(int x, int y) const {
    const int c = index(x, y);
    return {items_.data() + start_[c], static_cast<std::size_t>(start_[c + 1] - start_[c])};
  }
  bool empty() const { return items_.empty(); }
  /// Every cell's items, cell after cell: bucket(x, y) is items()[bucket_begin(x, y), ...), so
  /// a caller can keep per-item data in the same order and scan it contiguously.
  std::span<const int> items() const { return items_; }
  int bucket_begin(int x, int y) const { return start_[index(x, y)]; }
  int bucket_end(int x, int y) const { return start_[index(x, y) + 1]; }

 private:
  /// Clamped before the conversion: a query far outside the box (or NaN) would overflow int,
  /// which is undefined (x86 makes it INT_MIN, the wrong end of the row).
  static int cell_of(double cells, int count) {
    if (!(cells > 0)) return 0;
    if (cells >= count - 1) return count - 1;
    return static_cast<int>(cells);
  }

  Point2 min_;
  double cell_size_ = 1.0;
  int nx_ = 1, ny_ = 1;
  std::vector<int> start_{0, 0};
  std::vector<int> items_;
};

}  // namespace metamorph
