#include "embedding/side_parameterization.h"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <array>
#include <cmath>

namespace metamorph {
namespace {

/// A vertex's domain position as an affine function of the unknowns: p = c + Σ coef·z[var],
/// with up to two terms per coordinate (an interior vertex: x and y; a side vertex: its
/// parameter along the side's direction; a corner: none).
struct AffinePoint {
  Point2 constant{0.0, 0.0};
  int var = -1;  ///< first unknown (interior: x, then y is var + 1; side: its parameter)
  bool interior = false;
  Point2 direction{0.0, 0.0};  ///< a side vertex: the side's vector
};

/// Non-negative cotangent weight of every edge (each face adds half the cotangent of the angle
/// opposite the edge), as (a < b, w) merged over the faces.
std::vector<std::pair<std::array<int, 2>, double>> cotangent_weights(const TriangleMesh& mesh) {
  std::vector<std::pair<std::array<int, 2>, double>> halves;
  halves.reserve(mesh.faces.size() * 3);
  for (const Face& f : mesh.faces)
    for (int k = 0; k < 3; ++k) {
      const int o = f[k], a = f[(k + 1) % 3], b = f[(k + 2) % 3];
      const Vec3 ea = mesh.positions[a] - mesh.positions[o];
      const Vec3 eb = mesh.positions[b] - mesh.positions[o];
      const double cross = ea.cross(eb).norm();
      // A degenerate corner gets a large finite weight, not an infinite one.
      const double cot = std::clamp(ea.dot(eb) / std::max(cross, 1e-300), -1e4, 1e4);
      halves.push_back({{std::min(a, b), std::max(a, b)}, 0.5 * cot});
    }
  std::sort(halves.begin(), halves.end());
  std::vector<std::pair<std::array<int, 2>, double>> merged;
  for (const auto& h : halves) {
    if (!merged.empty() && merged.back().first == h.first)
      merged.back().second += h.second;
    else
      merged.push_back(h);
  }
  // Obtuse pairs give negative weights; clamped (with a small floor) the matrix is a weighted
  // graph Laplacian, positive definite with the corners fixed, on any mesh.
  double mean = 0.0;
  for (auto& m : merged) mean += std::abs(m.second);
  mean = merged.empty() ? 1.0 : mean / merged.size();
  for (auto& m : merged) m.second = std::max(m.second, 1e-3 * mean);
  return merged;
}

}  // namespace

std::vector<double> conformal_side_params(const TriangleMesh& mesh, const BoundaryLayout& layout,
                                          const DiskDomain& domain) {
  const int nv = mesh.num_vertices();
  const int k = domain.corner_count();
  std::vector<AffinePoint> point(nv);
  int unknowns = 0;
  for (int v = 0; v < nv; ++v) {
    AffinePoint& p = point[v];
    if (!layout.is_boundary(v)) {
      p.interior = true;
      p.var = unknowns;
      unknowns += 2;
    } else if (layout.corner_index_of[v] >= 0) {
      p.constant = domain.corner(layout.corner_index_of[v]);
    } else {
      const int side = layout.side_of[v];
      const Point2 a = domain.corner(side), b = domain.corner((side + 1) % k);
      p.constant = a;
      p.direction = {b.x - a.x, b.y - a.y};
      p.var = unknowns++;
    }
  }
  if (unknowns == 0) return {};
  // Σ w |p_i − p_j|²: per edge, the residual's coefficients on at most four unknowns.
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(unknowns);
  for (const auto& [edge, w] : cotangent_weights(mesh)) {
    std::array<std::pair<int, std::array<double, 2>>, 4> terms;  // (unknown, (dx, dy))
    int count = 0;
    for (int end = 0; end < 2; ++end) {
      const AffinePoint& p = point[edge[end]];
      const double sign = end == 0 ? 1.0 : -1.0;
      if (p.interior) {
        terms[count++] = {p.var, {sign, 0.0}};
        terms[count++] = {p.var + 1, {0.0, sign}};
      } else if (p.var >= 0) {
        terms[count++] = {p.var, {sign * p.direction.x, sign * p.direction.y}};
      }
    }
    const Point2& c0 = point[edge[0]].constant;
    const Point2& c1 = point[edge[1]].constant;
    const double kx = c0.x - c1.x, ky = c0.y - c1.y;
    for (int i = 0; i < count; ++i) {
      const auto& [vi, di] = terms[i];
      rhs[vi] -= w * (di[0] * kx + di[1] * ky);
      for (int j = 0; j < count; ++j) {
        const auto& [vj, dj] = terms[j];
        triplets.emplace_back(vi, vj, w * (di[0] * dj[0] + di[1] * dj[1]));
      }
    }
  }
  Eigen::SparseMatrix<double> matrix(unknowns, unknowns);
  matrix.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(matrix);
  if (solver.info() != Eigen::Success) return {};
  const Eigen::VectorXd z = solver.solve(rhs);
  if (solver.info() != Eigen::Success || !z.allFinite()) return {};
  std::vector<double> params(nv, -1.0);
  // Along each side in loop order, the parameters made non-decreasing and kept in [0, 1] (the
  // conformal map of a convex polygon keeps the boundary order; rounding may not).
  double previous = 0.0;
  for (int v : layout.loop) {
    if (layout.corner_index_of[v] >= 0) {
      previous = 0.0;
      continue;
    }
    previous = std::clamp(z[point[v].var], previous, 1.0);
    params[v] = previous;
  }
  return params;
}

}  // namespace metamorph
