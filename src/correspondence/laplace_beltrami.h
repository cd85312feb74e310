#pragma once
// The discrete Laplace-Beltrami operator (Pinkall & Polthier 1993; Meyer et al. 2003): the
// cotangent stiffness matrix W and the lumped (barycentric) mass matrix M, and its lowest
// generalized eigenpairs W phi = lambda M phi, the basis every spectral step works in.

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "mesh/triangle_mesh.h"

namespace metamorph {

struct CotanLaplacian {
  Eigen::SparseMatrix<double> stiffness;  ///< symmetric positive semidefinite, rows sum to 0
  Eigen::VectorXd mass;                   ///< lumped: a third of the adjacent triangle areas
};

/// W_ij = -(cot a_ij + cot b_ij) / 2 for an edge ij (a, b: the opposite angles), W_ii = -sum.
/// Cotangents of near-degenerate triangles are clamped (a proxy can hold slivers).
/// \pre mesh has no unreferenced vertex
CotanLaplacian cotan_laplacian(const TriangleMesh& mesh);

struct Spectrum {
  Eigen::VectorXd values;   ///< k eigenvalues, increasing (values[0] ~ 0 on a closed mesh)
  Eigen::MatrixXd vectors;  ///< n x k, M-orthonormal: vectors^T M vectors = I
};

/// The k smallest generalized eigenpairs (Spectra's SymGEigsShiftSolver, shift-invert with a
/// sparse LDL^T of W - sigma M, sigma slightly below 0 so the factorization is definite).
/// \pre 1 <= k < mesh vertices
/// \throw InternalError when the eigensolver does not converge
Spectrum laplace_spectrum(const CotanLaplacian& laplacian, int k);

}  // namespace metamorph
