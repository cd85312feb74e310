#pragma once
// Smooth maps of space whose effect on a mesh is known exactly: the target of a ground-truth case
// is a mapped mesh, and the true image of every surface point is the mapped point. Each map is
// built from the source's principal frame (embedding/principal_frame.h), so it means the same
// thing on every mesh: "bend along the longest axis", "tilt the limbs below the knee".

#include <Eigen/Core>
#include <cstdint>

#include "mesh/triangle_mesh.h"

namespace metamorph::ground_truth {

/// Length of the diagonal of `mesh`'s axis-aligned bounding box. \pre mesh has vertices.
double bounding_box_diagonal(const TriangleMesh& mesh);

/// p -> scale * rotation * p + translation.
struct Similarity {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  double scale = 1.0;
  Vec3 translation = Vec3::Zero();
  Vec3 apply(const Vec3& p) const { return scale * (rotation * p) + translation; }
};

/// A uniformly random rotation, a scale log-uniform in [0.1, 10] and a translation of up to two
/// scaled bounding-box diagonals; deterministic for a given seed.
Similarity random_similarity(const TriangleMesh& mesh, std::uint64_t seed);

/// Reflection in the plane through `point` with unit `normal` (reverses orientation).
struct Reflection {
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::UnitX();
  Vec3 apply(const Vec3& p) const { return p - 2.0 * (p - point).dot(normal) * normal; }
};

/// An anisotropic scale: stretched by `factors` along the three unit `axes` (rows) about
/// `center`, then moved by `then` (a random similarity), so the stretch is not along a
/// coordinate axis of the target.
struct Stretch {
  Vec3 center = Vec3::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  ///< orthonormal rows
  Vec3 factors = Vec3(1.5, 1.0, 1.0);
  Similarity then;
  Vec3 apply(const Vec3& p) const {
    return then.apply(center + axes.transpose() * factors.cwiseProduct(axes * (p - center)));
  }
};

/// Stretch by `factors` along the principal axes (longest first), then the random similarity of
/// `seed`.
/// \pre `mesh` has faces of non-zero total area; every factor > 0.
Stretch principal_stretch(const TriangleMesh& mesh, const Vec3& factors, std::uint64_t seed);

/// A smooth bend field: every point turns about the line through `center` along `hinge` by an
/// angle that grows linearly along `axis`, from -max_angle at one end of the shape to +max_angle
/// at the other (both ends curl the same way, like a banana).
struct Bend {
  Vec3 center = Vec3::Zero();
  Vec3 axis = Vec3::UnitX();   ///< unit, the direction along which the angle grows
  Vec3 hinge = Vec3::UnitZ();  ///< unit, perpendicular to axis
  double half_length = 1.0;    ///< extent of the shape along axis from center
  double max_angle = 0.6;      ///< radians
  Vec3 apply(const Vec3& p) const;
};

/// Bend along the longest principal axis, turning about the shortest one.
/// \pre `mesh` has faces of non-zero total area.
Bend principal_bend(const TriangleMesh& mesh, double max_angle);

/// A joint: the part of the shape beyond `joint` along `up` (the limbs below a knee) leans
/// towards `lean` by `angle`; lengths along `up` are kept, the blend is a smoothstep over
/// [-band, band] around the joint so the surface stays smooth and fold-free (the Jacobian
/// determinant stays >= cos(angle) - angle * sin(angle) > 0 for angle < 0.86 rad).
struct JointTilt {
  Vec3 center = Vec3::Zero();
  Vec3 up = Vec3::UnitY();    ///< unit, pointing from the body into the limbs
  Vec3 lean = Vec3::UnitX();  ///< unit, perpendicular to up
  double joint = 0.0;         ///< distance of the joint from center along up
  double band = 0.1;          ///< half-width of the blend
  double angle = 0.6;         ///< radians
  Vec3 apply(const Vec3& p) const;
};

/// A joint across the second principal axis at 35% of the shape's extent from the end with less
/// surface area (thin limbs rather than the body), leaning along the first axis.
/// \pre `mesh` has faces of non-zero total area.
JointTilt principal_joint(const TriangleMesh& mesh, double angle);

/// `mesh` with every vertex mapped; faces reversed when `reverses_orientation` (a reflection), so
/// they stay counter-clockwise seen from outside.
template <class Map>
TriangleMesh mapped_mesh(const TriangleMesh& mesh, const Map& map, bool reverses_orientation) {
  TriangleMesh out = mesh;
  for (Vec3& p : out.positions) p = map.apply(p);
  if (reverses_orientation)
    for (Face& f : out.faces) std::swap(f[1], f[2]);
  return out;
}

}  // namespace metamorph::ground_truth
