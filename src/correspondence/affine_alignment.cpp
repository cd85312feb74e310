#include "correspondence/affine_alignment.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>

#include "mesh/point_index.h"

namespace metamorph {

Eigen::Matrix4d affine_fit(const Eigen::Matrix3Xd& from, const Eigen::Matrix3Xd& to) {
  const Vec3 cf = from.rowwise().mean(), ct = to.rowwise().mean();
  const Eigen::Matrix3Xd f = from.colwise() - cf, t = to.colwise() - ct;
  const Eigen::Matrix3d ff = f * f.transpose();
  const Eigen::LDLT<Eigen::Matrix3d> solve(ff);
  if (solve.info() == Eigen::Success && solve.isPositive() &&
      ff.determinant() > 1e-12 * std::pow(ff.trace(), 3)) {
    const Eigen::Matrix3d a = solve.solve(f * t.transpose()).transpose();
    if (a.determinant() > 0.0) {
      Eigen::Matrix4d out = Eigen::Matrix4d::Identity();
      out.topLeftCorner<3, 3>() = a;
      out.topRightCorner<3, 1>() = ct - a * cf;
      return out;
    }
  }
  return Eigen::umeyama(from, to, true);
}

Eigen::Matrix4d affine_icp(const std::vector<Vec3>& source, const std::vector<Vec3>& target,
                           const std::vector<Vec3>& target_normals,
                           const AffineIcpOptions& options) {
  const PointIndex index(target);
  std::vector<Vec3> moved = source;
  Eigen::Matrix4d applied = Eigen::Matrix4d::Identity();
  // Unknowns: the rows of [A | b], x = (a0, b0, a1, b1, a2, b2); the residual of a pair (p, q, n)
  // is n . (A p + b - q), and sqrt(w) (A p + b - q) for the point term.
  std::vector<int> near;
  for (int round = 0; round < options.rounds; ++round) {
    // From the second round on, the last round's nearest points bound the searches.
    near = round == 0 ? index.nearest(moved) : index.nearest(moved, near);
    Eigen::Matrix<double, 12, 12> normal = Eigen::Matrix<double, 12, 12>::Zero();
    Eigen::Matrix<double, 12, 1> rhs = Eigen::Matrix<double, 12, 1>::Zero();
    for (std::size_t v = 0; v < moved.size(); ++v) {
      const Eigen::Vector4d h(moved[v].x(), moved[v].y(), moved[v].z(), 1.0);
      const Vec3& q = target[near[v]];
      const Vec3& n = target_normals[near[v]];
      Eigen::Matrix<double, 12, 1> j;
      for (int i = 0; i < 3; ++i) j.segment<4>(4 * i) = n[i] * h;
      normal += j * j.transpose();
      rhs += j * n.dot(q);
      const Eigen::Matrix4d hh = options.point_weight * h * h.transpose();
      for (int i = 0; i < 3; ++i) {
        normal.block<4, 4>(4 * i, 4 * i) += hh;
        rhs.segment<4>(4 * i) += options.point_weight * q[i] * h;
      }
    }
    const Eigen::Matrix<double, 12, 1> x = normal.ldlt().solve(rhs);
    Eigen::Matrix3d a;
    Vec3 b;
    for (int i = 0; i < 3; ++i) a.row(i) = x.segment<3>(4 * i).transpose(), b[i] = x[4 * i + 3];
    if (!a.allFinite() || !b.allFinite() || a.determinant() <= 0.0) break;
    for (Vec3& p : moved) p = a * p + b;
    Eigen::Matrix4d step = Eigen::Matrix4d::Identity();
    step.topLeftCorner<3, 3>() = a;
    step.topRightCorner<3, 1>() = b;
    applied = step * applied;
  }
  return applied;
}

}  // namespace metamorph
