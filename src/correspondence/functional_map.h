#pragma once
// Functional maps (Ovsjanikov, Ben-Chen, Solomon, Butscher & Guibas, SIGGRAPH 2012): a map
// between two surfaces as the k_s x k_t matrix C that pulls target functions back onto the
// source in the two Laplace-Beltrami bases. Estimated here as the least-squares solution of
//   descriptor preservation   || C A_t - A_s ||^2            (descriptors in each basis)
// + Laplacian commutativity   mu_lap    || C L_t - L_s C ||^2 (an isometry commutes exactly)
// + orientation preservation  mu_orient sum_f || C O_t^f - O_s^f C ||^2 (Ren et al. 2018)
// with vec(C) as the unknown (k_s k_t unknowns: a dense solve of at most a few hundred).

#include <Eigen/Core>
#include <vector>

namespace metamorph {

struct FunctionalMapOptions {
  /// Weights relative to the descriptor term, the values of Ren et al. and of pyFM's
  /// defaults; every term is normalized first (descriptors to unit norm, squared eigenvalue
  /// differences to unit Frobenius norm, operators to unit Frobenius norm).
  double commutativity_weight = 1e-2;
  double orientation_weight = 1e-1;
  /// -1: ask for an orientation-reversing map (the mirrored candidate).
  double orientation_sign = 1.0;
};

struct FunctionalMapTerms {
  Eigen::MatrixXd source_descriptors;            ///< k_s x q: Phi_s^T M_s F_s
  Eigen::MatrixXd target_descriptors;            ///< k_t x q: Phi_t^T M_t F_t
  Eigen::VectorXd source_values, target_values;  ///< the eigenvalues (unit-area meshes)
  std::vector<Eigen::MatrixXd> source_operators, target_operators;  ///< orientation, per f
};

/// \pre terms consistent in sizes
Eigen::MatrixXd estimate_functional_map(const FunctionalMapTerms& terms,
                                        const FunctionalMapOptions& options = {});

}  // namespace metamorph
