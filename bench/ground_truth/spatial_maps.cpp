#include "ground_truth/spatial_maps.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>

#include "embedding/principal_frame.h"

namespace metamorph::ground_truth {

double bounding_box_diagonal(const TriangleMesh& mesh) {
  Vec3 lo = mesh.positions.front(), hi = lo;
  for (const Vec3& p : mesh.positions) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  return (hi - lo).norm();
}

namespace {

/// Extent of the mesh along `direction` from `center`: {min, max}.
std::pair<double, double> extent(const TriangleMesh& mesh, const Vec3& center,
                                 const Vec3& direction) {
  double lo = 0.0, hi = 0.0;
  for (const Vec3& p : mesh.positions) {
    const double s = (p - center).dot(direction);
    lo = std::min(lo, s), hi = std::max(hi, s);
  }
  return {lo, hi};
}

/// Surface area of the faces whose centroid lies beyond `threshold` along `direction`.
double area_beyond(const TriangleMesh& mesh, const Vec3& center, const Vec3& direction,
                   double threshold) {
  double area = 0.0;
  for (const Face& f : mesh.faces) {
    const Vec3 &a = mesh.positions[f[0]], &b = mesh.positions[f[1]], &c = mesh.positions[f[2]];
    if (((a + b + c) / 3.0 - center).dot(direction) > threshold)
      area += 0.5 * (b - a).cross(c - a).norm();
  }
  return area;
}

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

}  // namespace

Similarity random_similarity(const TriangleMesh& mesh, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  // A normalized 4D Gaussian is a uniformly distributed unit quaternion.
  Eigen::Quaterniond q(normal(rng), normal(rng), normal(rng), normal(rng));
  q.normalize();
  Similarity out;
  out.rotation = q.toRotationMatrix();
  out.scale = std::pow(10.0, 2.0 * unit(rng) - 1.0);
  const Vec3 direction = Vec3(normal(rng), normal(rng), normal(rng)).normalized();
  out.translation = direction * (2.0 * unit(rng) * out.scale * bounding_box_diagonal(mesh));
  return out;
}

Stretch principal_stretch(const TriangleMesh& mesh, const Vec3& factors, std::uint64_t seed) {
  const PrincipalFrame frame = principal_frame(mesh);
  Stretch out;
  out.center = frame.center;
  for (int r = 0; r < 3; ++r) out.axes.row(r) = frame.axes.row(r).normalized();
  out.factors = factors;
  out.then = random_similarity(mesh, seed);
  return out;
}

Vec3 Bend::apply(const Vec3& p) const {
  const double s = std::clamp((p - center).dot(axis) / half_length, -1.0, 1.0);
  return center + Eigen::AngleAxisd(max_angle * s, hinge) * (p - center);
}

Bend principal_bend(const TriangleMesh& mesh, double max_angle) {
  const PrincipalFrame frame = principal_frame(mesh);
  Bend out;
  out.center = frame.center;
  out.axis = frame.axes.row(0).transpose().normalized();
  out.hinge = frame.axes.row(2).transpose().normalized();
  const auto [lo, hi] = extent(mesh, out.center, out.axis);
  out.half_length = std::max(-lo, hi);
  out.max_angle = max_angle;
  return out;
}

Vec3 JointTilt::apply(const Vec3& p) const {
  const double d = (p - center).dot(up) - joint;  // beyond the joint when positive
  const double a = angle * smoothstep((d + band) / (2.0 * band));
  return p + d * (std::cos(a) - 1.0) * up + d * std::sin(a) * lean;
}

JointTilt principal_joint(const TriangleMesh& mesh, double angle) {
  const PrincipalFrame frame = principal_frame(mesh);
  JointTilt out;
  out.center = frame.center;
  out.lean = frame.axes.row(0).transpose().normalized();
  out.up = frame.axes.row(1).transpose().normalized();
  const auto [lo, hi] = extent(mesh, out.center, out.up);
  const double length = hi - lo;
  // The limbs are the end with less surface in its outer 35%.
  const double joint_hi = hi - 0.35 * length, joint_lo = lo + 0.35 * length;
  if (area_beyond(mesh, out.center, out.up, joint_hi) <=
      area_beyond(mesh, out.center, -out.up, -joint_lo)) {
    out.joint = joint_hi;
  } else {
    out.up = -out.up;
    out.joint = -joint_lo;
  }
  out.band = 0.08 * length;
  out.angle = angle;
  return out;
}

}  // namespace metamorph::ground_truth
