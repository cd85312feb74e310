#include "correspondence/map_orientation.h"

namespace metamorph {

double flipped_fraction(const TriangleMesh& source, const TriangleMesh& target,
                        const std::vector<int>& map) {
  std::vector<Vec3> normal(target.num_vertices(), Vec3::Zero());
  for (const Face& f : target.faces) {
    const Vec3 n = (target.positions[f[1]] - target.positions[f[0]])
                       .cross(target.positions[f[2]] - target.positions[f[0]]);
    for (int v : f) normal[v] += n;
  }
  int flipped = 0, counted = 0;
  for (const Face& f : source.faces) {
    const int a = map[f[0]], b = map[f[1]], c = map[f[2]];
    if (a == b || b == c || a == c) continue;
    const Vec3& pa = target.positions[a];
    const Vec3 image = (target.positions[b] - pa).cross(target.positions[c] - pa);
    ++counted;
    if (image.dot(normal[a] + normal[b] + normal[c]) < 0.0) ++flipped;
  }
  return counted == 0 ? 0.5 : static_cast<double>(flipped) / counted;
}

}  // namespace metamorph
