#include "correspondence/tip_matching.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace metamorph {
namespace {

struct Search {
  const std::vector<std::vector<double>>& map_distance;
  const std::vector<std::vector<double>>& source_between;
  const std::vector<std::vector<double>>& target_between;
  const TipMatchingOptions& options;
  std::vector<std::vector<int>> choices;  // per source tip: candidate target tips
  std::vector<int> current, best;
  std::vector<char> used;
  double best_cost = std::numeric_limits<double>::infinity();

  /// Unary cost plus the pairwise disagreement with every earlier assigned tip.
  double added_cost(int i, int j) const {
    if (j < 0) return options.unmatched_cost;
    double cost = map_distance[i][j];
    for (int k = 0; k < i; ++k)
      if (current[k] >= 0)
        cost += std::abs(source_between[i][k] - target_between[j][current[k]]);
    return cost;
  }

  void run(int i, double cost) {
    if (cost >= best_cost) return;
    if (i == static_cast<int>(choices.size())) {
      best_cost = cost, best = current;
      return;
    }
    for (int j : choices[i]) {
      if (j >= 0 && used[j]) continue;
      const double c = added_cost(i, j);
      current[i] = j;
      if (j >= 0) used[j] = 1;
      run(i + 1, cost + c);
      if (j >= 0) used[j] = 0;
      current[i] = -1;
    }
  }
};

}  // namespace

std::vector<TipMatch> match_tips(const std::vector<std::vector<double>>& map_distance,
                                 const std::vector<std::vector<double>>& source_between,
                                 const std::vector<std::vector<double>>& target_between,
                                 const TipMatchingOptions& options) {
  const int ns = static_cast<int>(map_distance.size());
  const int nt = static_cast<int>(target_between.size());
  Search search{map_distance, source_between, target_between, options, {}, {}, {}, {}};
  for (int i = 0; i < ns; ++i) {
    std::vector<int> order(nt);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(),
              [&](int a, int b) { return map_distance[i][a] < map_distance[i][b]; });
    order.resize(std::min(nt, options.candidates));
    order.push_back(-1);
    search.choices.push_back(order);
  }
  search.current.assign(ns, -1);
  search.best.assign(ns, -1);
  search.used.assign(nt, 0);
  search.run(0, 0.0);
  std::vector<TipMatch> out;
  for (int i = 0; i < ns; ++i) {
    if (search.best[i] < 0) continue;
    // Its share: the unary term and half of each pairwise disagreement it takes part in.
    double cost = map_distance[i][search.best[i]];
    for (int k = 0; k < ns; ++k)
      if (k != i && search.best[k] >= 0)
        cost += 0.5 * std::abs(source_between[i][k] - target_between[search.best[i]][search.best[k]]);
    out.push_back({i, search.best[i], cost});
  }
  return out;
}

}  // namespace metamorph
