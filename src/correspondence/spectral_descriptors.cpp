#include "correspondence/spectral_descriptors.h"

#include <cmath>

namespace metamorph {

Eigen::MatrixXd wave_kernel_signature(const Spectrum& spectrum, const Eigen::VectorXd& mass,
                                      const WaveKernelOptions& options) {
  const Eigen::Index n = spectrum.vectors.rows(), k = spectrum.values.size();
  Eigen::VectorXd log_lambda(k);
  Eigen::Index first = 0;
  while (first < k && spectrum.values[first] <= 1e-9 * spectrum.values[k - 1]) ++first;
  for (Eigen::Index i = first; i < k; ++i) log_lambda[i] = std::log(spectrum.values[i]);
  const double lo = log_lambda[first], hi = log_lambda[k - 1];
  const int count = options.energies;
  const double delta = (hi - lo) / (count + 20);  // leave 2 sigma-ish margins at both ends
  const double sigma = options.variance * delta;
  const Eigen::MatrixXd squared = spectrum.vectors.array().square().matrix();
  Eigen::MatrixXd out(n, count);
  for (int e = 0; e < count; ++e) {
    const double energy = lo + 2 * sigma + e * (hi - lo - 4 * sigma) / std::max(1, count - 1);
    Eigen::VectorXd weights = Eigen::VectorXd::Zero(k);
    for (Eigen::Index i = first; i < k; ++i)
      weights[i] = std::exp(-std::pow(energy - log_lambda[i], 2) / (2 * sigma * sigma));
    Eigen::VectorXd column = squared * weights / std::max(1e-300, weights.sum());
    const double norm = std::sqrt(column.cwiseProduct(column).dot(mass));
    out.col(e) = column / std::max(1e-300, norm);
  }
  return out;
}

Eigen::VectorXd heat_kernel_signature(const Spectrum& spectrum, double t) {
  const Eigen::VectorXd weights = (-t * spectrum.values.array()).exp().matrix();
  return spectrum.vectors.array().square().matrix() * weights;
}

}  // namespace metamorph
