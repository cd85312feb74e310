#include "correspondence/laplace_beltrami.h"

#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/SymGEigsShiftSolver.h>

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <numeric>

#include "core/errors.h"

namespace metamorph {
namespace {

/// (W - sigma M)^{-1} x for Spectra's shift-invert mode, by a simplicial LDL^T.
class ShiftInvertLdlt {
 public:
  using Scalar = double;
  ShiftInvertLdlt(const Eigen::SparseMatrix<double>& w, const Eigen::VectorXd& mass)
      : w_(w), mass_(mass) {}
  Eigen::Index rows() const { return w_.rows(); }
  Eigen::Index cols() const { return w_.cols(); }
  void set_shift(double sigma) {
    Eigen::SparseMatrix<double> shifted = w_;
    for (Eigen::Index i = 0; i < shifted.rows(); ++i) shifted.coeffRef(i, i) -= sigma * mass_[i];
    solver_.compute(shifted);
    if (solver_.info() != Eigen::Success)
      throw InternalError("the shifted Laplacian could not be factorized");
  }
  void perform_op(const double* x_in, double* y_out) const {
    Eigen::Map<const Eigen::VectorXd> x(x_in, w_.rows());
    Eigen::Map<Eigen::VectorXd> y(y_out, w_.rows());
    y = solver_.solve(x);
  }

 private:
  const Eigen::SparseMatrix<double>& w_;
  const Eigen::VectorXd& mass_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver_;
};

}  // namespace

CotanLaplacian cotan_laplacian(const TriangleMesh& mesh) {
  const int n = mesh.num_vertices();
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(12 * mesh.faces.size());
  CotanLaplacian out;
  out.mass = Eigen::VectorXd::Zero(n);
  constexpr double kMaxCot = 1e3;  // angles below ~0.06 degrees count as that angle
  for (const Face& f : mesh.faces) {
    const Vec3& a = mesh.positions[f[0]];
    const Vec3& b = mesh.positions[f[1]];
    const Vec3& c = mesh.positions[f[2]];
    const double area2 = (b - a).cross(c - a).norm();
    for (int v : f) out.mass[v] += area2 / 6.0;
    if (area2 <= 0.0) continue;
    for (int i = 0; i < 3; ++i) {
      // The angle at corner i is opposite the edge (i+1, i+2).
      const Vec3& p = mesh.positions[f[i]];
      const int j = f[(i + 1) % 3], k = f[(i + 2) % 3];
      const Vec3 u = mesh.positions[j] - p, v = mesh.positions[k] - p;
      const double cot = std::clamp(u.dot(v) / area2, -kMaxCot, kMaxCot);
      entries.emplace_back(j, k, -0.5 * cot);
      entries.emplace_back(k, j, -0.5 * cot);
      entries.emplace_back(j, j, 0.5 * cot);
      entries.emplace_back(k, k, 0.5 * cot);
    }
  }
  // An isolated proxy vertex would have no mass: give it a tiny one (M stays definite).
  const double mean = out.mass.sum() / std::max(1, n);
  for (int v = 0; v < n; ++v) out.mass[v] = std::max(out.mass[v], 1e-8 * mean);
  out.stiffness.resize(n, n);
  out.stiffness.setFromTriplets(entries.begin(), entries.end());
  return out;
}

Spectrum laplace_spectrum(const CotanLaplacian& laplacian, int k) {
  const int n = static_cast<int>(laplacian.mass.size());
  if (k < 1 || k >= n) throw InternalError("laplace_spectrum: k out of range");
  Eigen::SparseMatrix<double> mass_matrix(n, n);
  {
    std::vector<Eigen::Triplet<double>> d;
    for (int i = 0; i < n; ++i) d.emplace_back(i, i, laplacian.mass[i]);
    mass_matrix.setFromTriplets(d.begin(), d.end());
  }
  // Shift below the spectrum, relative to its scale (the mean diagonal ratio ~ lambda_max).
  double scale = 0.0;
  for (int i = 0; i < n; ++i) scale += laplacian.stiffness.coeff(i, i) / laplacian.mass[i];
  const double sigma = -1e-6 * scale / n;
  ShiftInvertLdlt op(laplacian.stiffness, laplacian.mass);
  Spectra::SparseSymMatProd<double> bop(mass_matrix);
  const int ncv = std::min(n, std::max(2 * k + 1, k + 20));
  Spectra::SymGEigsShiftSolver<ShiftInvertLdlt, Spectra::SparseSymMatProd<double>,
                               Spectra::GEigsMode::ShiftInvert>
      solver(op, bop, k, ncv, sigma);
  solver.init();
  solver.compute(Spectra::SortRule::LargestMagn, 1000, 1e-8);
  if (solver.info() != Spectra::CompInfo::Successful)
    throw InternalError("the Laplace-Beltrami eigenproblem did not converge");
  const Eigen::VectorXd values = solver.eigenvalues();
  const Eigen::MatrixXd vectors = solver.eigenvectors();
  std::vector<int> order(values.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return values[a] < values[b]; });
  Spectrum out;
  out.values.resize(k);
  out.vectors.resize(n, k);
  for (int i = 0; i < k; ++i) {
    out.values[i] = std::max(0.0, values[order[i]]);
    out.vectors.col(i) = vectors.col(order[i]);
  }
  return out;
}

}  // namespace metamorph
