#include "correspondence/geodesic_extremities.h"

#include <algorithm>
#include <numeric>
#include <queue>

namespace metamorph {

EdgeGraph edge_graph(const TriangleMesh& mesh) {
  const int n = mesh.num_vertices();
  std::vector<std::vector<int>> adjacent(n);
  for (const Face& f : mesh.faces)
    for (int i = 0; i < 3; ++i) {
      adjacent[f[i]].push_back(f[(i + 1) % 3]);
      adjacent[f[(i + 1) % 3]].push_back(f[i]);
    }
  EdgeGraph g;
  g.offsets.push_back(0);
  for (int v = 0; v < n; ++v) {
    std::sort(adjacent[v].begin(), adjacent[v].end());
    adjacent[v].erase(std::unique(adjacent[v].begin(), adjacent[v].end()), adjacent[v].end());
    for (int u : adjacent[v]) {
      g.neighbours.push_back(u);
      g.lengths.push_back((mesh.positions[u] - mesh.positions[v]).norm());
    }
    g.offsets.push_back(static_cast<int>(g.neighbours.size()));
  }
  return g;
}

std::vector<double> geodesic_distances(const EdgeGraph& graph, int from, double radius) {
  const int n = static_cast<int>(graph.offsets.size()) - 1;
  std::vector<double> d(n, std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  d[from] = 0.0;
  queue.push({0.0, from});
  while (!queue.empty()) {
    const auto [dv, v] = queue.top();
    queue.pop();
    if (dv > d[v] || dv > radius) continue;
    for (int e = graph.offsets[v]; e < graph.offsets[v + 1]; ++e) {
      const int u = graph.neighbours[e];
      const double du = dv + graph.lengths[e];
      if (du < d[u]) d[u] = du, queue.push({du, u});
    }
  }
  for (double& x : d)
    if (x > radius) x = std::numeric_limits<double>::infinity();
  return d;
}

Extremities geodesic_extremities(const TriangleMesh& mesh, const EdgeGraph& graph,
                                 const ExtremityOptions& options) {
  const int n = mesh.num_vertices();
  Extremities out;
  // Farthest-point samples (from vertex 0's farthest point) spread the AGD's support evenly.
  std::vector<double> nearest_sample(n, std::numeric_limits<double>::infinity());
  std::vector<double> sum(n, 0.0);
  int next = 0;
  {
    const std::vector<double> d0 = geodesic_distances(graph, 0);
    next = static_cast<int>(std::max_element(d0.begin(), d0.end()) - d0.begin());
  }
  for (int s = 0; s < options.samples; ++s) {
    out.samples.push_back(next);
    out.from_sample.push_back(geodesic_distances(graph, next));
    const std::vector<double>& d = out.from_sample.back();
    for (int v = 0; v < n; ++v) {
      sum[v] += d[v];
      nearest_sample[v] = std::min(nearest_sample[v], d[v]);
      out.diameter = std::max(out.diameter, d[v]);
    }
    next = static_cast<int>(std::max_element(nearest_sample.begin(), nearest_sample.end()) -
                            nearest_sample.begin());
  }
  for (auto& d : out.from_sample)
    for (double& x : d) x /= out.diameter;
  out.average.resize(n);
  for (int v = 0; v < n; ++v) out.average[v] = sum[v] / options.samples / out.diameter;
  // Candidates: one-ring maxima, largest first; a tip must beat everything within the radius.
  std::vector<int> candidates;
  for (int v = 0; v < n; ++v) {
    bool top = true;
    for (int e = graph.offsets[v]; e < graph.offsets[v + 1] && top; ++e)
      top = out.average[graph.neighbours[e]] <= out.average[v];
    if (top) candidates.push_back(v);
  }
  std::sort(candidates.begin(), candidates.end(),
            [&](int a, int b) { return out.average[a] > out.average[b]; });
  const double radius = options.tip_radius * out.diameter;
  for (int v : candidates) {
    if (static_cast<int>(out.tips.size()) >= options.max_tips) break;
    const std::vector<double> near = geodesic_distances(graph, v, radius);
    bool top = true;
    for (int u = 0; u < n && top; ++u)
      if (near[u] < radius) top = out.average[u] <= out.average[v];
    for (int t : out.tips)
      if (near[t] < radius) top = false;
    if (top) out.tips.push_back(v);
  }
  for (int t : out.tips) {
    std::vector<double> d = geodesic_distances(graph, t);
    for (double& x : d) x /= out.diameter;
    out.from_tip.push_back(std::move(d));
  }
  return out;
}

}  // namespace metamorph
