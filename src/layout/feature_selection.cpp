#include "layout/feature_selection.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "embedding/principal_frame.h"
#include "layout/mesh_paths.h"
#include "mesh/point_index.h"

namespace metamorph {
namespace {

struct AlignedMesh {
  std::vector<Vec3> points;
  Eigen::Affine3d frame = Eigen::Affine3d::Identity();  ///< input position -> point
};

/// The summed squares of the vertices' coordinates in the mesh's principal frame turned by
/// `rotation`, computed as `aligned` computes its points.
Vec3 squared_extents(const TriangleMesh& mesh, const PrincipalFrame& frame,
                     const Eigen::Matrix3d& rotation) {
  Vec3 sum = Vec3::Zero();
  for (const Vec3& p : mesh.positions)
    sum += (rotation * frame.axes * (p - frame.center)).cwiseAbs2();
  return sum;
}

/// Per turned axis the factor to unit RMS extent (`per_axis`), else to unit RMS radius, from
/// the summed squares of `count` points.
Vec3 unit_scales(const Vec3& sum, std::size_t count, bool per_axis) {
  // Each principal axis scaled to unit RMS extent: a cow and a horse differ in proportions, and
  // their tips (nose, tail, hooves) only come close once length, height and width all match.
  Vec3 rms = (sum / std::max<std::size_t>(1, count)).cwiseSqrt();
  if (!per_axis) rms.setConstant(rms.norm());
  Vec3 inverse = Vec3::Ones();
  for (int i = 0; i < 3; ++i)
    if (rms[i] > 0.0) inverse[i] = 1.0 / rms[i];
  return inverse;
}

/// The affine map of `aligned`: into the principal frame, turned, scaled by `inverse`.
Eigen::Affine3d aligned_frame(const PrincipalFrame& frame, const Eigen::Matrix3d& rotation,
                              const Vec3& inverse) {
  Eigen::Affine3d out = Eigen::Affine3d::Identity();
  const Eigen::Matrix3d linear = inverse.asDiagonal() * rotation * frame.axes;
  out.linear() = linear;
  out.translation() = -linear * frame.center;
  return out;
}

/// Vertex positions in the mesh's principal frame, turned by `rotation` (axis order and signs),
/// at unit RMS radius, or with every axis at unit RMS extent when `per_axis`.
AlignedMesh aligned(const TriangleMesh& mesh, const PrincipalFrame& frame,
                    const Eigen::Matrix3d& rotation, bool per_axis) {
  AlignedMesh out;
  out.points.reserve(mesh.positions.size());
  Vec3 sum = Vec3::Zero();
  for (const Vec3& p : mesh.positions) {
    out.points.push_back(rotation * frame.axes * (p - frame.center));
    sum += out.points.back().cwiseAbs2();
  }
  const Vec3 inverse = unit_scales(sum, out.points.size(), per_axis);
  for (Vec3& p : out.points) p = p.cwiseProduct(inverse);
  out.frame = aligned_frame(frame, rotation, inverse);
  return out;
}

/// Evenly spread vertex subset (every stride-th vertex) for cheap shape distances.
std::vector<Vec3> subsample(const std::vector<Vec3>& points, std::size_t count) {
  const std::size_t stride = std::max<std::size_t>(1, points.size() / count);
  std::vector<Vec3> out;
  for (std::size_t i = 0; i < points.size(); i += stride) out.push_back(points[i]);
  return out;
}

/// Mean distance from each point of `from` to its nearest of `to` (indexed by `to_index`).
double one_sided_distance(const std::vector<Vec3>& from, const std::vector<Vec3>& to,
                          const PointIndex& to_index) {
  const std::vector<int> nearest = to_index.nearest(from);
  double sum = 0.0;
  for (std::size_t i = 0; i < from.size(); ++i) sum += (to[nearest[i]] - from[i]).norm();
  return sum / std::max<std::size_t>(1, from.size());
}

/// ICP correspondences both ways: each moving point with its nearest fixed point, and each
/// fixed point with its nearest moving point, as (moving, fixed). kd-trees (until 2026-12-17 a
/// brute-force scan, 8 % of the correspondence stage's instructions on max-planck -> venus):
/// the same nearest points, as the distances are computed alike; only an exact tie between two
/// different points may go the other way.
std::vector<std::pair<Vec3, Vec3>> closest_pairs(const std::vector<Vec3>& moving,
                                                 const std::vector<Vec3>& fixed,
                                                 const PointIndex& fixed_index) {
  const PointIndex moving_index(moving);
  const std::vector<int> to_fixed = fixed_index.nearest(moving);
  const std::vector<int> to_moving = moving_index.nearest(fixed);
  std::vector<std::pair<Vec3, Vec3>> pairs;
  pairs.reserve(moving.size() + fixed.size());
  for (std::size_t i = 0; i < moving.size(); ++i) pairs.push_back({moving[i], fixed[to_fixed[i]]});
  for (std::size_t i = 0; i < fixed.size(); ++i) pairs.push_back({moving[to_moving[i]], fixed[i]});
  return pairs;
}

/// Geodesic farthest-point samples: the first is the vertex farthest from the centroid, each
/// next one the vertex farthest along edges from all chosen so far.
std::vector<int> extremities(const TriangleMesh& mesh, const std::vector<Vec3>& points, int count) {
  const VertexRings rings(mesh);
  int first = 0;
  for (int v = 1; v < mesh.num_vertices(); ++v)
    if (points[v].squaredNorm() > points[first].squaredNorm()) first = v;
  std::vector<int> chosen{first};
  std::vector<double> dist = edge_path_distances(mesh, rings, chosen);
  while (static_cast<int>(chosen.size()) < count) {
    const int next = static_cast<int>(std::max_element(dist.begin(), dist.end()) - dist.begin());
    if (dist[next] <= 0.0) break;
    chosen.push_back(next);
    lower_edge_path_distances(mesh, rings, next, dist);
  }
  return chosen;
}

/// Affine ICP: moves `moving` (all points) by the affine map that best takes a subsample of it
/// onto its nearest points of `fixed` and back, a few rounds. After the rotation search the two
/// shapes overlap roughly; this brings their legs, heads and tails onto each other, so their tips
/// can be paired by distance. Returns the affine map it applied.
Eigen::Affine3d refine_alignment(const std::vector<Vec3>& fixed, std::vector<Vec3>& moving) {
  Eigen::Affine3d applied = Eigen::Affine3d::Identity();
  const std::vector<Vec3> f_sample = subsample(fixed, 400);
  const PointIndex f_index(f_sample);
  for (int round = 0; round < 12; ++round) {
    const auto pairs = closest_pairs(subsample(moving, 400), f_sample, f_index);
    // Least squares for [A | b]: minimize sum |A m + b - f|^2.
    Eigen::Matrix4d normal = Eigen::Matrix4d::Zero();
    Eigen::Matrix<double, 4, 3> rhs = Eigen::Matrix<double, 4, 3>::Zero();
    for (const auto& [m, f] : pairs) {
      const Eigen::Vector4d h(m.x(), m.y(), m.z(), 1.0);
      normal += h * h.transpose();
      rhs += h * f.transpose();
    }
    const Eigen::Matrix<double, 4, 3> x = normal.ldlt().solve(rhs);
    const Eigen::Matrix3d a = x.topRows<3>().transpose();
    const Vec3 b = x.row(3).transpose();
    if (!a.allFinite() || a.determinant() <= 0.0) break;  // degenerate: keep what we have
    for (Vec3& p : moving) p = a * p + b;
    Eigen::Affine3d step = Eigen::Affine3d::Identity();
    step.linear() = a;
    step.translation() = b;
    applied = step * applied;
  }
  return applied;
}

/// Rigid ICP with uniform scale (Umeyama) on samples, from the given start: the similarity that
/// best takes `moving` onto its nearest points of `fixed` and back. Returns the two-sided mean
/// distance after it and applies it to `moving`.
double fit_similarity(const std::vector<Vec3>& fixed, const PointIndex& fixed_index,
                      std::vector<Vec3>& moving, int rounds) {
  for (int round = 0; round < rounds; ++round) {
    const auto pairs = closest_pairs(moving, fixed, fixed_index);
    Eigen::Matrix3Xd from(3, pairs.size()), to(3, pairs.size());
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      from.col(static_cast<Eigen::Index>(k)) = pairs[k].first;
      to.col(static_cast<Eigen::Index>(k)) = pairs[k].second;
    }
    const Eigen::Matrix4d t = Eigen::umeyama(from, to, true);
    if (!t.allFinite()) break;
    for (Vec3& p : moving) p = t.topLeftCorner<3, 3>() * p + t.topRightCorner<3, 1>();
  }
  return one_sided_distance(moving, fixed, fixed_index) +
         one_sided_distance(fixed, moving, PointIndex(moving));
}

int extreme_vertex(const std::vector<Vec3>& points, const Vec3& direction) {
  int best = 0;
  for (int v = 1; v < static_cast<int>(points.size()); ++v)
    if (points[v].dot(direction) > points[best].dot(direction)) best = v;
  return best;
}

}  // namespace

std::vector<RigidStart> rigid_starts(const TriangleMesh& source, const TriangleMesh& target) {
  // Alignment: each of the 24 rotations that map principal axes onto principal axes (any
  // order, any signs, right-handed) starts a similarity ICP of the target onto the source (equal
  // RMS size); the best final fit wins. Axis order matters (a horse's height and length are
  // close, so its axes may come in another order than a cow's), and near-round shapes such as
  // heads have no reliable axes at all: only the fitted pose tells a face from a neck.
  const PrincipalFrame source_frame = principal_frame(source);
  const PrincipalFrame target_frame = principal_frame(target);
  const AlignedMesh s = aligned(source, source_frame, Eigen::Matrix3d::Identity(), false);
  const AlignedMesh t_unturned = aligned(target, target_frame, Eigen::Matrix3d::Identity(), false);
  const std::vector<Vec3> s_sample = subsample(s.points, 200);
  const PointIndex s_index(s_sample);
  const std::vector<Vec3> t_base = subsample(t_unturned.points, 200);
  const Eigen::Affine3d source_points =
      aligned(source, source_frame, Eigen::Matrix3d::Identity(), true).frame;
  // A turn by a signed axis permutation permutes and negates the coordinates exactly, so the
  // turned target's summed squares are the unturned ones permuted: each start's frame is what
  // `aligned` gives, without turning every target vertex 24 times.
  const Vec3 target_extents = squared_extents(target, target_frame, Eigen::Matrix3d::Identity());
  std::vector<RigidStart> starts;  // in rotation order
  const int permutations[6][3] = {{0, 1, 2}, {1, 2, 0}, {2, 0, 1}, {0, 2, 1}, {2, 1, 0}, {1, 0, 2}};
  for (const auto& perm : permutations)
    for (int signs = 0; signs < 8; ++signs) {
      Eigen::Matrix3d r = Eigen::Matrix3d::Zero();
      for (int i = 0; i < 3; ++i) r(i, perm[i]) = (signs >> i) & 1 ? -1.0 : 1.0;
      if (r.determinant() < 0) continue;
      std::vector<Vec3> t_sample = t_base;
      for (Vec3& p : t_sample) p = r * p;
      RigidStart start{
          r, fit_similarity(s_sample, s_index, t_sample, 6), {}, source_frame, target_frame};
      start.frames.source_frame = source_points;
      const Vec3 extents = r.cwiseAbs() * target_extents;
      start.frames.target_frame =
          aligned_frame(target_frame, r, unit_scales(extents, target.positions.size(), true));
      starts.push_back(std::move(start));
    }
  std::stable_sort(starts.begin(), starts.end(), [](const RigidStart& a, const RigidStart& b) {
    return a.residual < b.residual;
  });
  return starts;
}

ExtrinsicFit refined_fit(const TriangleMesh& source, const TriangleMesh& target,
                         const RigidStart& start) {
  const PrincipalFrame& source_frame = start.source_axes;
  const PrincipalFrame& target_frame = start.target_axes;
  const AlignedMesh source_points =
      aligned(source, source_frame, Eigen::Matrix3d::Identity(), true);
  ExtrinsicFit fit;
  fit.source = source_points.points;
  fit.source_frame = source_points.frame;
  AlignedMesh t = aligned(target, target_frame, start.rotation, true);
  fit.target = std::move(t.points);
  fit.target_frame = refine_alignment(fit.source, fit.target) * t.frame;
  return fit;
}

std::vector<ExtrinsicFit> extrinsic_fits(const TriangleMesh& source, const TriangleMesh& target,
                                         int count) {
  const std::vector<RigidStart> starts = rigid_starts(source, target);
  std::vector<ExtrinsicFit> out;
  for (int i = 0; i < count && i < static_cast<int>(starts.size()); ++i)
    out.push_back(refined_fit(source, target, starts[i]));
  return out;
}

ExtrinsicFit fit_extrinsically(const TriangleMesh& source, const TriangleMesh& target) {
  return extrinsic_fits(source, target, 1).front();
}

ExtrinsicFit fit_applied_to(const ExtrinsicFit& fit, const TriangleMesh& source,
                            const TriangleMesh& target) {
  ExtrinsicFit out;
  out.source_frame = fit.source_frame;
  out.target_frame = fit.target_frame;
  for (const Vec3& p : source.positions) out.source.push_back(fit.source_frame * p);
  for (const Vec3& p : target.positions) out.target.push_back(fit.target_frame * p);
  return out;
}

std::vector<VertexPair> choose_features(const TriangleMesh& source, const TriangleMesh& target,
                                        const FeatureSelectionOptions& options) {
  return choose_features(source, target, fit_extrinsically(source, target), options);
}

std::vector<VertexPair> choose_features(const TriangleMesh& source, const TriangleMesh& target,
                                        const ExtrinsicFit& fit,
                                        const FeatureSelectionOptions& options) {
  const AlignedMesh sa{fit.source}, t{fit.target};
  std::vector<VertexPair> pairs;
  auto separated = [&](const VertexPair& p) {
    for (const VertexPair& q : pairs)
      if (p.source == q.source || p.target == q.target ||
          (sa.points[p.source] - sa.points[q.source]).norm() < options.min_separation ||
          (t.points[p.target] - t.points[q.target]).norm() < options.min_separation)
        return false;
    return true;
  };

  // Extremities paired by mutual nearest neighbour in the aligned frame, most prominent first.
  const std::vector<int> se = extremities(source, sa.points, options.extremity_samples);
  const std::vector<int> te = extremities(target, t.points, options.extremity_samples);
  auto nearest = [](const Vec3& p, const std::vector<int>& ids, const std::vector<Vec3>& pts) {
    int best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (int id : ids)
      if (const double d = (pts[id] - p).squaredNorm(); d < best_d) best_d = d, best = id;
    return best;
  };
  for (int a : se) {
    const int b = nearest(sa.points[a], te, t.points);
    if (b < 0 || nearest(t.points[b], se, sa.points) != a) continue;
    if ((sa.points[a] - t.points[b]).norm() > options.match_radius) continue;
    const VertexPair p{a, b};
    if (separated(p)) pairs.push_back(p);
  }
  // Too few extremities agree (nearly round or very different shapes): the extremes along the
  // aligned axes, then along the diagonals. Not earlier: several tips (four hooves) tie for an
  // axis extreme, and the tie breaks differently on the two meshes.
  const std::size_t wanted = static_cast<std::size_t>(std::max(4, options.min_features));
  std::vector<Vec3> directions;
  for (int axis = 0; axis < 3; ++axis)
    for (double sign : {1.0, -1.0}) directions.push_back(sign * Vec3::Unit(axis));
  for (double x : {1.0, -1.0})
    for (double y : {1.0, -1.0})
      for (double z : {1.0, -1.0}) directions.push_back(Vec3(x, y, z).normalized());
  for (std::size_t k = 0; k < directions.size() && pairs.size() < wanted; ++k) {
    const VertexPair p{extreme_vertex(sa.points, directions[k]),
                       extreme_vertex(t.points, directions[k])};
    // The first four need only be distinct (a layout needs four); more must also be apart.
    const bool used = std::any_of(pairs.begin(), pairs.end(), [&](const VertexPair& q) {
      return q.source == p.source || q.target == p.target;
    });
    if (used || (pairs.size() >= 4 && !separated(p))) continue;
    pairs.push_back(p);
  }
  return pairs;
}

int min_features_for_size(int vertices) { return std::clamp(vertices / 80000, 4, 12); }

}  // namespace metamorph
