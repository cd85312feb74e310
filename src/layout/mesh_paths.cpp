#include "layout/mesh_paths.h"

#include <limits>
#include <queue>

#include "core/errors.h"
#include "mesh/mesh_topology.h"

namespace metamorph {

VertexRings::VertexRings(const TriangleMesh& mesh) {
  const VertexFaces vf = vertex_faces(mesh);
  const int n = mesh.num_vertices();
  offsets_.assign(n + 1, 0);
  neighbours_.reserve(vf.faces.size());
  std::vector<int> after, before;  // per face around v: the ring step before -> after
  for (int v = 0; v < n; ++v) {
    offsets_[v] = static_cast<int>(neighbours_.size());
    before.clear();
    after.clear();
    for (int i = vf.offsets[v]; i < vf.offsets[v + 1]; ++i) {
      const Face& f = mesh.faces[vf.faces[i]];
      const int c = f[0] == v ? 0 : (f[1] == v ? 1 : 2);
      before.push_back(f[(c + 1) % 3]);
      after.push_back(f[(c + 2) % 3]);
    }
    const std::size_t degree = before.size();
    if (degree == 0) throw InternalError("VertexRings: isolated vertex");
    int current = before[0];
    for (std::size_t step = 0; step < degree; ++step) {
      neighbours_.push_back(current);
      std::size_t j = 0;
      while (j < degree && before[j] != current) ++j;
      if (j == degree) throw InternalError("VertexRings: the mesh is not closed around a vertex");
      current = after[j];
    }
    if (current != before[0]) throw InternalError("VertexRings: a vertex ring does not close");
  }
  offsets_[n] = static_cast<int>(neighbours_.size());
}

int VertexRings::position_in_ring(int v, int u) const {
  const std::span<const int> r = ring(v);
  for (std::size_t i = 0; i < r.size(); ++i)
    if (r[i] == u) return static_cast<int>(i);
  return -1;
}

namespace {

void relax_from(const TriangleMesh& mesh, const VertexRings& rings, std::span<const int> sources,
                std::vector<double>& dist) {
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  for (int s : sources) {
    dist[s] = 0.0;
    queue.push({0.0, s});
  }
  while (!queue.empty()) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (d > dist[v]) continue;
    for (int u : rings.ring(v)) {
      const double du = d + (mesh.positions[u] - mesh.positions[v]).norm();
      if (du < dist[u]) {
        dist[u] = du;
        queue.push({du, u});
      }
    }
  }
}

}  // namespace

std::vector<double> edge_path_distances(const TriangleMesh& mesh, const VertexRings& rings,
                                        std::span<const int> sources) {
  std::vector<double> dist(mesh.num_vertices(), std::numeric_limits<double>::infinity());
  relax_from(mesh, rings, sources, dist);
  return dist;
}

void lower_edge_path_distances(const TriangleMesh& mesh, const VertexRings& rings, int source,
                               std::vector<double>& distances) {
  const int sources[1] = {source};
  relax_from(mesh, rings, sources, distances);
}

}  // namespace metamorph
