#include "priority/priority_calculation.h"

#include <algorithm>
#include <numeric>
#include <unordered_map>

#include "mesh/mesh_topology.h"

namespace metamorph {
namespace {

double cotangent(const Vec3& a, const Vec3& b) {
  const double s = a.cross(b).norm();
  return s > 0.0 ? a.dot(b) / s : 0.0;
}

}  // namespace

std::vector<double> vertex_feature_measure(const TriangleMesh& mesh) {
  const int nv = mesh.num_vertices();
  std::vector<Vec3> laplacian(nv, Vec3::Zero());
  std::vector<double> ring_area(nv, 0.0);
  for (const Face& f : mesh.faces) {
    const Vec3 &p0 = mesh.positions[f[0]], &p1 = mesh.positions[f[1]], &p2 = mesh.positions[f[2]];
    const double area = 0.5 * (p1 - p0).cross(p2 - p0).norm();
    for (int i = 0; i < 3; ++i) {
      const int a = f[i], b = f[(i + 1) % 3], c = f[(i + 2) % 3];
      ring_area[a] += area;
      // The angle at a weighs the opposite edge (b, c).
      const double w = 0.5 * cotangent(mesh.positions[b] - mesh.positions[a],
                                       mesh.positions[c] - mesh.positions[a]);
      laplacian[b] += w * (mesh.positions[c] - mesh.positions[b]);
      laplacian[c] += w * (mesh.positions[b] - mesh.positions[c]);
    }
  }
  std::vector<double> measure(nv, 0.0);
  for (int v = 0; v < nv; ++v) {
    const double barycentric_area = ring_area[v] / 3.0;
    if (barycentric_area <= 0.0) continue;
    const double mean_curvature = laplacian[v].norm() / (2.0 * barycentric_area);
    measure[v] = mean_curvature * ring_area[v];
  }
  return measure;
}

std::vector<double> edge_feature_measure(const TriangleMesh& mesh,
                                         const std::vector<std::array<int, 2>>& edges) {
  // The two faces of an edge (a, b) are among the few faces around a.
  const VertexFaces around = vertex_faces(mesh);
  auto faces_of_edge = [&](int a, int b) {
    std::array<int, 2> found{-1, -1};
    int count = 0;
    for (int i = around.offsets[a]; i < around.offsets[a + 1] && count < 2; ++i) {
      const Face& t = mesh.faces[around.faces[i]];
      if (t[0] == b || t[1] == b || t[2] == b) found[count++] = around.faces[i];
    }
    return found;
  };
  auto normal_and_area = [&](int f, Vec3& n) {
    const Face& t = mesh.faces[f];
    const Vec3 c = (mesh.positions[t[1]] - mesh.positions[t[0]])
                       .cross(mesh.positions[t[2]] - mesh.positions[t[0]]);
    const double len = c.norm();
    n = len > 0 ? Vec3(c / len) : Vec3::Zero();
    return 0.5 * len;
  };
  std::vector<double> measure(edges.size(), 0.0);
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const std::array<int, 2> two = faces_of_edge(edges[e][0], edges[e][1]);
    if (two[1] < 0) continue;
    Vec3 n1, n2;
    const double a1 = normal_and_area(two[0], n1);
    const double a2 = normal_and_area(two[1], n2);
    measure[e] = (n1 - n2).norm() * (a1 + a2);
  }
  return measure;
}

std::vector<double> normalized_priorities(const std::vector<double>& measure,
                                          const std::vector<int>& ids, bool ascending) {
  std::vector<int> order(ids.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int x, int y) {
    const double mx = measure[ids[x]], my = measure[ids[y]];
    return ascending ? mx < my : mx > my;
  });
  std::vector<double> priority(ids.size(), 1.0);
  const double n = static_cast<double>(ids.size());
  for (std::size_t r = 0; r < order.size(); ++r)
    priority[order[r]] = static_cast<double>(r + 1) / n;
  return priority;
}

}  // namespace metamorph
