#pragma once
// Normalization and alignment of a mesh by its area-weighted principal axes, with a
// deterministic sign rule (positive third moment along the first two axes, right-handed third
// axis), so that two meshes of similar shape get comparable local coordinates.

#include <Eigen/Core>

#include "mesh/triangle_mesh.h"

namespace metamorph {

struct PrincipalFrame {
  Vec3 center = Vec3::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  ///< rows: axes, by decreasing extent
  double scale = 1.0;                                  ///< sqrt of the surface area

  Vec3 to_local(const Vec3& p) const { return axes * (p - center) / scale; }
  Vec3 direction_to_local(const Vec3& d) const { return axes * d; }
};

PrincipalFrame principal_frame(const TriangleMesh& mesh);

}  // namespace metamorph
