#pragma once
// The orientation-aware operator of a descriptor (Ren, Poulenard, Wonka & Ovsjanikov,
// "Continuous and Orientation-preserving Correspondences via Functional Maps", SIGGRAPH Asia
// 2018): O_f(h) = <n, grad f x grad h>, the rate of change of h across the level sets of f,
// signed by the outward normal n. An orientation-preserving map commutes with it
// (C O_f = O_g C); a reflection flips its sign. Projected onto the spectral basis it is a
// k x k matrix, so the functional map energy can demand it.

#include <Eigen/Core>
#include <vector>

#include "mesh/triangle_mesh.h"

namespace metamorph {

/// Phi^T M O_f Phi (k x k) for the per-vertex function f, with the area-weighted average of the
/// per-face values as the vertex value (the lumped mass of M cancels).
/// \pre basis is n x k with n == mesh vertices; f has n entries
Eigen::MatrixXd orientation_operator(const TriangleMesh& mesh, const Eigen::MatrixXd& basis,
                                     const Eigen::VectorXd& f);

/// orientation_operator of each column of `functions`, the same matrices: the faces' hat
/// function gradients and the sparse operator's pattern are made once for all of them (the
/// stage asks for 10 descriptor energies per shape; the pattern and its assembly from triplets
/// were three quarters of the cost, docs/correspondence.md "Cost").
/// \pre as orientation_operator, functions has n rows
std::vector<Eigen::MatrixXd> orientation_operators(const TriangleMesh& mesh,
                                                   const Eigen::MatrixXd& basis,
                                                   const Eigen::MatrixXd& functions);

}  // namespace metamorph
