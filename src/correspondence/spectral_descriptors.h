#pragma once
// Intrinsic point descriptors from the Laplace-Beltrami spectrum, invariant to rigid motion and
// (with the mesh normalized to unit area) to scale:
// - the wave kernel signature (Aubry, Schlickewei & Cremers 2011): the probability of a
//   quantum particle of log-energy e to be measured at x, a band-pass over the spectrum, which
//   separates features at every scale;
// - the heat kernel signature (Sun, Ovsjanikov & Guibas 2009): heat kept at x after time t, a
//   low-pass whose maxima at small t are the tips of protrusions.

#include <Eigen/Core>
#include <utility>

#include "correspondence/laplace_beltrami.h"

namespace metamorph {

struct WaveKernelOptions {
  int energies = 100;     ///< log-energies, evenly spaced over the spectrum's log range
  double variance = 7.0;  ///< the Gaussian's sigma in units of the energy spacing (Aubry et al.)
};

/// The log-eigenvalue range two unit-area shapes share (their first non-zero to their last
/// eigenvalue, intersected): both signatures must use the same energies to be comparable.
std::pair<double, double> common_log_range(const Spectrum& a, const Spectrum& b);

/// n x options.energies over the log-energies [lo, hi], each column scaled to unit M-norm
/// (every energy weighs alike). The eigenvalue 0 (constant eigenfunction) is skipped.
/// \pre spectrum of a unit-area mesh, at least 3 eigenpairs
Eigen::MatrixXd wave_kernel_signature(const Spectrum& spectrum, const Eigen::VectorXd& mass,
                                      std::pair<double, double> log_range,
                                      const WaveKernelOptions& options = {});

/// HKS at one time t: sum_k exp(-lambda_k t) phi_k(x)^2, per vertex.
Eigen::VectorXd heat_kernel_signature(const Spectrum& spectrum, double t);

}  // namespace metamorph
