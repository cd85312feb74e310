#include "pipeline/conformal_sides.h"

#include <array>
#include <unordered_map>

#include "core/parallel.h"
#include "embedding/disk_domain.h"
#include "embedding/side_parameterization.h"

namespace metamorph {
namespace {

/// How much of a side's parameter is the conformal one; the rest is arc length, so every
/// parameter step keeps at least this share of its arc-length step (a crowded conformal side
/// never collapses its points onto one another).
constexpr double kConformalShare = 0.9;

/// Patch p's orientation of layout edge e: +1 when its side runs from edge[0] to edge[1],
/// -1 when the other way, 0 when the patch does not hold the edge.
int side_direction(const PatchPair& patch, const std::array<int, 2>& edge) {
  for (int c = 0; c < 3; ++c) {
    const int fa = patch.features[c], fb = patch.features[(c + 1) % 3];
    if (fa == edge[0] && fb == edge[1]) return 1;
    if (fa == edge[1] && fb == edge[0]) return -1;
  }
  return 0;
}

/// One path's parameters from its holders' conformal side parameters: their average (in the
/// path's direction), blended with the arc length `params` by kConformalShare, snapped and kept
/// strictly increasing. `params` is left as it is when a holder has no solve or the result
/// does not fit the grid.
/// A patch that is not embedded again (`kept`) already has its sides' parameters: a side it
/// holds takes them from its layout, exactly, so the two patches still agree.
void conformal_path_params(const SurfacePair& pair, const std::vector<int>& path, bool source,
                           const std::array<int, 2>& edge, const std::vector<char>& kept,
                           const std::vector<std::array<std::vector<double>, 2>>& conformal,
                           std::vector<double>& params) {
  const std::size_t n = path.size();
  std::vector<double> sum(n, 0.0);
  int holders = 0;
  for (std::size_t p = 0; p < pair.patches.size(); ++p) {
    const PatchPair& patch = pair.patches[p];
    const int direction = side_direction(patch, edge);
    if (direction == 0) continue;
    const BoundaryLayout& bl = source ? patch.source_layout : patch.target_layout;
    const std::vector<double>& u = kept[p] ? bl.param_of : conformal[p][source ? 0 : 1];
    if (u.empty()) return;
    const std::vector<int>& global = source ? patch.source_vertex : patch.target_vertex;
    std::unordered_map<int, int> local;  // the patch's boundary vertices by global id
    for (int l : bl.loop) local.emplace(global[l], l);
    std::vector<double> along(n, 0.0);
    for (std::size_t i = 1; i + 1 < n; ++i) {
      const auto it = local.find(path[i]);
      if (it == local.end() || u[it->second] < 0.0) return;
      along[i] = direction > 0 ? u[it->second] : 1.0 - u[it->second];
    }
    if (kept[p]) {  // already on the grid and strictly increasing (1 - s is exact on it)
      along.back() = 1.0;
      params = std::move(along);
      return;
    }
    for (std::size_t i = 1; i + 1 < n; ++i) sum[i] += along[i];
    ++holders;
  }
  if (holders == 0) return;
  std::vector<double> result(n, 0.0);
  result.back() = 1.0;
  double previous = 0.0;
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double blend = kConformalShare * sum[i] / holders + (1.0 - kConformalShare) * params[i];
    double s = snap_side_param(blend);
    if (s <= previous) s = previous + kSideParamStep;
    if (s >= 1.0) return;
    result[i] = previous = s;
  }
  params = std::move(result);
}

}  // namespace

void make_sides_conformal(const SurfacePair& pair, const std::vector<int>& todo, int threads,
                          std::vector<std::vector<double>>& source_params,
                          std::vector<std::vector<double>>& target_params) {
  std::vector<std::array<std::vector<double>, 2>> conformal(pair.patches.size());
  std::vector<char> kept(pair.patches.size(), 1);
  for (int p : todo) kept[p] = 0;
  std::vector<double> sizes;  // job 2k: the source of patch todo[k], 2k + 1: its target
  for (int p : todo) {
    sizes.push_back(pair.patches[p].source_mesh.num_vertices());
    sizes.push_back(pair.patches[p].target_mesh.num_vertices());
  }
  parallel_for_largest_first(sizes, threads, [&](std::size_t job) {
    const PatchPair& patch = pair.patches[todo[job / 2]];
    conformal[todo[job / 2]][job % 2] =
        job % 2 == 0 ? conformal_side_params(patch.source_mesh, patch.source_layout, pair.domain)
                     : conformal_side_params(patch.target_mesh, patch.target_layout, pair.domain);
  });
  for (std::size_t e = 0; e < pair.layout.edges.size(); ++e) {
    conformal_path_params(pair, pair.layout.source_paths[e], true, pair.layout.edges[e], kept,
                          conformal, source_params[e]);
    conformal_path_params(pair, pair.layout.target_paths[e], false, pair.layout.edges[e], kept,
                          conformal, target_params[e]);
  }
}

}  // namespace metamorph
