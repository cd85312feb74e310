#include "correspondence/functional_map.h"

#include <Eigen/Cholesky>

namespace metamorph {
namespace {

/// Adds the normal equations of || X C - C Y ||^2 (C is ks x kt, vec column-major) times w.
/// With K = (I_t (x) X) - (Y^T (x) I_s): K^T K = I (x) X^T X + Y Y^T (x) I - Y (x) X - Y^T (x) X^T.
void add_commutator(const Eigen::MatrixXd& x, const Eigen::MatrixXd& y, double w,
                    Eigen::MatrixXd& normal) {
  const Eigen::Index ks = x.rows(), kt = y.rows();
  const Eigen::MatrixXd xtx = x.transpose() * x, yyt = y * y.transpose();
  for (Eigen::Index b = 0; b < kt; ++b)
    for (Eigen::Index a = 0; a < kt; ++a) {
      auto block = normal.block(a * ks, b * ks, ks, ks);
      if (a == b) block += w * xtx;
      block.diagonal().array() += w * yyt(a, b);
      block -= w * (y(a, b) * x + y(b, a) * x.transpose());
    }
}

}  // namespace

Eigen::MatrixXd estimate_functional_map(const FunctionalMapTerms& terms,
                                        const FunctionalMapOptions& options) {
  const Eigen::Index ks = terms.source_values.size(), kt = terms.target_values.size();
  const Eigen::Index unknowns = ks * kt;
  Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(unknowns, unknowns);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(unknowns);
  // Descriptor preservation: C A_t = A_s, i.e. (A_t^T (x) I_s) vec(C) = vec(A_s).
  const Eigen::MatrixXd& at = terms.target_descriptors;
  const Eigen::MatrixXd& as = terms.source_descriptors;
  const Eigen::MatrixXd gram = at * at.transpose();  // kt x kt
  for (Eigen::Index b = 0; b < kt; ++b)
    for (Eigen::Index a = 0; a < kt; ++a)
      normal.block(a * ks, b * ks, ks, ks).diagonal().array() += gram(a, b);
  const Eigen::MatrixXd rhs_matrix = as * at.transpose();  // ks x kt
  rhs = Eigen::Map<const Eigen::VectorXd>(rhs_matrix.data(), unknowns);
  const double scale = std::max(1e-300, gram.trace());
  // Laplacian commutativity: diagonal, (lambda_s_i - lambda_t_j)^2 normalized to unit sum.
  Eigen::MatrixXd diff(ks, kt);
  for (Eigen::Index j = 0; j < kt; ++j)
    for (Eigen::Index i = 0; i < ks; ++i)
      diff(i, j) = std::pow(terms.source_values[i] - terms.target_values[j], 2);
  diff /= std::max(1e-300, diff.norm());
  for (Eigen::Index j = 0; j < kt; ++j)
    for (Eigen::Index i = 0; i < ks; ++i)
      normal(j * ks + i, j * ks + i) += scale * options.commutativity_weight * diff(i, j);
  // Orientation: C O_t = sign * O_s C, each pair normalized to unit Frobenius norm.
  const std::size_t operators = terms.source_operators.size();
  for (std::size_t f = 0; f < operators; ++f) {
    const Eigen::MatrixXd os =
        terms.source_operators[f] / std::max(1e-300, terms.source_operators[f].norm());
    const Eigen::MatrixXd ot =
        terms.target_operators[f] / std::max(1e-300, terms.target_operators[f].norm());
    add_commutator(options.orientation_sign * os, ot,
                   scale * options.orientation_weight / static_cast<double>(operators), normal);
  }
  const Eigen::VectorXd c = normal.ldlt().solve(rhs);
  return Eigen::Map<const Eigen::MatrixXd>(c.data(), ks, kt);
}

}  // namespace metamorph
