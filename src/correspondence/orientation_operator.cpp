#include "correspondence/orientation_operator.h"

#include <array>

namespace metamorph {

Eigen::MatrixXd orientation_operator(const TriangleMesh& mesh, const Eigen::MatrixXd& basis,
                                     const Eigen::VectorXd& f) {
  const Eigen::Index k = basis.cols();
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(k, k);
  Eigen::RowVectorXd face_value(k);
  for (const Face& t : mesh.faces) {
    const Vec3& a = mesh.positions[t[0]];
    const Vec3& b = mesh.positions[t[1]];
    const Vec3& c = mesh.positions[t[2]];
    const Vec3 normal2 = (b - a).cross(c - a);  // twice the area times the unit normal
    const double area2 = normal2.norm();
    if (area2 <= 0.0) continue;
    const Vec3 n = normal2 / area2;
    // Gradient of the hat function of corner i: n x (opposite edge, counter-clockwise) / 2A.
    std::array<Vec3, 3> grad;
    for (int i = 0; i < 3; ++i) {
      const Vec3& p = mesh.positions[t[(i + 1) % 3]];
      const Vec3& q = mesh.positions[t[(i + 2) % 3]];
      grad[i] = n.cross(q - p) / area2;
    }
    const Vec3 grad_f = f[t[0]] * grad[0] + f[t[1]] * grad[1] + f[t[2]] * grad[2];
    const Vec3 across = n.cross(grad_f);  // <n, grad f x grad h> = <grad h, n x grad f>
    face_value.setZero();
    for (int i = 0; i < 3; ++i) face_value += grad[i].dot(across) * basis.row(t[i]);
    // Area-weighted: each corner vertex receives a third of the face's area.
    face_value *= area2 / 6.0;
    for (int i = 0; i < 3; ++i) out += basis.row(t[i]).transpose() * face_value;
  }
  return out;
}

}  // namespace metamorph
