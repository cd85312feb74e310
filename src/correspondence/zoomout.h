#pragma once
// ZoomOut (Melzi, Ren, Rodola, Sharma, Wonka & Ovsjanikov, "ZoomOut: Spectral Upsampling for
// Efficient Shape Correspondence", SIGGRAPH Asia 2019): alternate between a point-to-point map
// and a functional map while the basis grows by a few eigenfunctions per step. Each step is
// two projections (nearest neighbours in the spectral embedding, least squares), so a coarse,
// noisy map from a small basis becomes a smooth dense one in the large basis.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace metamorph {

struct ZoomOutOptions {
  int final_size = 60;  ///< eigenfunctions at the end (the map's resolution)
  int step = 4;         ///< eigenfunctions added per iteration
  /// The iterations run on this many evenly drawn vertices of each mesh (Melzi et al.'s
  /// sampled variant: the map is smooth, a thousand points pin a 60-function basis); the
  /// final map is computed for every source vertex.
  int source_samples = 600;
  int target_samples = 1200;
};

/// A staged ZoomOut of the stage's candidate maps (candidate_maps.h; docs/correspondence.md,
/// "Staged ZoomOut"): every candidate is refined to `size` eigenfunctions first and judged there
/// by its geodesic distortion; only those within `bands` of the distortion's noise bands
/// (distortion_noise) of the lowest go on to the final size, the others keep the map of `size`.
/// The continued ones are the same bits as refined in one go (the steps are the same). Two bands
/// by default: the runner-up margin (runner_margin) counts up to two, the ranking's "alike" one.
struct ZoomOutStaging {
  int size = 0;  ///< eigenfunctions of the first stage (0: off, every candidate to the end)
  double bands = 2.0;
};

/// `count` of the rows 0 .. n-1 (all when fewer), drawn by a fixed-seed shuffle: evenly spread
/// and the same on every run.
std::vector<int> sample_rows(Eigen::Index n, int count);

/// Per source vertex, the target vertex whose spectral embedding Phi_t(y) C^T is nearest to
/// Phi_s(x) (C: k_s x k_t, pull-back; only the first C.rows() / C.cols() columns are used).
/// `source_extra` / `target_extra` (one row per vertex, equally many columns, or none): more
/// coordinates of the embedding that every map must keep (the distance to the symmetry plane).
std::vector<int> pointwise_map(const Eigen::MatrixXd& source_basis,
                               const Eigen::MatrixXd& target_basis, const Eigen::MatrixXd& c,
                               const Eigen::MatrixXd& source_extra = {},
                               const Eigen::MatrixXd& target_extra = {});

/// The same for the source rows `source_rows` only, with images among `target_rows` only
/// (returned as target vertices).
std::vector<int> pointwise_map(const Eigen::MatrixXd& source_basis,
                               const std::vector<int>& source_rows,
                               const Eigen::MatrixXd& target_basis,
                               const std::vector<int>& target_rows, const Eigen::MatrixXd& c,
                               const Eigen::MatrixXd& source_extra = {},
                               const Eigen::MatrixXd& target_extra = {});

/// The functional map of a point-to-point map, C = Phi_s^+ Pi Phi_t, in the first `k` basis
/// functions (M_s-orthonormal basis: Phi_s^+ = Phi_s^T M_s).
Eigen::MatrixXd functional_map_of(const std::vector<int>& map, const Eigen::MatrixXd& source_basis,
                                  const Eigen::VectorXd& source_mass,
                                  const Eigen::MatrixXd& target_basis, int k);

/// What every ZoomOut of one source basis with the same options shares: the samples of both
/// meshes and, per basis size of the iterations, the source samples' basis rows and the
/// factorization of their Gram matrix Phi_s(S)^T Phi_s(S), the left side of each step's least
/// squares. The stage runs ZoomOut from 24 screened starts on one sample set and from its ~5
/// candidates on another (docs/correspondence.md, "Cost"); made once per set, the same bits as
/// made per step.
struct ZoomOutPlan {
  ZoomOutOptions options;
  int initial_size = 0;  ///< the functional maps it starts from are this square size
  std::vector<int> source_rows, target_rows;
  std::vector<Eigen::MatrixXd> phi_s;              ///< per step: Phi_s(S), the first k columns
  std::vector<Eigen::LDLT<Eigen::MatrixXd>> gram;  ///< per step: of Phi_s(S)^T Phi_s(S)
};

/// \pre 1 <= initial_size <= options.final_size <= source_basis.cols()
ZoomOutPlan zoomout_plan(const Eigen::MatrixXd& source_basis, Eigen::Index target_vertices,
                         int initial_size, const ZoomOutOptions& options = {});

/// Refines the functional map `initial` (k x k) up to options.final_size and returns the final
/// functional map (point-to-point: pointwise_map of it).
/// \pre both bases have at least options.final_size columns
Eigen::MatrixXd zoomout(const Eigen::MatrixXd& initial, const Eigen::MatrixXd& source_basis,
                        const Eigen::VectorXd& source_mass, const Eigen::MatrixXd& target_basis,
                        const ZoomOutOptions& options = {},
                        const Eigen::MatrixXd& source_extra = {},
                        const Eigen::MatrixXd& target_extra = {});

/// The number of the plan's steps after which its maps have at least `size` eigenfunctions (all
/// of them when no step reaches it).
std::size_t steps_to_size(const ZoomOutPlan& plan, int size);

/// The plan's steps [first, last) from `c` (of the size before step `first`: plan.initial_size
/// for 0): zoomout() is all steps from 0; a run stopped after step s and continued from s gives
/// the same bits.
/// \pre first <= last <= plan.phi_s.size()
Eigen::MatrixXd zoomout_steps(const Eigen::MatrixXd& c, const Eigen::MatrixXd& source_basis,
                              const Eigen::MatrixXd& target_basis, const ZoomOutPlan& plan,
                              std::size_t first, std::size_t last,
                              const Eigen::MatrixXd& source_extra = {},
                              const Eigen::MatrixXd& target_extra = {});

/// The same with a plan made for this source basis (and its options); the same result.
/// \pre initial is plan.initial_size square
Eigen::MatrixXd zoomout(const Eigen::MatrixXd& initial, const Eigen::MatrixXd& source_basis,
                        const Eigen::MatrixXd& target_basis, const ZoomOutPlan& plan,
                        const Eigen::MatrixXd& source_extra = {},
                        const Eigen::MatrixXd& target_extra = {});

}  // namespace metamorph
