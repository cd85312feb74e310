#include "open_meshes.h"

#include <cmath>
#include <numbers>
#include <vector>

#include "mesh/mesh_topology.h"

namespace metamorph::testing {

TriangleMesh with_boundary_ears(TriangleMesh disk, int ears) {
  const std::vector<int> loop = analyze_topology(disk).boundary_loops.at(0);
  const int n = static_cast<int>(loop.size());
  const int step = std::max(2, n / std::max(1, ears));  // never two ears on adjacent edges
  for (int e = 0, i = 0; e < ears && i + 1 < n; ++e, i += step) {
    const int a = loop[i], b = loop[i + 1];
    int third = -1;  // the face holding a -> b, to know which way is outward
    for (const Face& f : disk.faces)
      for (int k = 0; k < 3; ++k)
        if (f[k] == a && f[(k + 1) % 3] == b) third = f[(k + 2) % 3];
    const Vec3 mid = 0.5 * (disk.positions[a] + disk.positions[b]);
    const Vec3 along = (disk.positions[b] - disk.positions[a]).normalized();
    Vec3 out = mid - disk.positions[third];
    out -= out.dot(along) * along;
    const double length = (disk.positions[b] - disk.positions[a]).norm();
    disk.positions.push_back(mid + 0.5 * length * out.normalized());
    disk.faces.push_back({b, a, disk.num_vertices() - 1});
  }
  return disk;
}

TriangleMesh triangle_strip(int length) {
  TriangleMesh m;
  const double radius = length / std::numbers::pi;  // quads about 1 x 1
  for (int i = 0; i <= length; ++i) {
    const double angle = std::numbers::pi * i / length;
    const Vec3 p(radius * std::cos(angle), radius * std::sin(angle), 0.0);
    m.positions.push_back(p);                    // bottom: 2i
    m.positions.push_back(p + Vec3(0, 0, 1.0));  // top: 2i + 1
  }
  for (int i = 0; i < length; ++i) {
    const int b0 = 2 * i, t0 = 2 * i + 1, b1 = 2 * i + 2, t1 = 2 * i + 3;
    m.faces.push_back({b0, b1, t0});
    m.faces.push_back({b1, t1, t0});
  }
  return m;
}

TriangleMesh grid_disk(int n) {
  TriangleMesh m;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const double u = static_cast<double>(x) / (n - 1), v = static_cast<double>(y) / (n - 1);
      m.positions.push_back({u, v, 0.1 * std::sin(3.0 * u) * std::cos(2.0 * v)});
    }
  for (int y = 0; y + 1 < n; ++y)
    for (int x = 0; x + 1 < n; ++x) {
      const int a = y * n + x, b = a + 1, c = a + n, d = c + 1;
      m.faces.push_back({a, b, d});
      m.faces.push_back({a, d, c});
    }
  return m;
}

}  // namespace metamorph::testing
