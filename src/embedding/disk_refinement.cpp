#include "embedding/disk_refinement.h"

#include <algorithm>
#include <cmath>

#include "core/errors.h"
#include "embedding/dividing_edges.h"

namespace metamorph {
namespace {

struct WorkingDisk {
  TriangleMesh mesh;
  std::vector<int> loop;  ///< the boundary loop, grown by boundary Steiner vertices
  int boundary_steiner = 0;
};

/// Splits the boundary edge loop[i] -> loop[i + 1] at its midpoint (one face becomes two).
int split_boundary_edge(WorkingDisk& disk, int i) {
  const int n = static_cast<int>(disk.loop.size());
  const int a = disk.loop[i], b = disk.loop[(i + 1) % n];
  for (Face& f : disk.mesh.faces)
    for (int k = 0; k < 3; ++k)
      if (f[k] == a && f[(k + 1) % 3] == b) {
        const int c = f[(k + 2) % 3], w = disk.mesh.num_vertices();
        disk.mesh.positions.push_back(0.5 * (disk.mesh.positions[a] + disk.mesh.positions[b]));
        f = {a, w, c};
        disk.mesh.faces.push_back({w, b, c});
        disk.loop.insert(disk.loop.begin() + i + 1, w);
        ++disk.boundary_steiner;
        return w;
      }
  throw InternalError("boundary edge split: no face holds the boundary edge");
}

/// The vertex of `y` strictly inside `side` whose parameter is closest to `param`; when the
/// side is a single edge, that edge is split and its midpoint is the partner.
int partner_on_side(WorkingDisk& y, const BoundaryLayout& yl, int side, double param) {
  int partner = -1;
  double best = 2.0;
  for (int v : yl.loop)
    if (yl.side_of[v] == side && yl.corner_index_of[v] < 0 &&
        std::abs(yl.param_of[v] - param) < best)
      best = std::abs(yl.param_of[v] - param), partner = v;
  if (partner >= 0) return partner;
  const int start = yl.corner_vertices[side];
  const int i = static_cast<int>(std::find(y.loop.begin(), y.loop.end(), start) - y.loop.begin());
  return split_boundary_edge(y, i);
}

}  // namespace

RefinedDiskPair refine_disk_pair(const DiskCornerInput& source, const DiskCornerInput& target,
                                 DiskCorners corners) {
  WorkingDisk disks[2] = {{*source.mesh, source.topology->boundary_loops.at(0)},
                          {*target.mesh, target.topology->boundary_loops.at(0)}};
  RefinedDiskPair out;
  for (int round = 0;; ++round) {
    if (round > 256)
      throw InputError(source.file, "cannot lay out the boundary on a convex domain");
    std::vector<int> sc, tc;
    for (const VertexPair& p : corners.corners) sc.push_back(p.source), tc.push_back(p.target);
    corners.source_layout = make_boundary_layout(disks[0].mesh, disks[0].loop, sc);
    corners.target_layout = make_boundary_layout(disks[1].mesh, disks[1].loop, tc);
    bool added = false;
    for (int which = 0; which < 2 && !added; ++which) {
      const TriangleMesh& xm = disks[which].mesh;
      const BoundaryLayout& xl = which == 0 ? corners.source_layout : corners.target_layout;
      const BoundaryLayout& yl = which == 0 ? corners.target_layout : corners.source_layout;
      const std::optional<DomainPocket> pocket = find_domain_pocket(xm, xl);
      if (!pocket) continue;
      const int partner =
          partner_on_side(disks[1 - which], yl, pocket->side, xl.param_of[pocket->middle]);
      const VertexPair pair =
          which == 0 ? VertexPair{pocket->middle, partner} : VertexPair{partner, pocket->middle};
      corners.corners.insert(corners.corners.begin() + pocket->side + 1, pair);
      ++out.added_corners;
      added = true;
    }
    if (added) continue;
    out.source_mesh = std::move(disks[0].mesh);
    out.target_mesh = std::move(disks[1].mesh);
    out.source_steiner_vertices =
        disks[0].boundary_steiner + split_dividing_edges(out.source_mesh, corners.source_layout);
    out.target_steiner_vertices =
        disks[1].boundary_steiner + split_dividing_edges(out.target_mesh, corners.target_layout);
    out.corners = std::move(corners);
    return out;
  }
}

}  // namespace metamorph
