#include "embedding/boundary_layout.h"

#include <algorithm>
#include <string>

#include "core/errors.h"
#include "embedding/disk_domain.h"
#include "mesh/mesh_topology.h"

namespace metamorph {

bool BoundaryLayout::on_closed_side(int v, int side) const {
  if (side_of[v] == side) return true;
  // A corner belongs to the side it starts and to the side that ends at it.
  const int c = corner_index_of[v];
  return c >= 0 && (c + corner_count() - 1) % corner_count() == side;
}

BoundaryLayout make_boundary_layout(const TriangleMesh& mesh, const std::vector<int>& loop,
                                    const std::vector<int>& corners) {
  const int n = static_cast<int>(loop.size());
  std::vector<int> position(mesh.num_vertices(), -1);
  for (int i = 0; i < n; ++i) position[loop[i]] = i;
  BoundaryLayout layout;
  layout.side_of.assign(mesh.num_vertices(), -1);
  layout.param_of.assign(mesh.num_vertices(), 0.0);
  layout.corner_index_of.assign(mesh.num_vertices(), -1);
  if (corners.empty() || position[corners[0]] < 0)
    throw InputError("corner vertex is not on the boundary loop");
  const int start = position[corners[0]];
  for (int i = 0; i < n; ++i) layout.loop.push_back(loop[(start + i) % n]);
  std::vector<int> corner_pos;
  for (int c : corners) {
    if (c < 0 || c >= mesh.num_vertices() || position[c] < 0)
      throw InputError("corner vertex " + std::to_string(c) + " is not on the boundary loop");
    corner_pos.push_back((position[c] - start + n) % n);
  }
  for (std::size_t i = 1; i < corner_pos.size(); ++i)
    if (corner_pos[i] <= corner_pos[i - 1])
      throw InputError("corners are not in the boundary loop's cyclic order (or repeat)");
  layout.corner_vertices = corners;
  const int k = static_cast<int>(corners.size());
  for (int c = 0; c < k; ++c) {
    const int begin = corner_pos[c];
    const int end = c + 1 < k ? corner_pos[c + 1] : n;  // loop index of the next corner
    std::vector<double> arc{0.0};
    for (int i = begin; i < end; ++i) {
      const Vec3& a = mesh.positions[layout.loop[i]];
      const Vec3& b = mesh.positions[layout.loop[(i + 1) % n]];
      arc.push_back(arc.back() + (b - a).norm());
    }
    const double total = arc.back();
    layout.corner_index_of[layout.loop[begin]] = c;
    layout.side_of[layout.loop[begin]] = c;
    layout.param_of[layout.loop[begin]] = 0.0;
    double previous = 0.0;
    for (int i = begin + 1; i < end; ++i) {
      double s = snap_side_param(arc[i - begin] / total);
      // Snapping must keep the order strict; 2^-38 apart is far below any real edge length.
      if (s <= previous) s = previous + kSideParamStep;
      if (s >= 1.0)
        throw InputError("boundary side " + std::to_string(c) + " is too short to parameterize");
      layout.side_of[layout.loop[i]] = c;
      layout.param_of[layout.loop[i]] = s;
      previous = s;
    }
  }
  return layout;
}

std::optional<std::array<int, 2>> find_dividing_edge(const TriangleMesh& mesh,
                                                     const BoundaryLayout& layout) {
  const int n = static_cast<int>(layout.loop.size());
  std::vector<int> position(mesh.num_vertices(), -1);
  for (int i = 0; i < n; ++i) position[layout.loop[i]] = i;
  for (const auto& [a, b] : unique_edges(mesh)) {
    if (!layout.is_boundary(a) || !layout.is_boundary(b)) continue;
    const int pa = position[a], pb = position[b];
    if ((pa + 1) % n == pb || (pb + 1) % n == pa) continue;  // a boundary edge
    for (int side = 0; side < layout.corner_count(); ++side)
      if (layout.on_closed_side(a, side) && layout.on_closed_side(b, side))
        return std::array<int, 2>{a, b};
  }
  return std::nullopt;
}

}  // namespace metamorph
