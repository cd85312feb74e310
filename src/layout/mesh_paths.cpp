#include "layout/mesh_paths.h"

#include <limits>

#include "core/errors.h"
#include "mesh/edge_path_search.h"
#include "mesh/mesh_topology.h"

namespace metamorph {

VertexRings::VertexRings(const TriangleMesh& mesh) {
  const VertexFaces vf = vertex_faces(mesh);
  const int n = mesh.num_vertices();
  offsets_.assign(n + 1, 0);
  neighbours_.reserve(vf.faces.size());
  faces_.reserve(vf.faces.size());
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
      faces_.push_back(vf.faces[vf.offsets[v] + static_cast<int>(j)]);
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

/// Dijkstra from `sources` along the mesh edges (3D lengths) into `search`.
void search_from(const TriangleMesh& mesh, const VertexRings& rings, std::span<const int> sources,
                 EdgePathSearch& search) {
  for (int s : sources) search.start(s);
  search.run(
      [&](int v) { return rings.ring(v); },
      [&](int v, int u, double d) { return d + (mesh.positions[u] - mesh.positions[v]).norm(); },
      kNoBound, kNeverStop);
}

}  // namespace

std::vector<double> edge_path_distances(const TriangleMesh& mesh, const VertexRings& rings,
                                        std::span<const int> sources) {
  EdgePathSearch search(mesh.num_vertices());
  search_from(mesh, rings, sources, search);
  return std::move(search.distances());
}

void lower_edge_path_distances(const TriangleMesh& mesh, const VertexRings& rings, int source,
                               std::vector<double>& distances) {
  EdgePathSearch search(std::move(distances));
  const int sources[1] = {source};
  search_from(mesh, rings, sources, search);
  distances = std::move(search.distances());
}

}  // namespace metamorph
