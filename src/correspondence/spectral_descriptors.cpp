#include "correspondence/spectral_descriptors.h"

#include <algorithm>
#include <cmath>

namespace metamorph {

namespace {

Eigen::Index first_nonzero(const Spectrum& s) {
  const Eigen::Index k = s.values.size();
  Eigen::Index first = 0;
  while (first < k - 1 && s.values[first] <= 1e-9 * s.values[k - 1]) ++first;
  return first;
}

}  // namespace

std::pair<double, double> common_log_range(const Spectrum& a, const Spectrum& b) {
  const double lo =
      std::max(std::log(a.values[first_nonzero(a)]), std::log(b.values[first_nonzero(b)]));
  const double hi =
      std::min(std::log(a.values[a.values.size() - 1]), std::log(b.values[b.values.size() - 1]));
  return {lo, std::max(hi, lo + 1e-6)};
}

Eigen::MatrixXd wave_kernel_signature(const Spectrum& spectrum, const Eigen::VectorXd& mass,
                                      std::pair<double, double> log_range,
                                      const WaveKernelOptions& options) {
  const Eigen::Index n = spectrum.vectors.rows(), k = spectrum.values.size();
  Eigen::VectorXd log_lambda(k);
  const Eigen::Index first = first_nonzero(spectrum);
  for (Eigen::Index i = first; i < k; ++i) log_lambda[i] = std::log(spectrum.values[i]);
  const auto [lo, hi] = log_range;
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
