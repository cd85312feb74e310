#pragma once
// Where the vertices of one frame sit at one end of their trajectories: the rest shape a frame's
// triangles are compared with (eval's distortion, --relax-folds' expected normals). A morph
// vertex is at its own end point; a glide's crossing vertex (id -1 in Frame::morph_ids) at the
// same affine combination of its terms' end points that places it in the frame.

#include <span>
#include <vector>

#include "frames/overlay_glide.h"
#include "mesh/triangle_mesh.h"

namespace metamorph {

/// The end position of every frame vertex.
/// \param morph_ids       per frame vertex its morph vertex, or -1 for a glide's crossing
/// \param crossing_terms  per crossing (in frame order) its affine terms over morph vertices
/// \param ends            per morph vertex its end point (source or target)
/// \pre crossing_terms has one entry per -1 in morph_ids; every id and term vertex indexes ends
std::vector<Vec3> trajectory_ends(std::span<const int> morph_ids,
                                  std::span<const std::vector<OverlayTerm>> crossing_terms,
                                  std::span<const Vec3> ends);

}  // namespace metamorph
