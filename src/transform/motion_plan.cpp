#include "transform/motion_plan.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

namespace metamorph {

Placement shape_placement(const std::vector<Vec3>& points) {
  if (points.empty()) return {};
  Vec3 center = Vec3::Zero();
  for (const Vec3& p : points) center += p;
  center /= static_cast<double>(points.size());
  double sum = 0.0;
  for (const Vec3& p : points) sum += (p - center).squaredNorm();
  const double rms = std::sqrt(sum / static_cast<double>(points.size()));
  return {center, rms > 0.0 ? rms : 1.0};
}

MotionFrame MotionPlan::frame(double t) const {
  MotionFrame f;
  f.t = t;
  f.interpolation = interpolation;
  f.source_placement = source_placement;
  f.target_placement = target_placement;
  if (interpolation == Interpolation::linear || t <= 0.0 || t >= 1.0) return f;
  f.turn = Eigen::Quaterniond::Identity().slerp(t, rotation).toRotationMatrix();
  f.back = rotation.conjugate().toRotationMatrix();
  f.size = std::pow(source_placement.size, 1.0 - t) * std::pow(target_placement.size, t);
  f.center = (1.0 - t) * source_placement.center + t * target_placement.center;
  return f;
}

Vec3 MotionFrame::position(const Vec3& source, const Vec3& target) const {
  if (t <= 0.0) return source;
  if (t >= 1.0) return target;
  if (interpolation == Interpolation::linear) return (1.0 - t) * source + t * target;
  return blend_shapes(source_shape(source), target_shape(target));
}

// Shapes blend in the source's orientation; the blend turns by the interpolated rotation.
// At t = 1 this is c_t + s_t * R * R^-1 * (g - c_t) / s_t = g (exactly, by position's branch).
Vec3 MotionFrame::source_shape(const Vec3& source) const {
  return (source - source_placement.center) / source_placement.size;
}

Vec3 MotionFrame::target_shape(const Vec3& target) const {
  return back * ((target - target_placement.center) / target_placement.size);
}

Vec3 MotionFrame::blend_shapes(const Vec3& source_shape, const Vec3& target_shape) const {
  const Vec3 shape = (1.0 - t) * source_shape + t * target_shape;
  return center + size * (turn * shape);
}

std::shared_ptr<const MotionPlan> linear_motion() {
  static const std::shared_ptr<const MotionPlan> linear = std::make_shared<const MotionPlan>();
  return linear;
}

Eigen::Quaterniond best_rotation(const TriangleMesh& sm, const TriangleMesh& tm,
                                 const std::vector<int>& source_to_target,
                                 const Placement& source_placement,
                                 const Placement& target_placement) {
  // Procrustes: the rotation that best maps normalized matched source points onto their
  // normalized target partners (Kabsch, with the reflection removed).
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (int v = 0; v < sm.num_vertices(); ++v)
    if (const int j = source_to_target[v]; j >= 0)
      covariance +=
          ((tm.positions[j] - target_placement.center) / target_placement.size) *
          ((sm.positions[v] - source_placement.center) / source_placement.size).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(covariance,
                                              Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return Eigen::Quaterniond(svd.matrixU() * d * svd.matrixV().transpose()).normalized();
}

MotionPlan plan_motion(Interpolation requested, const TriangleMesh& sm, const TriangleMesh& tm,
                       const std::vector<int>& source_to_target) {
  MotionPlan plan;
  plan.source_placement = shape_placement(sm.positions);
  plan.target_placement = shape_placement(tm.positions);
  const Eigen::Quaterniond rotation =
      best_rotation(sm, tm, source_to_target, plan.source_placement, plan.target_placement);
  if (requested == Interpolation::automatic) {
    const Placement &ps = plan.source_placement, &pt = plan.target_placement;
    const double ratio = pt.size / ps.size;
    const double offset = (pt.center - ps.center).norm() / std::max(ps.size, pt.size);
    const double angle = 2.0 * std::acos(std::min(1.0, std::abs(rotation.w())));
    // About 10 degrees, 20 % in size, a fifth of the size apart: a linear blend of such inputs
    // is what the user modelled; beyond, it would shrink, swell or shear the in-between shapes.
    const bool aligned = angle < 0.175 && ratio > 0.8 && ratio < 1.25 && offset < 0.2;
    requested = aligned ? Interpolation::linear : Interpolation::rigid;
  }
  plan.interpolation = requested;
  // arap turns the whole object like rigid, and its carrier triangles by their own rest turns.
  if (requested == Interpolation::rigid || requested == Interpolation::arap)
    plan.rotation = rotation;
  return plan;
}

std::string interpolation_name(Interpolation interpolation) {
  switch (interpolation) {
    case Interpolation::linear:
      return "linear";
    case Interpolation::normalized:
      return "normalized";
    case Interpolation::rigid:
      return "rigid";
    case Interpolation::arap:
      return "arap";
    case Interpolation::automatic:
      return "auto";
  }
  return "linear";
}

}  // namespace metamorph
