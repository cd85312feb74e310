#include "layout/feature_selection.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "embedding/principal_frame.h"
#include "layout/mesh_paths.h"

namespace metamorph {
namespace {

/// Vertex positions in the mesh's principal frame, scaled to unit RMS radius.
struct AlignedMesh {
  std::vector<Vec3> points;
};

AlignedMesh aligned(const TriangleMesh& mesh, const Eigen::Matrix3d& signs) {
  const PrincipalFrame frame = principal_frame(mesh);
  AlignedMesh out;
  out.points.reserve(mesh.positions.size());
  double sum = 0.0;
  for (const Vec3& p : mesh.positions) {
    out.points.push_back(signs * frame.axes * (p - frame.center));
    sum += out.points.back().squaredNorm();
  }
  const double rms = std::sqrt(sum / std::max<std::size_t>(1, out.points.size()));
  if (rms > 0.0)
    for (Vec3& p : out.points) p /= rms;
  return out;
}

/// Evenly spread vertex subset (every stride-th vertex) for cheap shape distances.
std::vector<Vec3> subsample(const std::vector<Vec3>& points, std::size_t count) {
  const std::size_t stride = std::max<std::size_t>(1, points.size() / count);
  std::vector<Vec3> out;
  for (std::size_t i = 0; i < points.size(); i += stride) out.push_back(points[i]);
  return out;
}

double one_sided_distance(const std::vector<Vec3>& from, const std::vector<Vec3>& to) {
  double sum = 0.0;
  for (const Vec3& p : from) {
    double best = std::numeric_limits<double>::infinity();
    for (const Vec3& q : to) best = std::min(best, (p - q).squaredNorm());
    sum += std::sqrt(best);
  }
  return sum / std::max<std::size_t>(1, from.size());
}

/// Geodesic farthest-point samples: the first is the vertex farthest from the centroid, each
/// next one the vertex farthest along edges from all chosen so far.
std::vector<int> extremities(const TriangleMesh& mesh, const std::vector<Vec3>& points,
                             int count) {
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
    // Incremental Dijkstra from the new sample, pruned where it does not improve.
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
    dist[next] = 0.0;
    queue.push({0.0, next});
    while (!queue.empty()) {
      const auto [d, v] = queue.top();
      queue.pop();
      if (d > dist[v]) continue;
      for (int u : rings.ring(v)) {
        const double du = d + (mesh.positions[u] - mesh.positions[v]).norm();
        if (du < dist[u]) {
          dist[u] = du;
          queue.push({du, u});
        }
      }
    }
  }
  return chosen;
}

int extreme_vertex(const std::vector<Vec3>& points, const Vec3& direction) {
  int best = 0;
  for (int v = 1; v < static_cast<int>(points.size()); ++v)
    if (points[v].dot(direction) > points[best].dot(direction)) best = v;
  return best;
}

}  // namespace

std::vector<VertexPair> choose_features(const TriangleMesh& source, const TriangleMesh& target,
                                        const FeatureSelectionOptions& options) {
  // Alignment: the target's axis signs that best fit the source's shape.
  const AlignedMesh s = aligned(source, Eigen::Matrix3d::Identity());
  const std::vector<Vec3> s_sample = subsample(s.points, 800);
  AlignedMesh t;
  double best_fit = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& d : {Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(1, -1, -1),
                                  Eigen::Vector3d(-1, 1, -1), Eigen::Vector3d(-1, -1, 1)}) {
    AlignedMesh candidate = aligned(target, d.asDiagonal());
    const std::vector<Vec3> t_sample = subsample(candidate.points, 800);
    const double fit =
        one_sided_distance(s_sample, t_sample) + one_sided_distance(t_sample, s_sample);
    if (fit < best_fit * (1.0 - 1e-12)) {
      best_fit = fit;
      t = std::move(candidate);
    }
  }

  std::vector<VertexPair> pairs;
  auto separated = [&](const VertexPair& p) {
    for (const VertexPair& q : pairs)
      if (p.source == q.source || p.target == q.target ||
          (s.points[p.source] - s.points[q.source]).norm() < options.min_separation ||
          (t.points[p.target] - t.points[q.target]).norm() < options.min_separation)
        return false;
    return true;
  };

  // Extremities paired by mutual nearest neighbour in the aligned frame, most prominent first.
  const std::vector<int> se = extremities(source, s.points, options.extremity_samples);
  const std::vector<int> te = extremities(target, t.points, options.extremity_samples);
  auto nearest = [](const Vec3& p, const std::vector<int>& ids, const std::vector<Vec3>& pts) {
    int best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (int id : ids)
      if (const double d = (pts[id] - p).squaredNorm(); d < best_d) best_d = d, best = id;
    return best;
  };
  for (int a : se) {
    const int b = nearest(s.points[a], te, t.points);
    if (b < 0 || nearest(t.points[b], se, s.points) != a) continue;
    if ((s.points[a] - t.points[b]).norm() > options.match_radius) continue;
    const VertexPair p{a, b};
    if (separated(p)) pairs.push_back(p);
  }
  // The extremes along the aligned axes correspond by construction.
  for (int axis = 0; axis < 3; ++axis)
    for (double sign : {1.0, -1.0}) {
      const Vec3 d = sign * Vec3::Unit(axis);
      const VertexPair p{extreme_vertex(s.points, d), extreme_vertex(t.points, d)};
      if (separated(p)) pairs.push_back(p);
    }
  // Tiny or nearly round meshes: any distinct axis extremes will do.
  for (int axis = 0; axis < 3 && pairs.size() < 4; ++axis)
    for (double sign : {1.0, -1.0}) {
      const Vec3 d = sign * Vec3::Unit(axis);
      const VertexPair p{extreme_vertex(s.points, d), extreme_vertex(t.points, d)};
      const bool used = std::any_of(pairs.begin(), pairs.end(), [&](const VertexPair& q) {
        return q.source == p.source || q.target == p.target;
      });
      if (!used && pairs.size() < 4) pairs.push_back(p);
    }
  return pairs;
}

}  // namespace metamorph
