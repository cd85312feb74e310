#include "ground_truth/symmetrize.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <unordered_map>
#include <vector>

#include "core/errors.h"
#include "embedding/principal_frame.h"
#include "ground_truth/surface_projection.h"
#include "mesh/mesh_topology.h"

namespace metamorph::ground_truth {
namespace {

/// The positive half: kept vertices, cut vertices on the plane (distance exactly 0), triangles.
struct Half {
  std::vector<Vec3> positions;
  std::vector<double> distance;  ///< to the plane; 0 for vertices on the cut
  std::vector<Face> faces;
};

Half positive_half(const TriangleMesh& mesh, const Reflection& plane) {
  Half half;
  std::vector<double> d(mesh.positions.size()), raw(mesh.positions.size());
  Vec3 lo = mesh.positions.front(), hi = lo;
  for (const Vec3& p : mesh.positions) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const double snap = 1e-9 * (hi - lo).norm();
  for (std::size_t v = 0; v < d.size(); ++v) {
    d[v] = raw[v] = (mesh.positions[v] - plane.point).dot(plane.normal);
    if (std::abs(d[v]) < snap) d[v] = 0.0;  // on the plane: shared by both halves
  }
  std::vector<int> kept(mesh.positions.size(), -1);
  std::unordered_map<std::uint64_t, int> cut;  // edge -> vertex on the plane
  const auto add = [&](const Vec3& p, double dist) {
    half.positions.push_back(p);
    half.distance.push_back(dist);
    return static_cast<int>(half.positions.size()) - 1;
  };
  const auto vertex = [&](int v) {
    if (kept[v] < 0)
      kept[v] = add(
          d[v] == 0.0 ? Vec3(mesh.positions[v] - raw[v] * plane.normal) : mesh.positions[v], d[v]);
    return kept[v];
  };
  const auto crossing = [&](int a, int b) {
    const auto [it, inserted] = cut.try_emplace(undirected_edge_key(a, b), -1);
    if (inserted) {
      const double t = d[a] / (d[a] - d[b]);
      Vec3 p = mesh.positions[a] + t * (mesh.positions[b] - mesh.positions[a]);
      p -= (p - plane.point).dot(plane.normal) * plane.normal;  // exactly on the plane
      it->second = add(p, 0.0);
    }
    return it->second;
  };
  for (const Face& f : mesh.faces) {
    // Only faces with a vertex strictly on the positive side contribute (a face touching the plane
    // from the negative side adds nothing, and no unused vertex).
    if (d[f[0]] <= 0.0 && d[f[1]] <= 0.0 && d[f[2]] <= 0.0) continue;
    std::vector<int> polygon;
    for (int k = 0; k < 3; ++k) {
      const int a = f[k], b = f[(k + 1) % 3];
      if (d[a] >= 0.0) polygon.push_back(vertex(a));
      if ((d[a] > 0.0 && d[b] < 0.0) || (d[a] < 0.0 && d[b] > 0.0))
        polygon.push_back(crossing(a, b));
    }
    for (std::size_t k = 1; k + 1 < polygon.size(); ++k)
      half.faces.push_back({polygon[0], polygon[k], polygon[k + 1]});
  }
  return half;
}

int find_root(std::vector<int>& parent, int v) {
  while (parent[v] != v) v = parent[v] = parent[parent[v]];
  return v;
}

/// The half's largest connected piece (by faces), vertices renumbered: a tail or an ear tip that
/// crosses the plane leaves a separate small piece on the kept side, which is dropped.
Half largest_piece(const Half& half) {
  std::vector<int> parent(half.positions.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (const Face& f : half.faces)
    for (int k = 1; k < 3; ++k) parent[find_root(parent, f[k])] = find_root(parent, f[0]);
  std::vector<int> size(parent.size(), 0);
  for (const Face& f : half.faces) ++size[find_root(parent, f[0])];
  const int root = static_cast<int>(std::max_element(size.begin(), size.end()) - size.begin());
  Half out;
  std::vector<int> index(parent.size(), -1);
  for (const Face& f : half.faces) {
    if (find_root(parent, f[0]) != root) continue;
    Face g{};
    for (int k = 0; k < 3; ++k) {
      if (index[f[k]] < 0) {
        index[f[k]] = static_cast<int>(out.positions.size());
        out.positions.push_back(half.positions[f[k]]);
        out.distance.push_back(half.distance[f[k]]);
      }
      g[k] = index[f[k]];
    }
    out.faces.push_back(g);
  }
  return out;
}

/// Mean distance of the reflected vertices to the surface.
double mirror_error(const TriangleMesh& mesh, const SurfaceProjector& projector,
                    const Reflection& plane) {
  double sum = 0.0;
  for (const Vec3& p : mesh.positions) {
    const Vec3 q = plane.apply(p);
    sum += (projector.closest(q).position - q).norm();
  }
  return sum / mesh.num_vertices();
}

}  // namespace

Reflection best_mirror_plane(const TriangleMesh& mesh) {
  const PrincipalFrame frame = principal_frame(mesh);
  const SurfaceProjector projector(mesh);
  Reflection best;
  double best_error = std::numeric_limits<double>::infinity();
  for (int axis = 0; axis < 3; ++axis) {
    const Reflection plane{frame.center, frame.axes.row(axis).transpose().normalized()};
    const double error = mirror_error(mesh, projector, plane);
    if (error < best_error) best = plane, best_error = error;
  }
  return best;
}

TriangleMesh symmetrized(const TriangleMesh& mesh, const Reflection& plane) {
  const Half half = largest_piece(positive_half(mesh, plane));
  TriangleMesh out;
  out.positions = half.positions;
  std::vector<int> mirror(half.positions.size());
  for (std::size_t v = 0; v < half.positions.size(); ++v) {
    if (half.distance[v] == 0.0) {
      mirror[v] = static_cast<int>(v);
    } else {
      mirror[v] = out.num_vertices();
      out.positions.push_back(plane.apply(half.positions[v]));
    }
  }
  out.faces = half.faces;
  for (const Face& f : half.faces) out.faces.push_back({mirror[f[0]], mirror[f[2]], mirror[f[1]]});
  // Every kept or cut vertex belongs to a kept polygon (a face with a vertex strictly on the
  // positive side keeps at least a triangle), so there are no unused vertices.
  const MeshTopology topology = validate_mesh(out, "symmetrized mesh");
  if (topology.genus != 0 || !topology.boundary_loops.empty())
    throw InputError(
        "symmetrize: the plane cuts the shape into a surface that is not one closed "
        "genus-0 manifold (genus " +
        std::to_string(topology.genus) + ", " + std::to_string(topology.boundary_loops.size()) +
        " boundary loops)");
  return out;
}

}  // namespace metamorph::ground_truth
