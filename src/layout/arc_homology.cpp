#include "layout/arc_homology.h"

#include <array>
#include <numeric>
#include <utility>

#include "core/errors.h"
#include "mesh/mesh_topology.h"

namespace metamorph {
namespace {

int find(std::vector<int>& parent, int x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

// The capped surface: one apex per boundary loop (vertex n + l), a cone face per boundary edge.
std::vector<Face> cap_boundary_loops(const TriangleMesh& surface, const MeshTopology& topology,
                                     std::vector<int>& loop_of) {
  loop_of.assign(surface.num_vertices(), -1);
  std::vector<Face> faces = surface.faces;
  const int n = surface.num_vertices();
  for (int l = 0; l < static_cast<int>(topology.boundary_loops.size()); ++l) {
    const auto& loop = topology.boundary_loops[l];
    for (std::size_t i = 0; i < loop.size(); ++i) {
      loop_of[loop[i]] = l;
      faces.push_back({loop[(i + 1) % loop.size()], loop[i], n + l});
    }
  }
  return faces;
}

struct ArcGraph {
  std::vector<std::array<int, 2>> faces_of;                // by edge id
  std::vector<std::vector<std::pair<int, int>>> adjacent;  // by vertex: (neighbour, edge)
};

// Every undirected edge gets an id (from its corner a -> b with a < b) and its two faces.
ArcGraph number_edges(const std::vector<Face>& faces, int total, const HalfEdges& he,
                      std::vector<int>& edge_of_corner) {
  ArcGraph g;
  edge_of_corner.assign(3 * faces.size(), -1);
  for (int f = 0; f < static_cast<int>(faces.size()); ++f)
    for (int i = 0; i < 3; ++i)
      if (faces[f][i] < faces[f][(i + 1) % 3]) {
        edge_of_corner[3 * f + i] = static_cast<int>(g.faces_of.size());
        g.faces_of.push_back({f, -1});
      }
  g.adjacent.resize(total);
  for (int f = 0; f < static_cast<int>(faces.size()); ++f)
    for (int i = 0; i < 3; ++i) {
      const int a = faces[f][i], b = faces[f][(i + 1) % 3];
      if (a < b) continue;
      const int twin = he.find(b, a);
      if (twin < 0) throw InternalError("ArcHomology: the capped surface is not closed");
      const int e = edge_of_corner[twin];
      edge_of_corner[3 * f + i] = e;
      g.faces_of[e][1] = f;
      g.adjacent[a].push_back({b, e});
      g.adjacent[b].push_back({a, e});
    }
  return g;
}

// A primal spanning tree (breadth first from vertex 0): 1 for its edges.
std::vector<char> primal_tree(const ArcGraph& g) {
  std::vector<char> in_tree_vertex(g.adjacent.size(), 0), tree_edge(g.faces_of.size(), 0);
  std::vector<int> queue{0};
  in_tree_vertex[0] = 1;
  for (std::size_t q = 0; q < queue.size(); ++q)
    for (const auto& [w, e] : g.adjacent[queue[q]])
      if (!in_tree_vertex[w]) {
        in_tree_vertex[w] = 1;
        tree_edge[e] = 1;
        queue.push_back(w);
      }
  return tree_edge;
}

// A dual spanning tree of the edges not in the primal tree, rooted at face 0, and the edges
// left over (2g of them on a closed surface of genus g): each closes one dual cycle.
struct DualTree {
  std::vector<int> up, depth, up_edge;  // by face
  std::vector<int> leftover;
};

DualTree dual_tree(const ArcGraph& g, const std::vector<char>& tree_edge, int face_count) {
  std::vector<int> parent(face_count);
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<std::vector<std::pair<int, int>>> dual(face_count);
  DualTree t;
  for (int e = 0; e < static_cast<int>(g.faces_of.size()); ++e) {
    if (tree_edge[e]) continue;
    const auto [f0, f1] = g.faces_of[e];
    const int x = find(parent, f0), y = find(parent, f1);
    if (x == y) {
      t.leftover.push_back(e);
      continue;
    }
    parent[x] = y;
    dual[f0].push_back({f1, e});
    dual[f1].push_back({f0, e});
  }
  t.up.assign(face_count, -1);
  t.depth.assign(face_count, -1);
  t.up_edge.assign(face_count, -1);
  std::vector<int> order{0};
  t.depth[0] = 0;
  for (std::size_t q = 0; q < order.size(); ++q)
    for (const auto& [h, e] : dual[order[q]])
      if (t.depth[h] < 0) {
        t.depth[h] = t.depth[order[q]] + 1;
        t.up[h] = order[q];
        t.up_edge[h] = e;
        order.push_back(h);
      }
  return t;
}

}  // namespace

ArcHomology::ArcHomology(const TriangleMesh& surface) : vertices_(surface.num_vertices()) {
  const MeshTopology topology = analyze_topology(surface);
  if (topology.genus > 32) throw InternalError("ArcHomology needs a surface of genus <= 32");
  const std::vector<Face> faces = cap_boundary_loops(surface, topology, loop_of_);
  const int total = surface.num_vertices() + static_cast<int>(topology.boundary_loops.size());
  half_edges_.emplace(faces, total);
  const ArcGraph graph = number_edges(faces, total, *half_edges_, edge_of_corner_);
  const DualTree tree = dual_tree(graph, primal_tree(graph), static_cast<int>(faces.size()));
  // Bit j of an edge's mask: whether the edge is on the dual cycle that leftover edge j closes.
  mask_.assign(graph.faces_of.size(), 0);
  for (std::size_t j = 0; j < tree.leftover.size() && j < 64; ++j) {
    const std::uint64_t bit = std::uint64_t{1} << j;
    mask_[tree.leftover[j]] ^= bit;
    auto [f, g] = graph.faces_of[tree.leftover[j]];
    while (f != g) {
      if (tree.depth[f] < tree.depth[g]) std::swap(f, g);
      mask_[tree.up_edge[f]] ^= bit;
      f = tree.up[f];
    }
  }
}

std::uint64_t ArcHomology::edge_mask(int a, int b) const {
  const int corner = half_edges_->find(a, b);
  return corner < 0 ? 0 : mask_[edge_of_corner_[corner]];
}

bool ArcHomology::non_separating(int from, int to, std::uint64_t mask) const {
  if (loop_of_[from] < 0 && loop_of_[to] < 0) return mask != 0;  // a closed curve
  if (loop_of_[from] != loop_of_[to]) return true;
  // Close the arc through the cap of its loop: from -> apex -> to.
  const int apex = vertices_ + loop_of_[from];
  return (mask ^ edge_mask(from, apex) ^ edge_mask(apex, to)) != 0;
}

}  // namespace metamorph
