#include "correspondence/zoomout.h"

#include <algorithm>

namespace metamorph {

std::vector<int> pointwise_map(const Eigen::MatrixXd& source_basis,
                               const Eigen::MatrixXd& target_basis, const Eigen::MatrixXd& c) {
  const Eigen::Index ks = c.rows(), kt = c.cols();
  const Eigen::MatrixXd source = source_basis.leftCols(ks);               // ns x ks
  const Eigen::MatrixXd target = target_basis.leftCols(kt) * c.transpose();  // nt x ks
  const Eigen::VectorXd target_norms = target.rowwise().squaredNorm();
  std::vector<int> out(source.rows(), 0);
  // ||s - t||^2 = |s|^2 + |t|^2 - 2 s.t, in blocks of source rows (one matrix product each).
  constexpr Eigen::Index kBlock = 256;
  for (Eigen::Index start = 0; start < source.rows(); start += kBlock) {
    const Eigen::Index rows = std::min(kBlock, source.rows() - start);
    const Eigen::MatrixXd dots = target * source.middleRows(start, rows).transpose();  // nt x rows
    for (Eigen::Index r = 0; r < rows; ++r) {
      Eigen::Index best = 0;
      (target_norms - 2.0 * dots.col(r)).minCoeff(&best);
      out[start + r] = static_cast<int>(best);
    }
  }
  return out;
}

Eigen::MatrixXd functional_map_of(const std::vector<int>& map, const Eigen::MatrixXd& source_basis,
                                  const Eigen::VectorXd& source_mass,
                                  const Eigen::MatrixXd& target_basis, int k) {
  Eigen::MatrixXd pulled(map.size(), k);  // Pi Phi_t: the target basis read at the images
  for (std::size_t v = 0; v < map.size(); ++v) pulled.row(v) = target_basis.row(map[v]).head(k);
  return source_basis.leftCols(k).transpose() * source_mass.asDiagonal() * pulled;
}

std::vector<int> zoomout(const Eigen::MatrixXd& initial, const Eigen::MatrixXd& source_basis,
                         const Eigen::VectorXd& source_mass, const Eigen::MatrixXd& target_basis,
                         const ZoomOutOptions& options) {
  Eigen::MatrixXd c = initial;
  std::vector<int> map = pointwise_map(source_basis, target_basis, c);
  for (int k = static_cast<int>(c.rows()) + options.step; ; k += options.step) {
    k = std::min(k, options.final_size);
    c = functional_map_of(map, source_basis, source_mass, target_basis, k);
    map = pointwise_map(source_basis, target_basis, c);
    if (k >= options.final_size) break;
  }
  return map;
}

}  // namespace metamorph
