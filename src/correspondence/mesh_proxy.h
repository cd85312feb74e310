#pragma once
// A simplified stand-in of a mesh for the spectral correspondence: a few thousand vertices
// carry the shape's intrinsic geometry (the low Laplace-Beltrami eigenfunctions are smooth), so
// every spectral step runs on the proxy and its results are carried to the full mesh through
// two nearest-point maps.

#include <vector>

#include "mesh/triangle_mesh.h"

namespace metamorph {

struct ProxyOptions {
  /// Vertices of the proxy (meshes at most this size are used as they are). 2500 resolves
  /// ears, hooves and noses of the shared models while the eigenproblem stays well under 0.1 s.
  int vertices = 2500;
};

struct MeshProxy {
  TriangleMesh mesh;         ///< the simplified mesh (same orientation as the input)
  std::vector<int> of_full;  ///< per full vertex: its nearest proxy vertex
  std::vector<int> full_of;  ///< per proxy vertex: its nearest full vertex
};

/// Quadric edge collapse (meshoptimizer's simplifier: Garland-Heckbert error quadrics with
/// topology kept) down to about options.vertices vertices, unused vertices dropped.
/// \pre mesh valid (closed or a disk)
MeshProxy make_proxy(const TriangleMesh& mesh, const ProxyOptions& options = {});

/// Nearest of `points` to each of `queries` (a kd-tree, point_index.h, built for this call).
std::vector<int> nearest_points(const std::vector<Vec3>& points, const std::vector<Vec3>& queries);

/// The `k` nearest of `points` to each query, nearest first: k entries per query, flattened
/// (fewer points than k: the missing entries repeat the last found).
/// \pre points not empty, k >= 1
std::vector<int> nearest_points(const std::vector<Vec3>& points, const std::vector<Vec3>& queries,
                                int k);

}  // namespace metamorph
