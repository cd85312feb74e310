#include "correspondence/bilateral_cues.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>

#include "correspondence/mesh_proxy.h"

namespace metamorph {
namespace {

/// Per proxy vertex: how flat the surface within `radius` is (the RMS spread along its least
/// principal axis over the radius; mass-weighted, so the proxy's denser vertices at detail do
/// not count more) and how well it fills its disk (second principal variance over a full
/// disk's r^2 / 4). All pairs of vertices are visited: the proxy has a few thousand, a few
/// million distance tests.
struct LocalShape {
  std::vector<double> flatness, fill;
};

LocalShape local_shape(const TriangleMesh& mesh, const Eigen::VectorXd& mass, double radius) {
  const std::vector<Vec3>& x = mesh.positions;
  const std::size_t n = x.size();
  LocalShape out{std::vector<double>(n, 1.0), std::vector<double>(n, 0.0)};
  for (std::size_t v = 0; v < n; ++v) {
    double weight = 0.0;
    Vec3 sum = Vec3::Zero();
    Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
    for (std::size_t u = 0; u < n; ++u) {
      const Vec3 d = x[u] - x[v];
      if (d.squaredNorm() > radius * radius) continue;
      weight += mass[u];
      sum += mass[u] * d;
      second += mass[u] * d * d.transpose();
    }
    const Vec3 mean = sum / weight;
    const Eigen::Matrix3d covariance = second / weight - mean * mean.transpose();
    const Eigen::Vector3d lambda =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(covariance).eigenvalues().cwiseMax(0.0);
    out.flatness[v] = std::sqrt(lambda[0]) / radius;
    out.fill[v] = lambda[1] / (radius * radius / 4.0);
  }
  return out;
}

/// The best pair of a vertex on the normal's side and the vertex nearest its mirror image on
/// the other, both beyond `offset` of the plane and `allowed`, by the lowest sum of `score`.
std::array<int, 2> best_pair(const std::vector<double>& score, const std::vector<bool>& allowed,
                             const std::vector<double>& side, const std::vector<int>& partner,
                             double offset) {
  std::array<int, 2> best{-1, -1};
  double lowest = std::numeric_limits<double>::infinity();
  for (std::size_t v = 0; v < score.size(); ++v) {
    const int u = partner[v];
    if (side[v] < offset || side[u] > -offset || !allowed[v] || !allowed[u]) continue;
    if (score[v] + score[u] < lowest) {
      lowest = score[v] + score[u];
      best = {static_cast<int>(v), u};
    }
  }
  return best;
}

Vec3 in_plane(const Vec3& d, const Vec3& normal) { return d - normal.dot(d) * normal; }

Eigen::Affine3d cue_frame(const BilateralCues& c) {
  Eigen::Matrix3d axes;
  axes.col(0) = c.front;
  axes.col(1) = c.normal;
  axes.col(2) = c.front.cross(c.normal);
  Eigen::Affine3d frame = Eigen::Affine3d::Identity();
  frame.linear() = axes.transpose() / c.radius;
  frame.translation() = -frame.linear() * c.centroid;
  return frame;
}

}  // namespace

BilateralCues bilateral_cues(const TriangleMesh& proxy, const Eigen::VectorXd& mass,
                             const SymmetryPlane& plane, const SurfaceSamples& surface,
                             const BilateralCueOptions& options) {
  BilateralCues out;
  out.centroid = surface.centroid;
  out.radius = surface.rms_radius;
  if (!plane.symmetric) return out;
  const double r = out.radius;
  const LocalShape shape = local_shape(proxy, mass, options.patch_radius * r);
  std::vector<Vec3> mirrored;
  std::vector<double> side;
  for (const Vec3& p : proxy.positions) {
    mirrored.push_back(plane.mirrored(p));
    side.push_back(plane.normal.dot(p - plane.point));
  }
  const std::vector<int> partner = nearest_points(proxy.positions, mirrored);
  const std::size_t n = proxy.positions.size();
  std::vector<bool> filled(n);
  for (std::size_t v = 0; v < n; ++v) filled[v] = shape.fill[v] >= options.patch_fill;
  const std::array<int, 2> patches =
      best_pair(shape.flatness, filled, side, partner, options.patch_offset * r);
  if (patches[0] < 0) return out;
  const std::vector<Vec3>& x = proxy.positions;
  // The next flattest pair away from these (neither patch within two radii of them): how
  // distinct the chosen pair is.
  std::vector<bool> away = filled;
  for (std::size_t v = 0; v < n; ++v)
    for (int p : patches)
      if ((x[v] - x[p]).norm() < 2.0 * options.patch_radius * r) away[v] = false;
  const std::array<int, 2> next =
      best_pair(shape.flatness, away, side, partner, options.patch_offset * r);
  out.flatness = 0.5 * (shape.flatness[patches[0]] + shape.flatness[patches[1]]);
  out.next_flatness = next[0] < 0 ? 1.0 : 0.5 * (shape.flatness[next[0]] + shape.flatness[next[1]]);
  // A blob's flattest spot is anywhere: only a pair clearly flatter than every other is a part.
  if (out.flatness > options.distinct * out.next_flatness) return out;
  const Vec3 middle = 0.5 * (x[patches[0]] + x[patches[1]]);
  const Vec3 front = in_plane(middle - out.centroid, plane.normal);
  // Degenerate: the patches on the line through the centroid along the normal.
  if (front.norm() < options.reach_margin * r) return out;
  out.front = front.normalized();
  // Which way is up: on the patches' side of the shape (in front of them), the surface reaches
  // farther up (a face: forehead and crown above the cheeks) than down (the chin).
  const Vec3 across = plane.normal.cross(out.front);
  double above = 0.0, below = 0.0;
  for (const Vec3& p : x)
    if ((p - middle).dot(out.front) > 0.0) {
      above = std::max(above, (p - middle).dot(across));
      below = std::max(below, -(p - middle).dot(across));
    }
  if (std::abs(above - below) < options.reach_margin * r) return out;
  out.found = true;
  // The frame's third axis, front x normal, then points down on both shapes.
  out.normal = above > below ? plane.normal : Vec3(-plane.normal);
  out.patches =
      out.normal.dot(plane.normal) > 0.0 ? patches : std::array<int, 2>{patches[1], patches[0]};
  return out;
}

ExtrinsicFit bilateral_fit(const BilateralCues& source, const BilateralCues& target) {
  ExtrinsicFit fit;
  fit.source_frame = cue_frame(source);
  fit.target_frame = cue_frame(target);
  return fit;
}

double bilateral_cue_error(const std::vector<int>& map, const TriangleMesh& target_proxy,
                           const BilateralCues& source, const BilateralCues& target) {
  double sum = 0.0;
  for (int i = 0; i < 2; ++i)
    sum +=
        (target_proxy.positions[map[source.patches[i]]] - target_proxy.positions[target.patches[i]])
            .norm();
  return 0.5 * sum / target.radius;
}

}  // namespace metamorph
