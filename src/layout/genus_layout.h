#pragma once
// A consistent patch layout of two closed genus-g meshes (issue 17): the 4g-gon disks that
// corresponding systems of loops cut them into (layout/system_of_loops.h) are split into
// triangular patches, so that the closed pipeline's multi-patch machinery (one triangle domain
// per patch, shared sides glued crack-free) morphs them. One 4g-gon patch folds over at genus 3
// and more (its long arms squeeze below double precision); small patches do not.
//
// Every loop gets two features (near a third and two thirds of its length), so the disk's
// boundary is a polygon of 12g corners: 4g copies of the base, two copies of every loop
// feature. The disk is closed by a virtual fan cap around a cone (as open surfaces are,
// pipeline/open_surface.h) whose triangles are fixed layout edges, and the genus-0 layout
// (layout/patch_layout.h) splits the rest, with the correspondence's features inside, under
// one extra rule: no path joins two copies of one feature, and no two paths join the same two
// features of the glued surface. Dropping the cap and gluing the copies then gives a
// triangulation of the genus-g surface whose triangles have three distinct corners and whose
// edges are unique (a simplicial complex), the same on both meshes: exactly what the closed
// pipeline takes (a layout edge is named by its two features, a patch by its three).

#include <filesystem>
#include <vector>

#include "layout/patch_layout.h"
#include "layout/system_of_loops.h"

namespace metamorph {

struct GenusLayoutSide {
  TriangleMesh* mesh = nullptr;        ///< the mesh the loops are on; refined in place
  const LoopSystem* system = nullptr;  ///< its loops and the disk they cut it into
  std::filesystem::path file;
};

/// The layout on both meshes: features (the base first, then the loop features, then the
/// `inside` pairs that are corners), paths, patches, face labels of the refined meshes. Where
/// the layout needs Steiner vertices (inside the disk only) they are appended to the mesh; its
/// faces keep their order, split ones changed in place and new ones appended.
/// \pre both systems have the same word; `inside` pairs lie off the loops and are distinct
/// With `sector_corners`, every sector of the base gets a corner inside it too (where both
/// meshes have a free inside vertex there). The Failure (naming `pairs_file` as
/// try_patch_layout does, or a mesh whose cut loop is too short) when no layout exists; the
/// meshes are refined only when the layout succeeds.
Outcome<PatchLayout> build_genus_layout(const GenusLayoutSide& source,
                                        const GenusLayoutSide& target,
                                        const std::vector<VertexPair>& inside, bool sector_corners,
                                        const std::filesystem::path& pairs_file);

}  // namespace metamorph
