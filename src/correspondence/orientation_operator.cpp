#include "correspondence/orientation_operator.h"

#include <Eigen/SparseCore>
#include <array>
#include <vector>

namespace metamorph {

Eigen::MatrixXd orientation_operator(const TriangleMesh& mesh, const Eigen::MatrixXd& basis,
                                     const Eigen::VectorXd& f) {
  // The operator as a sparse vertex x vertex matrix first (3 x 3 entries per face), then
  // Phi^T (W Phi): two sparse-dense products instead of a k x k update per face corner.
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(9 * mesh.faces.size());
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
    // Area-weighted: each corner vertex receives a third of the face's value times its area.
    for (int i = 0; i < 3; ++i) {
      const double value = grad[i].dot(across) * area2 / 6.0;
      for (int v = 0; v < 3; ++v) entries.emplace_back(t[v], t[i], value);
    }
  }
  Eigen::SparseMatrix<double> w(mesh.num_vertices(), mesh.num_vertices());
  w.setFromTriplets(entries.begin(), entries.end());
  const Eigen::MatrixXd applied = w * basis;
  return basis.transpose() * applied;
}

}  // namespace metamorph
