#include "embedding/embedding.h"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/Sparse>
#include <Eigen/SparseLU>
#include <Eigen/UmfPackSupport>
#include <cmath>
#include <string>

#include "core/errors.h"

namespace metamorph {
namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;

// tan(theta/2) of the angle between a and b, in the form that stays accurate for small angles.
double tan_half_angle(const Vec3& a, const Vec3& b) {
  const double cross = a.cross(b).norm();
  const double denom = a.norm() * b.norm() + a.dot(b);
  return denom > 0.0 ? cross / denom : 1e300;
}

enum class SolveMethod { iterative, direct };

// From this many unknowns a patch is solved directly first (UMFPACK's sparse LU, SuiteSparse):
// BiCGSTAB + ILUT grows faster than the patch (14 iterations at 200k unknowns against 5 at 20k),
// the LU less so; on a mean-value disk system 1.6x faster at 90k unknowns, 1.7x at 200k, and
// exact to rounding (residual 1e-15 against the iteration's 1e-10). Below it the iteration
// stays first: every pair up to venus's 50k vertices keeps its embeddings bit for bit.
constexpr int kDirectFirstFrom = 60000;

/// x with matrix * x = rhs by UMFPACK, refined once by the residual (nearly degenerate patches
/// are judged by exact predicates); empty when the matrix does not factorize.
Eigen::MatrixXd direct_solve(const SparseMatrix& matrix, const Eigen::MatrixXd& rhs) {
  Eigen::UmfPackLU<SparseMatrix> lu;
  lu.compute(matrix);
  if (lu.info() != Eigen::Success) return {};
  Eigen::MatrixXd x = lu.solve(rhs);
  const Eigen::MatrixXd residual = rhs - matrix * x;
  x += lu.solve(residual);
  return x;
}

// The linear system of a patch's interior vertices.
struct EmbeddingSystem {
  SparseMatrix matrix;
  Eigen::MatrixXd rhs;  // two columns: x and y
};

// The mean-value (or uniform) equations of the interior vertices, the boundary's known
// positions moved to the right-hand side. \p unknown numbers the interior vertices (-1 on the
// boundary), \p pos holds the boundary's positions.
EmbeddingSystem assemble_system(const TriangleMesh& mesh, const std::vector<Point2>& pos,
                                const std::vector<int>& unknown, int unknowns,
                                EmbeddingWeights weights) {
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(mesh.faces.size() * 6);
  for (const Face& f : mesh.faces) {
    for (int i = 0; i < 3; ++i) {
      const int a = f[i], b = f[(i + 1) % 3], c = f[(i + 2) % 3];
      if (unknown[a] < 0) continue;
      const Vec3 eb = mesh.positions[b] - mesh.positions[a];
      const Vec3 ec = mesh.positions[c] - mesh.positions[a];
      double wb = 1.0, wc = 1.0;
      if (weights == EmbeddingWeights::mean_value) {
        const double t = tan_half_angle(eb, ec);
        wb = t / eb.norm();
        wc = t / ec.norm();
      } else {
        wb = wc = 0.5;  // each interior edge is seen from two faces
      }
      triplets.emplace_back(unknown[a], unknown[a], wb + wc);
      triplets.emplace_back(unknown[a], b, -wb);  // column index = vertex for now
      triplets.emplace_back(unknown[a], c, -wc);
    }
  }
  // Move known (boundary) columns to the right-hand side.
  std::vector<Eigen::Triplet<double>> system;
  system.reserve(triplets.size());
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(unknowns, 2);
  for (std::size_t i = 0; i < triplets.size(); ++i) {
    const auto& t = triplets[i];
    const bool diagonal = i % 3 == 0;
    if (diagonal) {
      system.push_back(t);
    } else if (unknown[t.col()] >= 0) {
      system.emplace_back(t.row(), unknown[t.col()], t.value());
    } else {
      rhs(t.row(), 0) -= t.value() * pos[t.col()].x;
      rhs(t.row(), 1) -= t.value() * pos[t.col()].y;
    }
  }
  SparseMatrix matrix(unknowns, unknowns);
  matrix.setFromTriplets(system.begin(), system.end());
  matrix.makeCompressed();
  return {std::move(matrix), std::move(rhs)};
}

// BiCGSTAB + ILUT first for patches below kDirectFirstFrom, UMFPACK first above; Eigen's
// SparseLU when both fail.
/// \throw InternalError when no solver factorizes the matrix.
Eigen::MatrixXd solve_system(const SparseMatrix& matrix, const Eigen::MatrixXd& rhs,
                             SolveMethod method) {
  const int unknowns = static_cast<int>(matrix.rows());
  Eigen::MatrixXd x;
  bool solved = false;
  const bool large = unknowns >= kDirectFirstFrom;
  if (method == SolveMethod::iterative && !large) {
    // BiCGSTAB with an incomplete LU preconditioner beats a sparse LU on large patches (about
    // 1.3x at 50k vertices, and it needs less memory); the caller falls back to the direct solve
    // if the result is not fold-over free in exact arithmetic.
    Eigen::BiCGSTAB<SparseMatrix, Eigen::IncompleteLUT<double>> solver;
    // A strong preconditioner pays on large patches: fewer iterations (19 instead of 42 at
    // 230k unknowns) outweigh the denser factors (measured 12 % faster at 500k, the same at 50k).
    solver.preconditioner().setDroptol(1e-5);
    solver.preconditioner().setFillfactor(30);
    solver.setTolerance(1e-10);
    solver.setMaxIterations(1000);
    solver.compute(matrix);
    if (solver.info() == Eigen::Success) {
      x = solver.solve(rhs);
      solved = solver.info() == Eigen::Success;
    }
  }
  if (!solved && large) {
    x = direct_solve(matrix, rhs);
    solved = x.rows() == unknowns;
  }
  if (!solved) {
    Eigen::SparseLU<SparseMatrix, Eigen::COLAMDOrdering<int>> lu;
    lu.compute(matrix);
    if (lu.info() != Eigen::Success)
      throw InternalError("embedding system could not be factorized");
    x = lu.solve(rhs);
    // One step of iterative refinement: the residual of nearly degenerate patches matters when
    // exact predicates judge the result.
    const Eigen::MatrixXd residual = rhs - matrix * x;
    x += lu.solve(residual);
  }
  return x;
}

std::vector<Point2> solve(const TriangleMesh& mesh, const BoundaryLayout& layout,
                          const DiskDomain& domain, EmbeddingWeights weights, SolveMethod method) {
  const int nv = mesh.num_vertices();
  std::vector<Point2> pos(nv);
  std::vector<int> unknown(nv, -1);
  int unknowns = 0;
  for (int v = 0; v < nv; ++v) {
    if (layout.is_boundary(v)) {
      const int c = layout.corner_index_of[v];
      pos[v] =
          c >= 0 ? domain.corner(c) : domain.point_on_side(layout.side_of[v], layout.param_of[v]);
    } else {
      unknown[v] = unknowns++;
    }
  }
  if (unknowns == 0) return pos;
  const EmbeddingSystem system = assemble_system(mesh, pos, unknown, unknowns, weights);
  const Eigen::MatrixXd x = solve_system(system.matrix, system.rhs, method);
  for (int v = 0; v < nv; ++v)
    if (unknown[v] >= 0) pos[v] = {x(unknown[v], 0), x(unknown[v], 1)};
  return pos;
}

}  // namespace

int first_folded_face(const std::vector<Face>& faces, const std::vector<Point2>& positions) {
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const Face& t = faces[f];
    if (orient2d(positions[t[0]], positions[t[1]], positions[t[2]]) <= 0)
      return static_cast<int>(f);
  }
  return -1;
}

Outcome<Embedding> embed_disk(const TriangleMesh& mesh, const BoundaryLayout& layout,
                              const DiskDomain& domain, const std::filesystem::path& file) {
  int folded = -1;
  const std::pair<EmbeddingWeights, SolveMethod> attempts[] = {
      {EmbeddingWeights::mean_value, SolveMethod::iterative},
      {EmbeddingWeights::mean_value, SolveMethod::direct},
      {EmbeddingWeights::uniform, SolveMethod::direct}};
  int unknowns = 0;
  for (int v = 0; v < mesh.num_vertices(); ++v) unknowns += !layout.is_boundary(v);
  for (const auto& [weights, method] : attempts) {
    // A large patch's first attempt is already the direct solve.
    if (unknowns >= kDirectFirstFrom && weights == EmbeddingWeights::mean_value &&
        method == SolveMethod::direct)
      continue;
    Embedding e;
    e.positions = solve(mesh, layout, domain, weights, method);
    e.weights_used = weights;
    folded = first_folded_face(mesh.faces, e.positions);
    if (folded < 0) return e;
  }
  return Failure{
      file,
      "the disk embedding folds over at face " + std::to_string(folded) +
          " even with uniform weights: the patch is too degenerate for one disk (a long protrusion "
          "squeezes below double precision in the domain)"};
}

}  // namespace metamorph
