#pragma once
// How the vertices move between their source and target points: the interpolation (linear, or
// shapes blended in their own frames with an optional turn), decided once per morph from the
// matched vertices and shared by every patch (SurfaceMorph::motion).

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "core/predicates.h"
#include "mesh/triangle_mesh.h"
#include "metamorph/interpolation.h"

namespace metamorph {

/// Translation and uniform scale of a mesh: p = center + size * normalized.
struct Placement {
  Vec3 center = Vec3::Zero();
  double size = 1.0;
};
/// Centroid and RMS radius of the vertices: invariant under rotation, so a turned copy has the
/// same shape in its frame.
Placement shape_placement(const std::vector<Vec3>& points);

/// What the interpolation needs at one time, computed once for all vertices (the slerp and the
/// size's powers dominate a frame's positions otherwise).
struct MotionFrame {
  double t = 0.0;
  Interpolation interpolation = Interpolation::linear;
  Placement source_placement;
  Placement target_placement;
  Eigen::Matrix3d turn = Eigen::Matrix3d::Identity();  ///< slerp(identity, rotation, t)
  Eigen::Matrix3d back = Eigen::Matrix3d::Identity();  ///< rotation^-1
  double size = 1.0;
  Vec3 center = Vec3::Zero();
  /// Interpolation::arap: every vertex's shape-aware position at t, by morph id
  /// (frames/shape_trajectories.h); null: the rigid trajectories stand in (the
  /// transformation's swap choices and the popping measure use those).
  const Vec3* shaped = nullptr;

  /// The point at t of a vertex moving from `source` to `target`: exactly `source` at t <= 0
  /// and `target` at t >= 1.
  Vec3 position(const Vec3& source, const Vec3& target) const;

  /// Whether position() blends the two shapes below (0 < t < 1, not linear).
  bool blends_shapes() const {
    return t > 0.0 && t < 1.0 && interpolation != Interpolation::linear;
  }
  /// A vertex's shapes, which do not depend on t (so they may be kept for all times; \pre
  /// target_shape: a frame that blends_shapes(), where `back` is set).
  Vec3 source_shape(const Vec3& source) const;
  Vec3 target_shape(const Vec3& target) const;
  /// position() from the two shapes, the same bits. \pre blends_shapes()
  Vec3 blend_shapes(const Vec3& source_shape, const Vec3& target_shape) const;
};

/// The interpolation as resolved (never Interpolation::automatic), the placements and the
/// rotation it uses.
struct MotionPlan {
  Interpolation interpolation = Interpolation::linear;
  Placement source_placement;  ///< used by Interpolation::normalized and rigid
  Placement target_placement;
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();  ///< source frame -> target frame

  MotionFrame frame(double t) const;
};

/// The plain linear plan ((1 - t) * source + t * target), one shared instance.
std::shared_ptr<const MotionPlan> linear_motion();

/// Procrustes rotation (Kabsch, no reflection) taking the normalized matched source vertices to
/// their normalized target partners: the turn of Interpolation::rigid.
Eigen::Quaterniond best_rotation(const TriangleMesh& source, const TriangleMesh& target,
                                 const std::vector<int>& source_to_target,
                                 const Placement& source_placement,
                                 const Placement& target_placement);

/// `requested`, with Interpolation::automatic resolved (linear when the matched vertices are
/// already within a small rotation, size ratio and offset of each other; rigid otherwise, so
/// differently sized or oriented inputs blend as shapes), and the placements and rotation that
/// interpolation uses.
MotionPlan plan_motion(Interpolation requested, const TriangleMesh& source,
                       const TriangleMesh& target, const std::vector<int>& source_to_target);

/// "linear", "normalized", "rigid", "arap" or "auto".
std::string interpolation_name(Interpolation interpolation);

}  // namespace metamorph
