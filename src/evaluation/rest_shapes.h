#pragma once
// Which vertex of one frame is which vertex of another, and the rest shape a frame triangle's
// distortion is measured against. The frames of a progressive morph have different
// connectivity, so a frame triangle has no counterpart in the end meshes; but each of its three
// vertices moves on a trajectory whose two end points (on the source and on the target surface)
// morph.morph stores. The rest shape of a triangle at time t is the triangle of the same three
// vertices at the nearer end of their trajectories (t <= 1/2: the source side): for a vertex of
// that end mesh exactly its position there, for a vertex inserted or removed on the way the
// point of that surface the correspondence assigns it. So a frame of an undistorted morph (a
// rigid motion, a uniform scaling) measures 0 whatever its connectivity.
//
// Without morph.morph (--method overlay, frames from elsewhere) the vertices are identified by
// index only when every frame has the same vertex count and the same faces.

#include <memory>
#include <vector>

#include "evaluation/frame_folder.h"
#include "frames/overlay_glide.h"
#include "mesh/triangle_mesh.h"
#include "transform/motion_plan.h"

namespace metamorph {

enum class RestSource {
  morph_file,          ///< trajectory end points from DIR/morph.morph
  fixed_connectivity,  ///< same faces in every frame: vertex i is vertex i
  none,                ///< no identification: no distortion
};

struct RestShapes {
  RestSource source = RestSource::none;
  /// Per frame, the identity of each of its vertices (morph vertex id or index).
  std::vector<std::vector<int>> ids;
  /// Per frame, per vertex with id -1 (an overlay glide's crossing, frames/overlay_glide.h), in
  /// order: its position as an affine combination of identities (its rest position the same
  /// combination of theirs).
  std::vector<std::vector<std::vector<OverlayTerm>>> crossing_terms;
  std::vector<Vec3> source_end;  ///< per identity: where its trajectory starts
  std::vector<Vec3> target_end;  ///< ... and ends
  /// The whole object's motion between them (the morph's plan; linear without morph.morph).
  std::shared_ptr<const MotionPlan> motion = linear_motion();

  /// Rest position of every vertex of frame `frame` (at time t).
  /// \pre source != none
  std::vector<Vec3> rest_positions(std::size_t frame, double t) const;
};

/// `meshes[k]` is the frame file `folder.frames[k]`, read.
/// \throw InputError naming a frame file that is not the frame morph.morph makes at its time
///        (frames from another run, edited frames), or naming morph.morph when it is unreadable
RestShapes find_rest_shapes(const MorphFolder& folder, const std::vector<TriangleMesh>& meshes,
                            int threads);

const char* rest_source_name(RestSource source);

}  // namespace metamorph
