#pragma once
// A system of loops on a closed surface of genus g >= 1 (issue 17): 2g simple loops through one
// base vertex, pairwise disjoint except there, that cut the surface into one disk whose boundary
// is a 4g-gon (every corner a copy of the base, every side one loop walked forwards or
// backwards). Both meshes of a pair are cut the same way, so the two disks have the same polygon
// schema and the disk pipeline's machinery morphs them, with the two copies of every loop glued.
//
// Construction (after Erickson & Whittlesey 2005, "Greedy optimal homotopy and homology
// generators", and the tree-cotree decomposition of Eppstein 2003): the first loop is the
// shortest simple one of the greedy system (shortest-path tree T from the base, a maximum
// spanning tree of the dual graph on the edges not in T weighted by their loop lengths; the 2g
// edges left over close the non-separating loops). The greedy loops share edges near the base,
// so the others are not taken as they are: the surface is cut along the loops found so far and
// the next loop is the shortest arc between two copies of the base through the interior of the
// cut surface that does not separate it, found by a shortest-path forest rooted at the copies
// and checked by a flood fill. Every arc leaves the cut surface connected and raises its Euler
// characteristic by one, so after 2g - 1 arcs it is a disk.
//
// The second mesh follows the first: the same base pair, every arc joining the copies of the
// base with the same labels (a copy is named after the loop end that bounds its sector), so the
// cyclic order of loop ends at the base, and with it the polygon schema, is the same; the path
// costs are raised away from where the correspondence maps the first mesh's loop, so which
// handle each loop goes around, and its twist, follow the correspondence.

#include <array>
#include <filesystem>
#include <vector>

#include "core/outcome.h"
#include "layout/cut_mesh.h"
#include "mesh/triangle_mesh.h"

namespace metamorph {

/// One end of a loop at the base: loop index * 2, + 1 for the end that comes back to the base.
using LoopEnd = int;

struct LoopSystem {
  int base = -1;  ///< vertex of the mesh
  /// 2g closed loops as vertex lists: base, v1, ..., vm, base.
  std::vector<std::vector<int>> loops;
  /// Per loop after the first: the sectors its arc joins, named by the loop end bounding each
  /// sector on its clockwise side (the arc leaves from the first), and for an arc back to its
  /// own sector whether its first end comes first counter-clockwise (1, 0; -1 otherwise).
  std::vector<std::array<int, 3>> arcs;
  CutMesh disk;  ///< the mesh cut along every loop: a disk
  /// The disk's boundary from corner 0: per side, (loop index, +1 forwards or -1 backwards).
  std::vector<std::array<int, 2>> word;
  std::vector<int> corners;  ///< disk vertices of the corners (copies of the base), in order
  int steiner_vertices = 0;  ///< edge midpoints added to the mesh (appended to its vertices)
};

struct LoopSystemOptions {
  /// The other mesh's system to follow (same arcs, so the same word); null: the shortest.
  const LoopSystem* follow = nullptr;
  /// With `follow`: per loop, the vertices of this mesh that the followed loop's vertices map
  /// to, in its order (from the correspondence). Paths cost more away from them (up to 9 times
  /// their length four rings away), and the first loop is walked the way its image goes.
  std::vector<std::vector<int>> images;
  /// Rounds of splits per loop before giving up on it. A follower that cannot follow usually
  /// fails for a topological reason (its loops so far went around other handles), which splits
  /// do not mend: the caller then tries it with fewer rounds first.
  int refinement_rounds = 8;
  /// Giving up once the splits add more Steiner vertices than this (0: twice the mesh's vertices):
  /// a base that needs that many gives a crowded, badly spread disk, and another base is better.
  int max_steiner_vertices = 0;
  /// Per vertex of the mesh: no loop passes through it (an open mesh's caps: their cones and
  /// the boundary loops they close). Steiner vertices, appended later, are never blocked.
  std::vector<char> blocked;
};

/// Where the surface is too coarse (every shortest loop leaves the base and comes back through
/// one neighbour; a strip between two cuts without a vertex inside; in the disk, an interior
/// edge joining two boundary vertices, which a convex-combination map would lay along a side),
/// edges are split at their midpoints: `mesh` is refined in place, the loops found so far kept.
/// \pre mesh is a valid closed manifold of genus `genus` >= 1, base one of its vertices
/// \return the Failure naming `file` when no simple loop system through `base` exists after a
///        few refinements, or it needs more than options.max_steiner_vertices.
Outcome<LoopSystem> find_system_of_loops(TriangleMesh& mesh, int genus, int base,
                                         const LoopSystemOptions& options,
                                         const std::filesystem::path& file);

/// Per vertex: the cost factor of a path step beside `image` (vertices where a followed path
/// maps): 0 on it, growing linearly to 8 four mean edge lengths away.
std::vector<double> guide_factor(const TriangleMesh& mesh, const std::vector<int>& image);

/// The copies of `base` in a cut mesh with the loop end each sector starts with (see
/// LoopSystem::arcs), or -1 for a copy whose sector has no loop end.
std::vector<std::array<int, 2>> base_copies(const CutMesh& cut, const LoopSystem& system);

}  // namespace metamorph
