#include "layout/cut_mesh.h"

#include <algorithm>
#include <numeric>
#include <unordered_map>
#include <unordered_set>

#include "mesh/mesh_topology.h"

namespace metamorph {
namespace {

int find_root(std::vector<int>& parent, int x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

}  // namespace

HalfEdges::HalfEdges(const std::vector<Face>& faces, int vertices) : offsets_(vertices + 1, 0) {
  for (const Face& f : faces)
    for (int v : f) ++offsets_[v + 1];
  for (int v = 0; v < vertices; ++v) offsets_[v + 1] += offsets_[v];
  heads_.resize(offsets_[vertices]);
  corners_.resize(offsets_[vertices]);
  std::vector<int> next(offsets_.begin(), offsets_.end() - 1);
  for (int f = 0; f < static_cast<int>(faces.size()); ++f)
    for (int i = 0; i < 3; ++i) {
      const int k = next[faces[f][i]]++;
      heads_[k] = faces[f][(i + 1) % 3];
      corners_[k] = 3 * f + i;
    }
}

std::vector<char> boundary_vertices(const TriangleMesh& m, const HalfEdges& he) {
  std::vector<char> boundary(m.num_vertices(), 0);
  for (const Face& f : m.faces)
    for (int i = 0; i < 3; ++i)
      if (!he.contains(f[(i + 1) % 3], f[i])) boundary[f[i]] = boundary[f[(i + 1) % 3]] = 1;
  return boundary;
}

CutMesh uncut(const TriangleMesh& mesh) {
  CutMesh c{mesh, std::vector<int>(mesh.num_vertices())};
  std::iota(c.original.begin(), c.original.end(), 0);
  return c;
}

CutMesh cut_open(const CutMesh& in, const std::vector<std::array<int, 2>>& edges) {
  const TriangleMesh& m = in.mesh;
  std::unordered_set<std::uint64_t> cut;
  for (const auto& [a, b] : edges) cut.insert(undirected_edge_key(a, b));
  const HalfEdges he = half_edges(m);
  // Face corners around a vertex stay one vertex where they meet across an uncut edge.
  std::vector<int> parent(3 * m.faces.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto unite = [&](int x, int y) { parent[find_root(parent, x)] = find_root(parent, y); };
  for (int f = 0; f < m.num_faces(); ++f)
    for (int i = 0; i < 3; ++i) {
      const int a = m.faces[f][i], b = m.faces[f][(i + 1) % 3];
      if (a > b || cut.count(undirected_edge_key(a, b))) continue;
      const int twin = he.find(b, a);
      if (twin < 0) continue;
      const int g = twin / 3, j = twin % 3;   // g holds b -> a at corner j
      unite(3 * f + i, 3 * g + (j + 1) % 3);  // the corners at a
      unite(3 * f + (i + 1) % 3, 3 * g + j);  // the corners at b
    }
  CutMesh out;
  std::vector<int> id(parent.size(), -1);
  out.mesh.faces.resize(m.faces.size());
  for (int f = 0; f < m.num_faces(); ++f)
    for (int i = 0; i < 3; ++i) {
      const int r = find_root(parent, 3 * f + i);
      if (id[r] < 0) {
        id[r] = out.mesh.num_vertices();
        out.mesh.positions.push_back(m.positions[m.faces[f][i]]);
        out.original.push_back(in.original[m.faces[f][i]]);
      }
      out.mesh.faces[f][i] = id[r];
    }
  return out;
}

int split_edges(TriangleMesh& mesh, std::vector<std::array<int, 2>> edges) {
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  int count = 0;
  const HalfEdges he = half_edges(mesh);           // of the mesh before the splits
  std::unordered_map<std::uint64_t, int> changed;  // half-edges the splits moved (-1: gone)
  auto corner_of = [&](int a, int b) {
    const auto it = changed.find(directed_edge_key(a, b));
    return it != changed.end() ? it->second : he.find(a, b);
  };
  for (const auto& [p, q] : edges) {
    const int f = corner_of(p, q), g = corner_of(q, p);
    if (f < 0 || g < 0) continue;
    const int ff = f / 3, gf = g / 3;
    const int r = mesh.faces[ff][(f % 3 + 2) % 3];  // the third vertex of p -> q's face
    const int m = split_edge_at_midpoint(mesh, ff, gf, p, q);
    // Not exactly on the edge: 2 % of the way into p q r (still on the surface), so no triangle
    // of the morph through p, q and the new vertex is ever flat.
    mesh.positions[m] += 0.02 * (mesh.positions[r] - mesh.positions[m]);
    changed[directed_edge_key(p, q)] = changed[directed_edge_key(q, p)] = -1;
    for (int face : {ff, gf, mesh.num_faces() - 2, mesh.num_faces() - 1})
      for (int i = 0; i < 3; ++i)
        changed[directed_edge_key(mesh.faces[face][i], mesh.faces[face][(i + 1) % 3])] =
            3 * face + i;
    ++count;
  }
  return count;
}

CutMesh cut_along(const TriangleMesh& mesh, const std::vector<std::vector<int>>& paths) {
  std::vector<std::array<int, 2>> edges;
  for (const auto& path : paths)
    for (std::size_t i = 0; i + 1 < path.size(); ++i) edges.push_back({path[i], path[i + 1]});
  return cut_open(uncut(mesh), edges);
}

std::vector<std::array<int, 2>> boundary_chords(const CutMesh& cut, int base, int rings) {
  const HalfEdges he = half_edges(cut.mesh);
  const std::vector<char> boundary = boundary_vertices(cut.mesh, he);
  std::vector<int> hops(cut.mesh.num_vertices(), base < 0 ? 0 : rings + 1);
  if (base >= 0) {
    const auto adj = vertex_neighbours(cut.mesh);
    std::vector<int> queue;
    for (int v = 0; v < cut.mesh.num_vertices(); ++v)
      if (cut.original[v] == base) hops[v] = 0, queue.push_back(v);
    for (std::size_t q = 0; q < queue.size(); ++q)
      for (int w : adj[queue[q]])
        if (hops[w] > hops[queue[q]] + 1) hops[w] = hops[queue[q]] + 1, queue.push_back(w);
  }
  std::vector<std::array<int, 2>> out;
  for (const auto& [a, b] : unique_edges(cut.mesh))
    if (boundary[a] && boundary[b] && std::min(hops[a], hops[b]) <= rings && he.contains(a, b) &&
        he.contains(b, a))
      out.push_back({cut.original[a], cut.original[b]});
  return out;
}

}  // namespace metamorph
