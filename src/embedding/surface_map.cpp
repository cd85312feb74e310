#include "embedding/surface_map.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/errors.h"

namespace metamorph {

SurfaceMap::SurfaceMap(const TriangleMesh& mesh, const std::vector<Point2>& domain)
    : mesh_(mesh), domain_(domain) {
  grid_ = UniformGrid(mesh.num_faces(), mesh.faces.size(), [&](int t, Point2& lo, Point2& hi) {
    const Face& f = mesh.faces[t];
    lo = hi = domain[f[0]];
    for (int v : f) {
      lo = {std::min(lo.x, domain[v].x), std::min(lo.y, domain[v].y)};
      hi = {std::max(hi.x, domain[v].x), std::max(hi.y, domain[v].y)};
    }
  });
}

Vec3 SurfaceMap::evaluate(const Point2& q) const {
  for (int t : grid_.bucket(grid_.cell_x(q.x), grid_.cell_y(q.y))) {
    const Face& f = mesh_.faces[t];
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
