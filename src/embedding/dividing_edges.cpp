#include "embedding/dividing_edges.h"

#include <unordered_map>
#include <vector>

#include "mesh/mesh_topology.h"

namespace metamorph {
namespace {

bool on_one_side(const BoundaryLayout& layout, int a, int b) {
  for (int side = 0; side < layout.corner_count(); ++side)
    if (layout.on_closed_side(a, side) && layout.on_closed_side(b, side)) return true;
  return false;
}

}  // namespace

int split_dividing_edges(TriangleMesh& mesh, BoundaryLayout& layout) {
  const int n = static_cast<int>(layout.loop.size());
  std::vector<int> position(mesh.num_vertices(), -1);
  for (int i = 0; i < n; ++i) position[layout.loop[i]] = i;
  auto is_boundary_edge = [&](int a, int b) {
    return (position[a] + 1) % n == position[b] || (position[b] + 1) % n == position[a];
  };
  // Only half-edges between two boundary vertices can be dividing, and a split only moves such
  // half-edges of its own two faces, so a map of those stays small and exact.
  std::unordered_map<std::uint64_t, int> face_of;
  std::vector<std::array<int, 2>> dividing;
  auto register_face = [&](int f) {
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.faces[f][k], b = mesh.faces[f][(k + 1) % 3];
      if (position[a] >= 0 && position[b] >= 0) face_of[directed_edge_key(a, b)] = f;
    }
  };
  for (int f = 0; f < mesh.num_faces(); ++f) {
    register_face(f);
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.faces[f][k], b = mesh.faces[f][(k + 1) % 3];
      if (a < b && position[a] >= 0 && position[b] >= 0 && !is_boundary_edge(a, b) &&
          on_one_side(layout, a, b))
        dividing.push_back({a, b});
    }
  }
  for (const auto& [p, q] : dividing) {
    const int f = face_of.at(directed_edge_key(p, q)), g = face_of.at(directed_edge_key(q, p));
    face_of.erase(directed_edge_key(p, q));
    face_of.erase(directed_edge_key(q, p));
    split_edge_at_midpoint(mesh, f, g, p, q);
    position.push_back(-1);  // the Steiner vertex is interior
    for (int h : {f, g, mesh.num_faces() - 2, mesh.num_faces() - 1}) register_face(h);
  }
  layout.side_of.resize(mesh.num_vertices(), -1);
  layout.param_of.resize(mesh.num_vertices(), 0.0);
  layout.corner_index_of.resize(mesh.num_vertices(), -1);
  return static_cast<int>(dividing.size());
}

}  // namespace metamorph

namespace metamorph {

std::optional<DomainPocket> find_domain_pocket(const TriangleMesh& mesh,
                                               const BoundaryLayout& layout, int max_between) {
  const int n = static_cast<int>(layout.loop.size());
  std::vector<int> position(mesh.num_vertices(), -1);
  for (int i = 0; i < n; ++i) position[layout.loop[i]] = i;
  std::optional<DomainPocket> deepest;
  int widest = max_between;
  for (const auto& [a, b] : unique_edges(mesh)) {
    if (position[a] < 0 || position[b] < 0) continue;
    for (int side = 0; side < layout.corner_count(); ++side) {
      if (!layout.on_closed_side(a, side) || !layout.on_closed_side(b, side)) continue;
      const int start = position[layout.corner_vertices[side]];
      const int ia = (position[a] - start + n) % n, ib = (position[b] - start + n) % n;
      const int between = std::abs(ia - ib) - 1;  // 0 for a boundary edge
      if (between > widest)
        widest = between, deepest = DomainPocket{side, layout.loop[(start + (ia + ib) / 2) % n]};
    }
  }
  return deepest;
}

}  // namespace metamorph
