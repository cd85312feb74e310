#include "evaluation/intersection_census.h"

#include <cmath>
#include <numbers>
#include <unordered_map>

namespace metamorph {
namespace {

Vec3 face_normal(const std::vector<Vec3>& p, const Face& f) {
  return (p[f[1]] - p[f[0]]).cross(p[f[2]] - p[f[0]]);
}

/// Per face: is it at a fold (a neighbour across an edge whose normal is more than the option's
/// angle away)? Degenerate faces (zero normal) count as no fold.
std::vector<char> fold_faces(const TriangleMesh& mesh, double fold_degrees) {
  const double cos_limit = std::cos(fold_degrees * std::numbers::pi / 180.0);
  std::unordered_map<std::uint64_t, int> first_face;
  std::vector<char> fold(mesh.faces.size(), 0);
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int c = 0; c < 3; ++c) {
      const std::uint64_t key = undirected_edge_key(mesh.faces[f][c], mesh.faces[f][(c + 1) % 3]);
      const auto [it, inserted] = first_face.try_emplace(key, f);
      if (inserted) continue;
      const Vec3 a = face_normal(mesh.positions, mesh.faces[it->second]);
      const Vec3 b = face_normal(mesh.positions, mesh.faces[f]);
      const double na = a.norm(), nb = b.norm();
      if (na > 0.0 && nb > 0.0 && a.dot(b) < cos_limit * na * nb) fold[f] = fold[it->second] = 1;
    }
  return fold;
}

/// Per face: is it more than a right angle from its expected normal?
std::vector<char> turned_faces(const TriangleMesh& mesh, const std::vector<Vec3>& expected) {
  std::vector<char> turned(mesh.faces.size(), 0);
  for (int f = 0; f < mesh.num_faces(); ++f)
    turned[f] = face_normal(mesh.positions, mesh.faces[f]).dot(expected[f]) < 0.0;
  return turned;
}

/// Edges between the nearest vertices of faces a and b, searched up to `limit` (limit + 1 when
/// farther). Breadth first from a's corners over the vertex graph.
int edge_distance(const std::vector<std::vector<int>>& neighbours, const Face& a, const Face& b,
                  int limit, std::vector<int>& depth, std::vector<int>& touched) {
  std::vector<int> queue(a.begin(), a.end());
  for (int v : a) depth[v] = 0, touched.push_back(v);
  int found = limit + 1;
  for (std::size_t head = 0; head < queue.size() && found > limit; ++head) {
    const int v = queue[head];
    if (v == b[0] || v == b[1] || v == b[2]) found = depth[v];
    if (depth[v] == limit) continue;
    for (int w : neighbours[v])
      if (depth[w] < 0) depth[w] = depth[v] + 1, touched.push_back(w), queue.push_back(w);
  }
  for (int v : touched) depth[v] = -1;
  touched.clear();
  return found;
}

}  // namespace

IntersectionCensus census_intersections(const TriangleMesh& mesh,
                                        const std::vector<std::array<int, 2>>& pairs,
                                        const std::vector<Vec3>& expected,
                                        const IntersectionCensusOptions& options) {
  IntersectionCensus out;
  out.pairs = static_cast<long long>(pairs.size());
  const std::vector<char> fold = fold_faces(mesh, options.fold_degrees);
  const std::vector<char> turned = turned_faces(mesh, expected);
  for (std::size_t f = 0; f < fold.size(); ++f)
    out.fold_triangles += fold[f], out.turned_triangles += turned[f];
  std::vector<std::vector<int>> neighbours(mesh.positions.size());
  for (const Face& f : mesh.faces)  // both ways, so boundary edges are walked too
    for (int c = 0; c < 3; ++c)
      neighbours[f[c]].push_back(f[(c + 1) % 3]), neighbours[f[(c + 1) % 3]].push_back(f[c]);
  std::vector<int> depth(mesh.positions.size(), -1), touched;
  for (const auto& [a, b] : pairs) {
    const int d = edge_distance(neighbours, mesh.faces[a], mesh.faces[b], options.distant_edges,
                                depth, touched);
    out.near += d <= options.near_edges;
    out.distant += d > options.distant_edges;
    out.at_fold += fold[a] || fold[b];
    out.turned_over += turned[a] || turned[b];
  }
  return out;
}

}  // namespace metamorph
