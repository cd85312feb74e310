#include "frames/triangle_quality.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace metamorph {

TriangleQuality measure_triangle_quality(const TriangleMesh& mesh) {
  TriangleQuality q;
  if (mesh.faces.empty()) return q;
  // Quantiles from a fine histogram (bins of 1/4096 of the aspect ratio's [0, 1] range) rather
  // than selection: a frame has up to millions of triangles and is measured on every write.
  constexpr int kBins = 4096;
  std::vector<int> histogram(kBins + 1, 0);
  double aspect_min = 1.0;
  // The smallest angle of a triangle is opposite its shortest edge and at most 60 degrees, so
  // tan = |u x v| / (u . v) with u . v > 0 orders triangles by it: one atan2 at the end.
  double tan_min = INFINITY;
  bool degenerate = false;
  const double equilateral = 36.0 / std::sqrt(3.0);
  for (const Face& f : mesh.faces) {
    const Vec3 p[3] = {mesh.positions[f[0]], mesh.positions[f[1]], mesh.positions[f[2]]};
    double length[3], perimeter = 0.0;
    for (int i = 0; i < 3; ++i) perimeter += length[i] = (p[(i + 2) % 3] - p[(i + 1) % 3]).norm();
    const int i = static_cast<int>(std::min_element(length, length + 3) - length);
    const Vec3 u = p[(i + 1) % 3] - p[i], v = p[(i + 2) % 3] - p[i];
    const double cross = u.cross(v).norm(), dot = u.dot(v);
    if (dot > 0.0)
      tan_min = std::min(tan_min, cross / dot);
    else
      degenerate = true;  // a zero-length edge (or worse): angle 0
    const double aspect =
        perimeter > 0.0 ? equilateral * 0.5 * cross / (perimeter * perimeter) : 0.0;
    aspect_min = std::min(aspect_min, aspect);
    ++histogram[std::clamp(static_cast<int>(aspect * kBins), 0, kBins)];
  }
  auto quantile = [&](double fraction) {
    const auto rank = static_cast<long long>(fraction * static_cast<double>(mesh.faces.size() - 1));
    long long seen = 0;
    for (int b = 0; b <= kBins; ++b)
      if ((seen += histogram[b]) > rank) return std::max(aspect_min, (b + 0.5) / kBins);
    return 1.0;
  };
  q.min_angle_degrees = degenerate ? 0.0 : std::atan(tan_min) * 180.0 / std::numbers::pi;
  q.aspect_min = aspect_min;
  q.aspect_p1 = quantile(0.01);
  q.aspect_p5 = quantile(0.05);
  q.aspect_median = quantile(0.5);
  return q;
}

}  // namespace metamorph
