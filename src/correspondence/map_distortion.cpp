#include "correspondence/map_distortion.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace metamorph {

std::vector<double> geodesic_distances_to(const EdgeGraph& graph, int from,
                                          const std::vector<int>& to) {
  const int n = static_cast<int>(graph.offsets.size()) - 1;
  std::vector<double> d(n, std::numeric_limits<double>::infinity());
  std::vector<char> wanted(n, 0);
  int remaining = 0;
  for (int v : to)
    if (!wanted[v]) wanted[v] = 1, ++remaining;
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  d[from] = 0.0;
  queue.push({0.0, from});
  while (!queue.empty() && remaining > 0) {
    const auto [dv, v] = queue.top();
    queue.pop();
    if (dv > d[v]) continue;
    if (wanted[v]) wanted[v] = 0, --remaining;  // settled: d[v] is final
    for (int e = graph.offsets[v]; e < graph.offsets[v + 1]; ++e) {
      const int u = graph.neighbours[e];
      const double du = dv + graph.lengths[e];
      if (du < d[u]) d[u] = du, queue.push({du, u});
    }
  }
  std::vector<double> out;
  out.reserve(to.size());
  for (int v : to) out.push_back(d[v]);
  return out;
}

double tips_kept(const SpectralShape& src, const SpectralShape& tgt, const std::vector<int>& map,
                 double radius) {
  const std::vector<int>& tips = src.extremities.tips;
  if (tips.empty() || tgt.extremities.tips.empty()) return 1.0;
  int kept = 0;
  for (int tip : tips) {
    const std::vector<double> d = geodesic_distances_to(tgt.graph, map[tip], tgt.extremities.tips);
    kept += *std::min_element(d.begin(), d.end()) < radius * tgt.extremities.diameter;
  }
  return double(kept) / double(tips.size());
}

double geodesic_distortion(const SpectralShape& src, const SpectralShape& tgt,
                           const std::vector<int>& map, double stop_above) {
  const std::vector<int>& samples = src.extremities.samples;
  const double pairs = 0.5 * double(samples.size()) * (double(samples.size()) - 1.0);
  double sum = 0.0;
  int count = 0;
  // Sample i's image needs the distances to the images of the samples after it only (the
  // graph is undirected), so the last searches stop early.
  for (std::size_t i = 0; i + 1 < samples.size(); ++i) {
    std::vector<int> images;
    for (std::size_t j = i + 1; j < samples.size(); ++j) images.push_back(map[samples[j]]);
    const std::vector<double> d = geodesic_distances_to(tgt.graph, map[samples[i]], images);
    for (std::size_t j = i + 1; j < samples.size(); ++j, ++count)
      sum += std::abs(src.extremities.from_sample[i][samples[j]] -
                      d[j - i - 1] / tgt.extremities.diameter);
    if (sum > stop_above * pairs) return sum / pairs;
  }
  return count ? sum / count : 0.0;
}

}  // namespace metamorph
