#include "correspondence/zoomout.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <random>

#include "correspondence/spectral_nearest.h"

namespace metamorph {

namespace {

/// Rows of `basis` (first k columns) at `rows`, as floats: the nearest-neighbour search is a
/// matrix product, and single precision halves its cost without changing any argmin that
/// matters (embedding distances differ far above float resolution).
Eigen::MatrixXf rows_of(const Eigen::MatrixXd& basis, const std::vector<int>& rows,
                        Eigen::Index k) {
  Eigen::MatrixXf out(rows.size(), k);
  for (std::size_t i = 0; i < rows.size(); ++i)
    out.row(i) = basis.row(rows[i]).head(k).cast<float>();
  return out;
}

std::vector<int> all_rows(Eigen::Index n) {
  std::vector<int> out(n);
  for (Eigen::Index i = 0; i < n; ++i) out[i] = static_cast<int>(i);
  return out;
}

}  // namespace

std::vector<int> sample_rows(Eigen::Index n, int count) {
  std::vector<int> out = all_rows(n);
  if (count >= n) return out;
  std::mt19937 random(12345);
  std::shuffle(out.begin(), out.end(), random);
  out.resize(count);
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<int> pointwise_map(const Eigen::MatrixXd& source_basis,
                               const std::vector<int>& source_rows,
                               const Eigen::MatrixXd& target_basis,
                               const std::vector<int>& target_rows, const Eigen::MatrixXd& c,
                               const Eigen::MatrixXd& source_extra,
                               const Eigen::MatrixXd& target_extra) {
  const Eigen::Index ks = c.rows(), kt = c.cols(), ke = source_extra.cols();
  Eigen::MatrixXf source(source_rows.size(), ks + ke), target(target_rows.size(), ks + ke);
  source.leftCols(ks) = rows_of(source_basis, source_rows, ks);
  target.leftCols(ks) = rows_of(target_basis, target_rows, kt) * c.transpose().cast<float>();
  if (ke > 0) {
    source.rightCols(ke) = rows_of(source_extra, source_rows, ke);
    target.rightCols(ke) = rows_of(target_extra, target_rows, ke);
  }
  std::vector<int> out = nearest_rows(source, target);
  for (int& j : out) j = target_rows[j];
  return out;
}

std::vector<int> pointwise_map(const Eigen::MatrixXd& source_basis,
                               const Eigen::MatrixXd& target_basis, const Eigen::MatrixXd& c,
                               const Eigen::MatrixXd& source_extra,
                               const Eigen::MatrixXd& target_extra) {
  return pointwise_map(source_basis, all_rows(source_basis.rows()), target_basis,
                       all_rows(target_basis.rows()), c, source_extra, target_extra);
}

Eigen::MatrixXd functional_map_of(const std::vector<int>& map, const Eigen::MatrixXd& source_basis,
                                  const Eigen::VectorXd& source_mass,
                                  const Eigen::MatrixXd& target_basis, int k) {
  Eigen::MatrixXd pulled(map.size(), k);  // Pi Phi_t: the target basis read at the images
  for (std::size_t v = 0; v < map.size(); ++v) pulled.row(v) = target_basis.row(map[v]).head(k);
  return source_basis.leftCols(k).transpose() * source_mass.asDiagonal() * pulled;
}

namespace {

/// The basis sizes of ZoomOut's steps from `initial_size`: one more step of options.step each,
/// the last one options.final_size.
std::vector<int> step_sizes(int initial_size, const ZoomOutOptions& options) {
  std::vector<int> out;
  for (int k = initial_size + options.step;; k += options.step) {
    k = std::min(k, options.final_size);
    out.push_back(k);
    if (k >= options.final_size) break;
  }
  return out;
}

}  // namespace

ZoomOutPlan zoomout_plan(const Eigen::MatrixXd& source_basis, Eigen::Index target_vertices,
                         int initial_size, const ZoomOutOptions& options) {
  ZoomOutPlan plan;
  plan.options = options;
  plan.initial_size = initial_size;
  plan.source_rows = sample_rows(source_basis.rows(), options.source_samples);
  plan.target_rows = sample_rows(target_vertices, options.target_samples);
  for (int k : step_sizes(initial_size, options)) {
    Eigen::MatrixXd phi_s(plan.source_rows.size(), k);
    for (std::size_t i = 0; i < plan.source_rows.size(); ++i)
      phi_s.row(i) = source_basis.row(plan.source_rows[i]).head(k);
    plan.gram.emplace_back(phi_s.transpose() * phi_s);
    plan.phi_s.push_back(std::move(phi_s));
  }
  return plan;
}

std::size_t steps_to_size(const ZoomOutPlan& plan, int size) {
  for (std::size_t step = 0; step < plan.phi_s.size(); ++step)
    if (plan.phi_s[step].cols() >= size) return step + 1;
  return plan.phi_s.size();
}

Eigen::MatrixXd zoomout_steps(const Eigen::MatrixXd& initial, const Eigen::MatrixXd& source_basis,
                              const Eigen::MatrixXd& target_basis, const ZoomOutPlan& plan,
                              std::size_t first, std::size_t last,
                              const Eigen::MatrixXd& source_extra,
                              const Eigen::MatrixXd& target_extra) {
  Eigen::MatrixXd c = initial;
  for (std::size_t step = first; step < last; ++step) {
    const Eigen::MatrixXd& phi_s = plan.phi_s[step];
    const Eigen::Index k = phi_s.cols();
    const std::vector<int> map = pointwise_map(source_basis, plan.source_rows, target_basis,
                                               plan.target_rows, c, source_extra, target_extra);
    // On samples the basis is not orthonormal: C by least squares, Phi_s(S) C = Phi_t(T(S)).
    Eigen::MatrixXd phi_t(plan.source_rows.size(), k);
    for (std::size_t i = 0; i < plan.source_rows.size(); ++i)
      phi_t.row(i) = target_basis.row(map[i]).head(k);
    c = plan.gram[step].solve(phi_s.transpose() * phi_t);
  }
  return c;
}

Eigen::MatrixXd zoomout(const Eigen::MatrixXd& initial, const Eigen::MatrixXd& source_basis,
                        const Eigen::MatrixXd& target_basis, const ZoomOutPlan& plan,
                        const Eigen::MatrixXd& source_extra, const Eigen::MatrixXd& target_extra) {
  return zoomout_steps(initial, source_basis, target_basis, plan, 0, plan.phi_s.size(),
                       source_extra, target_extra);
}

Eigen::MatrixXd zoomout(const Eigen::MatrixXd& initial, const Eigen::MatrixXd& source_basis,
                        const Eigen::VectorXd& /*source_mass*/, const Eigen::MatrixXd& target_basis,
                        const ZoomOutOptions& options, const Eigen::MatrixXd& source_extra,
                        const Eigen::MatrixXd& target_extra) {
  const ZoomOutPlan plan =
      zoomout_plan(source_basis, target_basis.rows(), static_cast<int>(initial.rows()), options);
  return zoomout(initial, source_basis, target_basis, plan, source_extra, target_extra);
}

}  // namespace metamorph
