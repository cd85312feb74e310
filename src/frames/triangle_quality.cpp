#include "frames/triangle_quality.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace metamorph {

TriangleQuality measure_triangle_quality(const TriangleMesh& mesh) {
  TriangleQuality q;
  if (mesh.faces.empty()) return q;
  std::vector<double> aspect;
  aspect.reserve(mesh.faces.size());
  double smallest = std::numbers::pi;
  const double equilateral = 36.0 / std::sqrt(3.0);
  for (const Face& f : mesh.faces) {
    const Vec3 p[3] = {mesh.positions[f[0]], mesh.positions[f[1]], mesh.positions[f[2]]};
    double length[3], perimeter = 0.0;
    for (int i = 0; i < 3; ++i) perimeter += length[i] = (p[(i + 2) % 3] - p[(i + 1) % 3]).norm();
    // The smallest angle is opposite the shortest edge; atan2 of |u x v| and u.v is accurate
    // for tiny angles, where acos of the cosine is not.
    const int i = static_cast<int>(std::min_element(length, length + 3) - length);
    const Vec3 u = p[(i + 1) % 3] - p[i], v = p[(i + 2) % 3] - p[i];
    smallest = std::min(smallest, std::atan2(u.cross(v).norm(), u.dot(v)));
    const double area = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm();
    aspect.push_back(perimeter > 0.0 ? equilateral * area / (perimeter * perimeter) : 0.0);
  }
  auto quantile = [&](double fraction) {
    const auto k = static_cast<std::size_t>(fraction * static_cast<double>(aspect.size() - 1));
    std::nth_element(aspect.begin(), aspect.begin() + static_cast<std::ptrdiff_t>(k), aspect.end());
    return aspect[k];
  };
  q.min_angle_degrees = smallest * 180.0 / std::numbers::pi;
  q.aspect_min = *std::min_element(aspect.begin(), aspect.end());
  q.aspect_p1 = quantile(0.01);
  q.aspect_p5 = quantile(0.05);
  q.aspect_median = quantile(0.5);
  return q;
}

}  // namespace metamorph
