#include "mesh/vertex_normals.h"

namespace metamorph {

std::vector<Vec3> unit_vertex_normals(const std::vector<Vec3>& positions,
                                      const std::vector<Face>& faces) {
  std::vector<Vec3> normal(positions.size(), Vec3::Zero());
  for (const Face& f : faces) {
    const Vec3 n = (positions[f[1]] - positions[f[0]]).cross(positions[f[2]] - positions[f[0]]);
    for (int v : f) normal[v] += n;
  }
  for (Vec3& n : normal) n.normalize();
  return normal;
}

}  // namespace metamorph
