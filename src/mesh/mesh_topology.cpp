#include "mesh/mesh_topology.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <optional>
#include <string>
#include <unordered_map>

#include "core/errors.h"
#include "core/predicates.h"

namespace metamorph {
namespace {

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(int n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(int a, int b) { parent[find(a)] = find(b); }
};

// A triangle has zero area in 3D exactly when its three projections onto the coordinate planes
// are all degenerate; deciding that with exact 2D orientation avoids tolerance guesses.
bool zero_area(const Vec3& a, const Vec3& b, const Vec3& c) {
  return orient2d({a.x(), a.y()}, {b.x(), b.y()}, {c.x(), c.y()}) == 0 &&
         orient2d({a.y(), a.z()}, {b.y(), b.z()}, {c.y(), c.z()}) == 0 &&
         orient2d({a.z(), a.x()}, {b.z(), b.x()}, {c.z(), c.x()}) == 0;
}

/// Directed edges bucketed by start vertex (counting sort), each bucket sorted: a -> b exists
/// iff b is in a's bucket. Much faster than sorting all packed keys of a large mesh.
struct OutgoingEdges {
  std::vector<int> offset;
  std::vector<int> end;

  explicit OutgoingEdges(const TriangleMesh& mesh) : offset(mesh.positions.size() + 1, 0) {
    for (const Face& f : mesh.faces)
      for (int v : f) ++offset[v + 1];
    std::partial_sum(offset.begin(), offset.end(), offset.begin());
    end.resize(offset.back());
    std::vector<int> fill(offset.begin(), offset.end() - 1);
    for (const Face& f : mesh.faces)
      for (int i = 0; i < 3; ++i) end[fill[f[i]]++] = f[(i + 1) % 3];
    for (std::size_t v = 0; v + 1 < offset.size(); ++v)
      std::sort(end.begin() + offset[v], end.begin() + offset[v + 1]);
  }
  bool contains(int a, int b) const {
    return std::binary_search(end.begin() + offset[a], end.begin() + offset[a + 1], b);
  }
};

std::vector<std::vector<int>> trace_boundary_loops(const TriangleMesh& mesh,
                                                   const OutgoingEdges& out) {
  // A directed edge a->b is on the boundary when b->a does not exist.
  std::unordered_map<int, int> next;  // boundary successor of each boundary vertex
  for (const Face& f : mesh.faces) {
    for (int i = 0; i < 3; ++i) {
      const int a = f[i], b = f[(i + 1) % 3];
      if (!out.contains(b, a)) next[a] = b;
    }
  }
  std::vector<int> starts;
  starts.reserve(next.size());
  for (const auto& [a, b] : next) starts.push_back(a);
  std::sort(starts.begin(), starts.end());
  std::vector<std::vector<int>> loops;
  std::unordered_map<int, bool> used;
  for (int s : starts) {
    if (used[s]) continue;
    std::vector<int> loop;
    int v = s;
    while (!used[v]) {
      used[v] = true;
      loop.push_back(v);
      v = next.at(v);
    }
    loops.push_back(std::move(loop));
  }
  return loops;
}

}  // namespace

VertexFaces vertex_faces(const TriangleMesh& mesh) {
  VertexFaces out;
  out.offsets.assign(mesh.positions.size() + 1, 0);
  for (const Face& f : mesh.faces)
    for (int v : f) ++out.offsets[v + 1];
  std::partial_sum(out.offsets.begin(), out.offsets.end(), out.offsets.begin());
  out.faces.resize(out.offsets.back());
  std::vector<int> fill(out.offsets.begin(), out.offsets.end() - 1);
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int v : mesh.faces[f]) out.faces[fill[v]++] = f;
  return out;
}

bool same_faces(std::vector<Face> a, std::vector<Face> b) {
  if (a.size() != b.size()) return false;
  auto canonical = [](std::vector<Face>& faces) {
    for (Face& f : faces) {
      const int m = static_cast<int>(std::min_element(f.begin(), f.end()) - f.begin());
      f = {f[m], f[(m + 1) % 3], f[(m + 2) % 3]};
    }
    std::sort(faces.begin(), faces.end());
  };
  canonical(a);
  canonical(b);
  return a == b;
}

bool same_mesh(const TriangleMesh& a, const TriangleMesh& b) {
  return a.positions == b.positions && same_faces(a.faces, b.faces);
}

std::vector<std::array<int, 2>> unique_edges(const TriangleMesh& mesh) {
  // Bucketed by the smaller end (counting sort), each small bucket sorted: the same order as
  // sorting all edges, in about linear time.
  const int n = mesh.num_vertices();
  std::vector<int> offset(n + 1, 0);
  for (const Face& f : mesh.faces)
    for (int i = 0; i < 3; ++i) ++offset[std::min(f[i], f[(i + 1) % 3]) + 1];
  std::partial_sum(offset.begin(), offset.end(), offset.begin());
  std::vector<int> other(offset.back());
  std::vector<int> fill(offset.begin(), offset.end() - 1);
  for (const Face& f : mesh.faces)
    for (int i = 0; i < 3; ++i) {
      const int a = f[i], b = f[(i + 1) % 3];
      other[fill[std::min(a, b)]++] = std::max(a, b);
    }
  std::vector<std::array<int, 2>> edges;
  edges.reserve(other.size() / 2 + 1);
  for (int a = 0; a < n; ++a) {
    const auto begin = other.begin() + offset[a], end = other.begin() + offset[a + 1];
    std::sort(begin, end);
    for (auto it = begin; it != end; ++it)
      if (it == begin || *it != *(it - 1)) edges.push_back({a, *it});
  }
  return edges;
}

std::vector<std::vector<int>> vertex_neighbours(const TriangleMesh& mesh) {
  std::vector<std::vector<int>> adj(mesh.num_vertices());
  for (const auto& [a, b] : unique_edges(mesh)) {
    adj[a].push_back(b);
    adj[b].push_back(a);
  }
  return adj;
}

MeshTopology analyze_topology(const TriangleMesh& mesh) {
  const OutgoingEdges out(mesh);
  MeshTopology topo;
  topo.vertices = mesh.num_vertices();
  topo.faces = mesh.num_faces();
  // Undirected edges: each a -> b with a < b, and each b -> a (a < b) whose twin is missing.
  int edges = 0;
  for (int a = 0; a < topo.vertices; ++a)
    for (int k = out.offset[a]; k < out.offset[a + 1]; ++k) {
      const int b = out.end[k];
      if (k > out.offset[a] && out.end[k - 1] == b) continue;  // repeated directed edge
      if (a < b || !out.contains(b, a)) ++edges;
    }
  topo.edges = edges;
  topo.euler_characteristic = topo.vertices - topo.edges + topo.faces;
  topo.boundary_loops = trace_boundary_loops(mesh, out);
  topo.genus = (2 - topo.euler_characteristic - static_cast<int>(topo.boundary_loops.size())) / 2;
  return topo;
}

namespace {

// Each check returns the first problem it finds; mesh_problem() runs them in an order where a
// later check may rely on what the earlier ones exclude (indices in range before edges).

std::optional<std::string> index_problem(const TriangleMesh& mesh) {
  const int nv = mesh.num_vertices();
  if (nv == 0) return std::string("the mesh has no vertices");
  if (mesh.faces.empty()) return std::string("the mesh has no faces");
  for (int v = 0; v < nv; ++v) {
    const Vec3& p = mesh.positions[v];
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z()))
      return std::string("vertex " + std::to_string(v) + " has a NaN or infinite coordinate");
  }
  std::vector<int> valence(nv, 0);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const Face& face = mesh.faces[f];
    for (int i = 0; i < 3; ++i) {
      if (face[i] < 0 || face[i] >= nv)
        return std::string("face " + std::to_string(f) + " refers to vertex " +
                           std::to_string(face[i]) + ", which does not exist");
      ++valence[face[i]];
    }
    if (face[0] == face[1] || face[1] == face[2] || face[0] == face[2])
      return std::string("face " + std::to_string(f) + " repeats a vertex (degenerate face)");
  }
  for (int v = 0; v < nv; ++v)
    if (valence[v] == 0)
      return std::string("vertex " + std::to_string(v) + " is isolated (in no face)");
  return std::nullopt;
}

std::optional<std::string> edge_problem(const TriangleMesh& mesh) {
  // Edges: each undirected edge in at most two faces, and then once in each direction.
  struct Half {
    std::uint64_t undirected;
    int from;
    int face;
  };
  std::vector<Half> halves;
  halves.reserve(mesh.faces.size() * 3);
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int i = 0; i < 3; ++i) {
      const int a = mesh.faces[f][i], b = mesh.faces[f][(i + 1) % 3];
      halves.push_back({undirected_edge_key(a, b), a, f});
    }
  std::sort(halves.begin(), halves.end(), [](const Half& x, const Half& y) {
    return x.undirected != y.undirected ? x.undirected < y.undirected : x.face < y.face;
  });
  for (std::size_t i = 0; i < halves.size();) {
    std::size_t j = i;
    while (j < halves.size() && halves[j].undirected == halves[i].undirected) ++j;
    // The message is built only on failure: this loop runs once per edge of every input.
    auto edge = [&] {
      const int a = static_cast<int>(halves[i].undirected >> 32);
      const int b = static_cast<int>(halves[i].undirected & 0xffffffffu);
      return "edge (" + std::to_string(a) + ", " + std::to_string(b) + ")";
    };
    if (j - i > 2) {
      // The commonest cause in real files is one triangle written twice: say so.
      auto corners = [&](int f) {
        Face c = mesh.faces[f];
        std::sort(c.begin(), c.end());
        return c;
      };
      const std::size_t end = std::min(j, i + 64);  // a hostile file may put millions here
      for (std::size_t x = i; x < end; ++x)
        for (std::size_t y = x + 1; y < end; ++y)
          if (corners(halves[x].face) == corners(halves[y].face))
            return std::string("faces " + std::to_string(halves[x].face) + " and " +
                               std::to_string(halves[y].face) +
                               " are the same triangle (a duplicate face)");
      return std::string("non-manifold " + edge() + " is shared by " + std::to_string(j - i) +
                         " faces");
    }
    if (j - i == 2 && halves[i].from == halves[i + 1].from) {
      if (halves[i].face == halves[i + 1].face)
        return std::string("face " + std::to_string(halves[i].face) + " is degenerate");
      return std::string("inconsistent orientation: faces " + std::to_string(halves[i].face) +
                         " and " + std::to_string(halves[i + 1].face) + " traverse " + edge() +
                         " in the same direction");
    }
    i = j;
  }
  return std::nullopt;
}

std::optional<std::string> fan_problem(const TriangleMesh& mesh) {
  const int nv = mesh.num_vertices();
  // Vertices: the faces around each vertex must form a single fan.
  const VertexFaces around = vertex_faces(mesh);
  const std::vector<int>& incident = around.faces;
  std::vector<int> comp;  // union-find over the faces around one vertex, reused
  for (int v = 0; v < nv; ++v) {
    const int begin = around.offsets[v], count = around.offsets[v + 1] - around.offsets[v];
    comp.resize(count);
    std::iota(comp.begin(), comp.end(), 0);
    auto find = [&](int x) {
      while (comp[x] != x) x = comp[x] = comp[comp[x]];
      return x;
    };
    for (int i = 0; i < count; ++i)
      for (int j = i + 1; j < count; ++j) {
        const Face& fi = mesh.faces[incident[begin + i]];
        const Face& fj = mesh.faces[incident[begin + j]];
        for (int x : fi)
          if (x != v && (x == fj[0] || x == fj[1] || x == fj[2])) comp[find(i)] = find(j);
      }
    int fans = 0;
    for (int i = 0; i < count; ++i) fans += find(i) == i;
    if (fans > 1)
      return std::string("non-manifold vertex " + std::to_string(v) + " joins " +
                         std::to_string(fans) + " separate fans of faces");
  }
  return std::nullopt;
}

std::optional<std::string> zero_area_problem(const TriangleMesh& mesh) {
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const Face& face = mesh.faces[f];
    if (zero_area(mesh.positions[face[0]], mesh.positions[face[1]], mesh.positions[face[2]]))
      return std::string("face " + std::to_string(f) + " has zero area");
  }
  return std::nullopt;
}

std::optional<std::string> component_problem(const TriangleMesh& mesh) {
  const int nv = mesh.num_vertices();
  UnionFind components(nv);
  for (const Face& f : mesh.faces) {
    components.unite(f[0], f[1]);
    components.unite(f[1], f[2]);
  }
  int count = 0;
  for (int v = 0; v < nv; ++v) count += components.find(v) == v;
  if (count > 1)
    return std::string("the mesh has " + std::to_string(count) +
                       " connected components; metamorph needs exactly one");
  return std::nullopt;
}

}  // namespace

std::optional<std::string> mesh_problem(const TriangleMesh& mesh) {
  for (auto check :
       {index_problem, edge_problem, fan_problem, zero_area_problem, component_problem})
    if (std::optional<std::string> problem = check(mesh)) return problem;
  return std::nullopt;
}

MeshTopology validate_mesh(const TriangleMesh& mesh, const std::filesystem::path& file) {
  if (const std::optional<std::string> problem = mesh_problem(mesh))
    throw InputError(file, *problem);
  return analyze_topology(mesh);
}

int split_edge_at_midpoint(TriangleMesh& mesh, int f, int g, int p, int q) {
  auto third = [&](int face) {
    for (int w : mesh.faces[face])
      if (w != p && w != q) return w;
    throw InternalError("edge split: a face does not hold the edge");
  };
  const int x = third(f), y = third(g);
  const int w = mesh.num_vertices();
  mesh.positions.push_back(0.5 * (mesh.positions[p] + mesh.positions[q]));
  mesh.faces[f] = {p, w, x};
  mesh.faces[g] = {q, w, y};
  mesh.faces.push_back({w, q, x});
  mesh.faces.push_back({w, p, y});
  return w;
}

double signed_volume(const TriangleMesh& mesh) {
  double volume = 0.0;
  for (const Face& f : mesh.faces)
    volume += mesh.positions[f[0]].dot(mesh.positions[f[1]].cross(mesh.positions[f[2]]));
  return volume / 6.0;
}

}  // namespace metamorph
