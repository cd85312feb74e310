#pragma once
// Makes a disk pair embeddable on its straight-sided domain without asking the user: every
// deep dividing edge (one cutting off a pocket of many boundary vertices of its side, e.g. the
// end of a triangle strip) gets a corner pair in its middle, then every remaining dividing edge
// (ears, short chords) is split by an interior Steiner vertex; where
// the other mesh has no boundary vertex on that side, its boundary edge there is split at its
// midpoint. Steiner vertices lie on the input surfaces and are appended after their vertices,
// so the frames at t = 0 and t = 1 can stay the input files.

#include "embedding/disk_corners.h"

namespace metamorph {

struct RefinedDiskPair {
  TriangleMesh source_mesh;  ///< the input with its Steiner vertices appended
  TriangleMesh target_mesh;
  int source_steiner_vertices = 0;
  int target_steiner_vertices = 0;
  DiskCorners corners;  ///< with the added corner pairs; layouts of the refined meshes
  int added_corners = 0;
};

/// \pre `corners` came from prepare_disk_corners on the same inputs
/// \throw InputError naming a mesh when no refinement separates it (more than 256 pockets).
RefinedDiskPair refine_disk_pair(const DiskCornerInput& source, const DiskCornerInput& target,
                                 DiskCorners corners);

}  // namespace metamorph
