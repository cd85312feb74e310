#include "embedding/principal_frame.h"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace metamorph {

PrincipalFrame principal_frame(const TriangleMesh& mesh) {
  PrincipalFrame frame;
  double total = 0.0;
  Vec3 center = Vec3::Zero();
  std::vector<std::pair<Vec3, double>> samples;
  samples.reserve(mesh.faces.size());
  for (const Face& f : mesh.faces) {
    const Vec3 &a = mesh.positions[f[0]], &b = mesh.positions[f[1]], &c = mesh.positions[f[2]];
    const double area = 0.5 * (b - a).cross(c - a).norm();
    const Vec3 centroid = (a + b + c) / 3.0;
    samples.emplace_back(centroid, area);
    center += area * centroid;
    total += area;
  }
  if (total <= 0.0) return frame;
  center /= total;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const auto& [p, w] : samples) covariance += w * (p - center) * (p - center).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance / total);
  Eigen::Matrix3d axes;
  for (int i = 0; i < 3; ++i)
    axes.row(i) = solver.eigenvectors().col(2 - i).transpose();  // descending
  for (int i = 0; i < 2; ++i) {
    double third_moment = 0.0;
    for (const auto& [p, w] : samples) third_moment += w * std::pow(axes.row(i).dot(p - center), 3);
    if (third_moment < 0.0) axes.row(i) *= -1.0;
  }
  axes.row(2) = axes.row(0).cross(axes.row(1));
  frame.center = center;
  frame.axes = axes;
  frame.scale = std::sqrt(total);
  return frame;
}

}  // namespace metamorph
