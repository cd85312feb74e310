#include "correspondence/mesh_proxy.h"

#include <meshoptimizer.h>

#include <algorithm>

#include "mesh/point_index.h"

namespace metamorph {

std::vector<int> nearest_points(const std::vector<Vec3>& points, const std::vector<Vec3>& queries,
                                int k) {
  return PointIndex(points).nearest(queries, k);
}

std::vector<int> nearest_points(const std::vector<Vec3>& points, const std::vector<Vec3>& queries) {
  return PointIndex(points).nearest(queries);
}

MeshProxy make_proxy(const TriangleMesh& mesh, const ProxyOptions& options) {
  MeshProxy proxy;
  const int n = mesh.num_vertices();
  if (n <= options.vertices) {
    proxy.mesh = mesh;
    proxy.of_full.resize(n);
    for (int v = 0; v < n; ++v) proxy.of_full[v] = v;
    proxy.full_of = proxy.of_full;
    return proxy;
  }
  // meshoptimizer works in floats, relative to the bounding box: centre and scale first so
  // that float precision is the same for any placement of the input.
  Vec3 lo = mesh.positions[0], hi = lo;
  for (const Vec3& p : mesh.positions) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const Vec3 centre = 0.5 * (lo + hi);
  const double scale = std::max(1e-300, (hi - lo).maxCoeff());
  std::vector<float> xyz;
  xyz.reserve(3 * n);
  for (const Vec3& p : mesh.positions)
    for (int c = 0; c < 3; ++c) xyz.push_back(static_cast<float>((p[c] - centre[c]) / scale));
  std::vector<unsigned> indices;
  indices.reserve(3 * mesh.faces.size());
  for (const Face& f : mesh.faces)
    for (int v : f) indices.push_back(static_cast<unsigned>(v));
  // A closed genus-0 mesh has about twice as many faces as vertices; one with many holes has
  // fewer (meshoptimizer asserts that the target is no more than it has).
  const std::size_t target_indices =
      std::min(indices.size(), 3 * 2 * static_cast<std::size_t>(options.vertices));
  std::vector<unsigned> simplified(indices.size());
  const std::size_t count = meshopt_simplify(
      simplified.data(), indices.data(), indices.size(), xyz.data(), n, 3 * sizeof(float),
      target_indices, /*target_error=*/1.0f, meshopt_SimplifyLockBorder, nullptr);
  std::vector<int> proxy_of(n, -1);
  for (std::size_t i = 0; i + 2 < count; i += 3) {
    Face f{};
    for (int c = 0; c < 3; ++c) {
      const int v = static_cast<int>(simplified[i + c]);
      if (proxy_of[v] < 0) {
        proxy_of[v] = proxy.mesh.num_vertices();
        proxy.full_of.push_back(v);
        proxy.mesh.positions.push_back(mesh.positions[v]);
      }
      f[c] = proxy_of[v];
    }
    proxy.mesh.faces.push_back(f);
  }
  // Proxy vertices are full vertices (the simplifier collapses onto endpoints), so full_of is
  // exact; the way back is the nearest proxy vertex.
  proxy.of_full = nearest_points(proxy.mesh.positions, mesh.positions);
  return proxy;
}

}  // namespace metamorph
