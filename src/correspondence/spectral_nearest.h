#pragma once
// Nearest neighbours in a spectral embedding (ZoomOut's and the final map's point-to-point
// step, zoomout.h): for every source row the target row at the least Euclidean distance, in
// 20-60 dimensions, where kd-trees do not help. |s - t|^2 = |t|^2 - 2 s.t + |s|^2, so the search
// is a product of the two embeddings followed by an argmin; it is half of the correspondence
// stage's cost. One register-blocked kernel (4 source rows x 16 target rows at a time, the
// argmin taken as the dots are made, so no product matrix is stored) is compiled twice, for
// x86-64-v3 (AVX2, without fused multiply-adds: the same bits as the baseline) and for the
// baseline, and the loader picks the one the processor runs (GCC/Clang target_clones): 2x faster
// than Eigen's SSE2 product on this machine, the same argmins.

#include <Eigen/Core>
#include <vector>

namespace metamorph {

/// Per row of `source`, the index of the nearest row of `target` (ties: the lower index).
/// \pre source.cols() == target.cols(), target not empty
std::vector<int> nearest_rows(const Eigen::MatrixXf& source, const Eigen::MatrixXf& target);

}  // namespace metamorph
