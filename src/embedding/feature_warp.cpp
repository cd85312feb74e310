#include "embedding/feature_warp.h"

#include <Eigen/Dense>
#include <cmath>
#include <set>

#include "core/errors.h"
#include "embedding/embedding.h"

namespace metamorph {
namespace {

double squared_distance(const Point2& a, const Point2& b) {
  const double dx = a.x - b.x, dy = a.y - b.y;
  return dx * dx + dy * dy;
}

/// The thin-plate kernel r^2 log r, from r^2.
double thin_plate(double r2) { return r2 > 0.0 ? 0.5 * r2 * std::log(r2) : 0.0; }

}  // namespace

FeatureWarp warp_to_features(const TriangleMesh& mesh, const BoundaryLayout& layout,
                             const std::vector<Point2>& positions,
                             const std::vector<WarpFeature>& features) {
  FeatureWarp out;
  out.positions = positions;
  if (features.empty()) return out;
  std::set<int> seen;
  for (const WarpFeature& f : features) {
    if (f.vertex < 0 || f.vertex >= mesh.num_vertices() || layout.is_boundary(f.vertex))
      throw UsageError("a warp feature must be an interior vertex of its patch");
    if (!seen.insert(f.vertex).second) throw UsageError("a warp feature repeats");
  }

  // Constraint points: the features (displaced to their targets) and boundary anchors (fixed).
  std::vector<Point2> centres;
  std::vector<Point2> displacement;
  for (const WarpFeature& f : features) {
    centres.push_back(positions[f.vertex]);
    displacement.push_back(
        {f.target.x - positions[f.vertex].x, f.target.y - positions[f.vertex].y});
  }
  const std::vector<int>& loop = layout.loop;
  const std::size_t step = std::max<std::size_t>(1, loop.size() / kWarpBoundaryAnchors);
  for (std::size_t i = 0; i < loop.size(); ++i)
    if (i % step == 0 || layout.corner_index_of[loop[i]] >= 0) {
      centres.push_back(positions[loop[i]]);
      displacement.push_back({0.0, 0.0});
    }

  // [K P; P^T 0] [w; a] = [d; 0] for both displacement coordinates at once.
  const int n = static_cast<int>(centres.size());
  Eigen::MatrixXd system = Eigen::MatrixXd::Zero(n + 3, n + 3);
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n + 3, 2);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) system(i, j) = thin_plate(squared_distance(centres[i], centres[j]));
    system(i, n) = system(n, i) = 1.0;
    system(i, n + 1) = system(n + 1, i) = centres[i].x;
    system(i, n + 2) = system(n + 2, i) = centres[i].y;
    rhs(i, 0) = displacement[i].x;
    rhs(i, 1) = displacement[i].y;
  }
  const Eigen::MatrixXd coefficients = system.fullPivLu().solve(rhs);

  for (int v = 0; v < mesh.num_vertices(); ++v) {
    if (layout.is_boundary(v)) continue;  // exactly on its side, as the layout put it
    const Point2 p = positions[v];
    double dx = coefficients(n, 0) + coefficients(n + 1, 0) * p.x + coefficients(n + 2, 0) * p.y;
    double dy = coefficients(n, 1) + coefficients(n + 1, 1) * p.x + coefficients(n + 2, 1) * p.y;
    for (int i = 0; i < n; ++i) {
      const double k = thin_plate(squared_distance(p, centres[i]));
      dx += coefficients(i, 0) * k;
      dy += coefficients(i, 1) * k;
    }
    out.positions[v] = {p.x + dx, p.y + dy};
  }
  for (const WarpFeature& f : features) out.positions[f.vertex] = f.target;  // no rounding left
  out.first_folded_face = first_folded_face(mesh.faces, out.positions);
  return out;
}

}  // namespace metamorph
