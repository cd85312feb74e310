#pragma once
// An indexed triangle mesh: the exchange format between IO, the pipeline and the frames.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <vector>

namespace metamorph {

using Vec3 = Eigen::Vector3d;
using Face = std::array<int, 3>;

struct TriangleMesh {
  std::vector<Vec3> positions;  ///< exactly as parsed (double)
  std::vector<Face> faces;      ///< counter-clockwise seen from outside

  int num_vertices() const { return static_cast<int>(positions.size()); }
  int num_faces() const { return static_cast<int>(faces.size()); }
};

}  // namespace metamorph
