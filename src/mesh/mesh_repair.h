#pragma once
// `--repair`: cleans what users' files often carry before the mesh is validated — vertices
// written once per face (STL and some OBJ exporters), faces repeating a vertex, the same
// triangle twice, unused vertices, faces turned against their neighbours, zero-area faces and
// tiny extra components — with CGAL's Polygon Mesh Processing (the soup repairs, orientation,
// degenerate-face removal, connected components, hole filling) rather than by hand. Each
// repair that changed something is reported, so the user knows what was morphed. Nothing else
// is touched: a mesh without these faults comes out identical. Small holes are a fault only
// relative to the other mesh (a scan with a pinhole against a closed model), so they are
// filled by a separate call that knows how many boundary loops to keep.

#include <string>
#include <vector>

#include "mesh/triangle_mesh.h"

namespace metamorph {

struct RepairOptions {
  /// Extra connected components are dropped only when together they hold at most this
  /// fraction of the faces (specks beside a scan, not a second object).
  double max_dropped_fraction = 0.05;
  /// A hole is filled (to match the other mesh's number of boundary loops) only when its loop
  /// has at most this fraction of the mesh's vertices.
  double max_hole_fraction = 0.05;
};

/// One repair that changed the mesh.
struct RepairAction {
  std::string kind;  ///< stats.json name: duplicate_vertices, degenerate_faces, ...
  int count = 0;     ///< how many vertices, faces or components
  std::string text;  ///< for the user, e.g. "merged 12 duplicated vertices"
};

struct RepairReport {
  std::vector<RepairAction> repairs;  ///< in the order made; empty when nothing changed
  /// Input vertex -> repaired vertex at the same position, or -1 when it was removed (so
  /// --pairs indices into the file still mean the same points).
  std::vector<int> vertex_map;
};

/// Repairs `mesh` in place. The surviving vertices keep their positions bit for bit and their
/// relative order; faces keep the orientation most of them had.
/// A mesh with a face index out of range or a NaN/infinite coordinate is left as it is (the
/// validation names that problem; no repair guesses the missing data).
RepairReport repair_mesh(TriangleMesh& mesh, const RepairOptions& options = {});

/// The boundary loops (indices into `loops`) to close so that `loops_to_keep` remain: all but
/// the `loops_to_keep` with the most vertices, when each of them is small (options); empty when
/// that is not the case or nothing is to be closed.
std::vector<int> small_holes_to_fill(const TriangleMesh& mesh,
                                     const std::vector<std::vector<int>>& loops, int loops_to_keep,
                                     const RepairOptions& options = {});

/// Closes these boundary loops with new triangles (CGAL's triangulate_hole: no new vertex, the
/// others unchanged) and notes it in `report`.
/// \pre `mesh` is valid (mesh_problem finds nothing); `loops` are its boundary loops
void fill_holes(TriangleMesh& mesh, const std::vector<std::vector<int>>& loops,
                const std::vector<int>& holes, RepairReport& report);

}  // namespace metamorph
