#include "correspondence/nonrigid_refinement.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "correspondence/mesh_proxy.h"
#include "correspondence/zoomout.h"
#include "mesh/point_index.h"
#include "mesh/vertex_normals.h"

namespace metamorph {
namespace {

/// Per query, the nearest of `points` whose normal faces the query's way (cosine above
/// `facing`) among its `k` nearest; when none does, the nearest (`nearest_when_none`) or -1.
/// The nearest point is tried first and the k nearest searched only where it faces away (once
/// the shapes lie on each other, most do not): the same result for a fraction of the search.
std::vector<int> facing_nearest(const std::vector<Vec3>& points, const std::vector<Vec3>& normals,
                                const std::vector<Vec3>& queries,
                                const std::vector<Vec3>& query_normals, int k, double facing,
                                bool nearest_when_none) {
  const PointIndex index(points);
  std::vector<int> out = index.nearest(queries);
  std::vector<int> away;
  std::vector<Vec3> away_queries;
  for (std::size_t q = 0; q < queries.size(); ++q)
    if (normals[out[q]].dot(query_normals[q]) <= facing) {
      away.push_back(static_cast<int>(q));
      away_queries.push_back(queries[q]);
    }
  if (away.empty()) return out;
  const std::vector<int> near = index.nearest(away_queries, k);
  for (std::size_t i = 0; i < away.size(); ++i) {
    const int q = away[i];
    if (!nearest_when_none) out[q] = -1;
    for (int j = 1; j < k; ++j)
      if (const int p = near[i * k + j]; normals[p].dot(query_normals[q]) > facing) {
        out[q] = p;
        break;
      }
  }
  return out;
}

/// The source proxy moved by the orientation-preserving similarity that best takes it onto its
/// images under `map` (Umeyama; Eigen's keeps the determinant positive).
std::vector<Vec3> similarity_start(const TriangleMesh& source, const TriangleMesh& target,
                                   const std::vector<int>& map) {
  const Eigen::Index n = static_cast<Eigen::Index>(map.size());
  Eigen::Matrix3Xd from(3, n), to(3, n);
  for (Eigen::Index v = 0; v < n; ++v) {
    from.col(v) = source.positions[v];
    to.col(v) = target.positions[map[v]];
  }
  const Eigen::Matrix4d t = Eigen::umeyama(from, to, true);
  std::vector<Vec3> moved(n);
  for (Eigen::Index v = 0; v < n; ++v)
    moved[v] = t.topLeftCorner<3, 3>() * from.col(v) + t.topRightCorner<3, 1>();
  return moved;
}

/// One least-squares solve of the displacement coefficients (K x 3) for the current pairs:
/// per source vertex the summed weight of the pairs it is in and the summed weighted offsets
/// from its start position, so the normal equations are Phi^T diag(weight) Phi + stiffness
/// (built from the pulled rows only, as a symmetric rank update).
Eigen::MatrixXd solve_displacement(const Eigen::MatrixXd& basis, const Eigen::VectorXd& values,
                                   const Eigen::VectorXd& weight, const Eigen::MatrixX3d& offset,
                                   double stiffness) {
  const Eigen::Index k = basis.cols();
  std::vector<Eigen::Index> rows;
  for (Eigen::Index v = 0; v < weight.size(); ++v)
    if (weight[v] > 0.0) rows.push_back(v);
  Eigen::MatrixXd scaled(k, static_cast<Eigen::Index>(rows.size()));
  Eigen::MatrixX3d rhs = Eigen::MatrixX3d::Zero(k, 3);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Eigen::Index v = rows[i];
    scaled.col(static_cast<Eigen::Index>(i)) = std::sqrt(weight[v]) * basis.row(v).transpose();
    rhs += basis.row(v).transpose() * offset.row(v);
  }
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(k, k);
  a.selfadjointView<Eigen::Lower>().rankUpdate(scaled);
  const double top = std::max(1e-12, values[k - 1]);
  for (Eigen::Index i = 0; i < k; ++i) a(i, i) += stiffness * std::max(0.0, values[i]) / top;
  // No pulls (nothing faces the same way: a degenerate proxy) leave the constant function
  // unpinned: no displacement then, rather than a singular solve.
  if (rows.empty()) return Eigen::MatrixX3d::Zero(k, 3);
  Eigen::MatrixXd c = a.selfadjointView<Eigen::Lower>().ldlt().solve(rhs);
  if (!c.allFinite()) c.setZero();
  return c;
}

/// Whether the deformed source vertex of `l` (at `at`) is where the landmark says: within its
/// reach of the target vertex and nearer to it than to any rival.
bool agrees(const Landmark& l, const Vec3& at, const TriangleMesh& target) {
  const double d = (at - target.positions[l.target]).norm();
  return d < l.reach && std::none_of(l.rivals.begin(), l.rivals.end(),
                                     [&](int r) { return (at - target.positions[r]).norm() < d; });
}

}  // namespace

RefinedMap refine_nonrigid(const SpectralShape& source, const SpectralShape& target,
                           const std::vector<int>& map, const std::vector<Landmark>& landmarks,
                           const NonrigidOptions& options) {
  const TriangleMesh& s = source.proxy.mesh;
  const TriangleMesh& t = target.proxy.mesh;
  const std::size_t n = s.positions.size();
  const std::vector<Vec3> start = similarity_start(s, t, map);
  const std::vector<Vec3> target_normals = unit_vertex_normals(t.positions, t.faces);
  // The drawn vertices, their masses scaled so each direction's data term weighs about 1.
  const std::vector<int> source_rows = sample_rows(static_cast<Eigen::Index>(n), options.samples);
  const std::vector<int> target_rows =
      sample_rows(static_cast<Eigen::Index>(t.positions.size()), options.samples);
  std::vector<Vec3> target_points, target_point_normals;
  double source_drawn = 0.0, target_drawn = 0.0;
  for (int v : source_rows) source_drawn += source.mass[v];
  for (int j : target_rows) {
    target_points.push_back(t.positions[j]);
    target_point_normals.push_back(target_normals[j]);
    target_drawn += target.mass[j];
  }
  const int available = static_cast<int>(source.spectrum.vectors.cols());
  std::vector<Vec3> moved = start;
  RefinedMap out;
  auto landing = [&] {
    return facing_nearest(t.positions, target_normals, moved, unit_vertex_normals(moved, s.faces),
                          options.neighbours, options.facing, true);
  };
  for (int level : options.levels) {
    if (!landmarks.empty() && level >= options.landmark_level && out.unpulled.empty())
      out.unpulled = landing();
    const int k = std::min(level, available);
    const Eigen::MatrixXd basis = source.spectrum.vectors.leftCols(k);
    const Eigen::VectorXd values = source.spectrum.values.head(k);
    for (int round = 0; round < options.rounds; ++round) {
      const std::vector<Vec3> normals = unit_vertex_normals(moved, s.faces);
      std::vector<Vec3> queries, query_normals;
      for (int v : source_rows) {
        queries.push_back(moved[v]);
        query_normals.push_back(normals[v]);
      }
      const std::vector<int> forward =
          facing_nearest(t.positions, target_normals, queries, query_normals, options.neighbours,
                         options.facing, false);
      const std::vector<int> backward =
          facing_nearest(moved, normals, target_points, target_point_normals, options.neighbours,
                         options.facing, false);
      Eigen::VectorXd weight = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
      Eigen::MatrixX3d offset = Eigen::MatrixX3d::Zero(static_cast<Eigen::Index>(n), 3);
      auto pull = [&](int v, const Vec3& to, double w) {
        weight[v] += w;
        offset.row(v) += w * (to - start[v]).transpose();
      };
      for (std::size_t i = 0; i < source_rows.size(); ++i)
        if (forward[i] >= 0)
          pull(source_rows[i], t.positions[forward[i]], source.mass[source_rows[i]] / source_drawn);
      for (std::size_t i = 0; i < target_rows.size(); ++i)
        if (backward[i] >= 0)
          pull(backward[i], target_points[i], target.mass[target_rows[i]] / target_drawn);
      for (const Landmark& l : landmarks)
        if (level >= options.landmark_level && agrees(l, moved[l.source], t))
          pull(l.source, t.positions[l.target], options.landmark_weight / double(landmarks.size()));
      const Eigen::MatrixX3d displacement =
          basis * solve_displacement(basis, values, weight, offset, options.stiffness);
      for (std::size_t v = 0; v < n; ++v)
        moved[v] = start[v] + displacement.row(static_cast<Eigen::Index>(v)).transpose();
    }
  }
  out.map = landing();
  if (out.unpulled.empty()) out.unpulled = out.map;
  out.start = start;
  out.deformed = std::move(moved);
  return out;
}

}  // namespace metamorph
