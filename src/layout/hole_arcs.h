#pragma once
// Open meshes of genus g >= 1 with boundary loops (holes), issue 17: the mesh is cut into one
// disk along its 2g loops (found on the capped mesh, never through a cap: layout/system_of_loops.h,
// LoopSystemOptions::blocked) and, per hole, an arc from a copy of the base to the hole's rim.
// The disk's boundary walks every loop and arc twice (forwards and backwards: two copies glued
// again by the morph) and every rim once (it stays a boundary). Its corners are the copies of
// the base and the two copies of each arc's end on its rim.
//
// Why arcs, not caps: a cap inside the one 4g-gon disk would be interior faces that the
// transformation swaps and splits like any others, so the hole would not stay a hole in
// between; as a rim side of the disk, its vertices stay on it at every t (side vertices are never
// swapped; a VSO on it splits the side), as for the genus-0 disks' boundaries.
//
// The second mesh follows: the arc of hole l starts from the copy of the base with the same
// label (the loop end bounding its sector, LoopSystem::arcs), ends on the corresponding hole, and
// costs more away from where the correspondence maps the first mesh's arc.

#include <array>
#include <filesystem>
#include <vector>

#include "core/outcome.h"
#include "layout/system_of_loops.h"

namespace metamorph {

/// A mesh cut into one disk along paths of its vertices.
struct DiskCut {
  CutMesh disk;  ///< original: vertices of the (refined) mesh
  int base = -1;
  /// The 2g loops (base ... base), then per hole its arc (base ... rim vertex), then per hole its
  /// rim (rim vertex ... the same, in the disk boundary's direction).
  std::vector<std::vector<int>> paths;
  std::vector<char> glued;  ///< per path: walked twice by the disk's boundary (loops, arcs)
  /// The disk's boundary from corner 0: per side, (path index, +1 forwards or -1 backwards).
  std::vector<std::array<int, 2>> word;
  std::vector<int> corners;  ///< disk vertices of the corners, in order
  int holes = 0;
  std::vector<int> arc_labels;  ///< per hole: the label of the base copy its arc leaves from
};

/// The disk of a closed mesh: its loops alone.
DiskCut loop_disk(const LoopSystem& system);

struct HoleArcOptions {
  /// The other mesh's cut to follow (same labels, same word); null: the shortest arcs.
  const DiskCut* follow = nullptr;
  /// With `follow`: per hole, this mesh's vertices where the followed arc maps.
  std::vector<std::vector<int>> images;
  /// Per hole of the followed mesh (in its order), the index of this mesh's hole; empty: the same.
  std::vector<int> hole_of;
  /// Per hole (of the followed mesh's order), the rim vertex its arc must end at (a --pairs
  /// vertex on it; following: where the followed arc's end maps), or -1 for any.
  std::vector<int> ends;
};

/// Cuts `mesh` (open, of genus g, refined in place where an interior edge joins two vertices of
/// one side of the disk) along `system`'s loops (vertex ids of `mesh`) and one arc per hole.
/// \pre `rims` are mesh's boundary loops (in its faces' direction), no loop touches them
/// \return the Failure naming `file` when a hole cannot be reached by an arc or the followed
///         word cannot be matched.
Outcome<DiskCut> cut_holes(TriangleMesh& mesh, const LoopSystem& system,
                           const std::vector<std::vector<int>>& rims, const HoleArcOptions& options,
                           const std::filesystem::path& file);

}  // namespace metamorph

namespace metamorph {

/// The capped mesh's vertices that no loop may pass through: the cones (ids from the open
/// mesh's vertex count on), the rims they close and, with `rings`, the rims' neighbours (then an
/// arc always finds room between a loop and a rim; a handle that a hole nearly cuts through
/// may leave the loops no way round it).
std::vector<char> cap_vertices(const TriangleMesh& open, int cones,
                               const std::vector<std::vector<int>>& rims, bool rings);

/// `capped` (the open mesh's vertices, `cones` cones, then Steiner vertices) without its caps:
/// the cones' faces and the cones dropped, the Steiner vertices moved down after the open
/// mesh's own; `system`'s loops renumbered alike (they never pass a cone).
TriangleMesh uncap(const TriangleMesh& capped, int open_vertices, int cones, LoopSystem& system);

}  // namespace metamorph
