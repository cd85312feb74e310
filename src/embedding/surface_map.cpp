#include "embedding/surface_map.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/errors.h"

namespace metamorph {

SurfaceMap::SurfaceMap(const TriangleMesh& mesh, const std::vector<Point2>& domain)
    : mesh_(mesh), domain_(domain) {
  double max_x = -std::numeric_limits<double>::infinity(), max_y = max_x;
  min_x_ = min_y_ = std::numeric_limits<double>::infinity();
  for (const Point2& p : domain) {
    min_x_ = std::min(min_x_, p.x);
    min_y_ = std::min(min_y_, p.y);
    max_x = std::max(max_x, p.x);
    max_y = std::max(max_y, p.y);
  }
  const double extent = std::max({max_x - min_x_, max_y - min_y_, 1e-12});
  const int per_side =
      std::max(1, static_cast<int>(std::sqrt(static_cast<double>(mesh.faces.size()))));
  cell_size_ = extent / per_side * (1.0 + 1e-9);
  nx_ = std::max(1, static_cast<int>((max_x - min_x_) / cell_size_) + 1);
  ny_ = std::max(1, static_cast<int>((max_y - min_y_) / cell_size_) + 1);
  auto cell_range = [&](const Face& f, int& x0, int& x1, int& y0, int& y1) {
    double lx = domain[f[0]].x, hx = lx, ly = domain[f[0]].y, hy = ly;
    for (int v : f) {
      lx = std::min(lx, domain[v].x), hx = std::max(hx, domain[v].x);
      ly = std::min(ly, domain[v].y), hy = std::max(hy, domain[v].y);
    }
    x0 = std::clamp(static_cast<int>((lx - min_x_) / cell_size_), 0, nx_ - 1);
    x1 = std::clamp(static_cast<int>((hx - min_x_) / cell_size_), 0, nx_ - 1);
    y0 = std::clamp(static_cast<int>((ly - min_y_) / cell_size_), 0, ny_ - 1);
    y1 = std::clamp(static_cast<int>((hy - min_y_) / cell_size_), 0, ny_ - 1);
  };
  cell_start_.assign(static_cast<std::size_t>(nx_) * ny_ + 1, 0);
  for (const Face& f : mesh.faces) {
    int x0, x1, y0, y1;
    cell_range(f, x0, x1, y0, y1);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) ++cell_start_[y * nx_ + x + 1];
  }
  for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
  items_.resize(cell_start_.back());
  std::vector<int> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (int t = 0; t < mesh.num_faces(); ++t) {
    int x0, x1, y0, y1;
    cell_range(mesh.faces[t], x0, x1, y0, y1);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) items_[fill[y * nx_ + x]++] = t;
  }
}

Vec3 SurfaceMap::evaluate(const Point2& q) const {
  const int cx = std::clamp(static_cast<int>((q.x - min_x_) / cell_size_), 0, nx_ - 1);
  const int cy = std::clamp(static_cast<int>((q.y - min_y_) / cell_size_), 0, ny_ - 1);
  const int c = cy * nx_ + cx;
  for (int k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
    const Face& f = mesh_.faces[items_[k]];
    const Point2 &a = domain_[f[0]], &b = domain_[f[1]], &p = domain_[f[2]];
    if (!in_closed_triangle(a, b, p, q)) continue;
    for (int i = 0; i < 3; ++i)
      if (domain_[f[i]] == q) return mesh_.positions[f[i]];
    // Barycentric coordinates from sub-triangle areas (double; exactness is not needed here).
    const double area = (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
    const double wa = ((b.x - q.x) * (p.y - q.y) - (b.y - q.y) * (p.x - q.x)) / area;
    const double wb = ((p.x - q.x) * (a.y - q.y) - (p.y - q.y) * (a.x - q.x)) / area;
    const double wc = 1.0 - wa - wb;
    return wa * mesh_.positions[f[0]] + wb * mesh_.positions[f[1]] + wc * mesh_.positions[f[2]];
  }
  throw InternalError("surface map: domain point outside the embedding");
}

}  // namespace metamorph
