#include "correspondence/tip_matching.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace metamorph {
namespace {

struct Search {
  const std::vector<std::vector<double>>& unary;
  const std::vector<std::vector<double>>& source_between;
  const std::vector<std::vector<double>>& target_between;
  const TipMatchingOptions& options;
  std::vector<std::vector<int>> choices;  // per source tip: candidate target tips, -1 last
  std::vector<int> current;
  std::vector<char> used;
  std::vector<std::pair<double, std::vector<int>>> leaves;  // the best few, sorted
  std::size_t keep = 64;
  double pair_weight = 1.0;  // 2 / (tips - 1): a tip's pairwise share is a mean, not a sum

  double bound() const {
    return leaves.size() < keep ? std::numeric_limits<double>::infinity() : leaves.back().first;
  }

  /// Unary cost plus the pairwise disagreement with every earlier assigned tip.
  double added_cost(int i, int j) const {
    if (j < 0) return options.unmatched_cost;
    double cost = unary[i][j];
    for (int k = 0; k < i; ++k)
      if (current[k] >= 0)
        cost += pair_weight * std::abs(source_between[i][k] - target_between[j][current[k]]);
    return cost;
  }

  void run(int i, double cost) {
    if (cost >= bound()) return;
    if (i == static_cast<int>(choices.size())) {
      const auto at = std::upper_bound(
          leaves.begin(), leaves.end(), cost,
          [](double c, const std::pair<double, std::vector<int>>& l) { return c < l.first; });
      leaves.insert(at, {cost, current});
      if (leaves.size() > keep) leaves.pop_back();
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

int differing(const std::vector<int>& a, const std::vector<int>& b) {
  int count = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i] >= 0 && b[i] >= 0 && a[i] != b[i]) ++count;
  return count;
}

}  // namespace

std::vector<TipAssignment> match_tips(const std::vector<std::vector<double>>& unary,
                                      const std::vector<std::vector<double>>& source_between,
                                      const std::vector<std::vector<double>>& target_between,
                                      const TipMatchingOptions& options) {
  const int ns = static_cast<int>(unary.size());
  const int nt = static_cast<int>(target_between.size());
  Search search{unary, source_between, target_between, options, {}, {}, {}, {}};
  for (int i = 0; i < ns; ++i) {
    std::vector<int> order(nt);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) { return unary[i][a] < unary[i][b]; });
    order.resize(std::min(nt, options.candidates));
    order.push_back(-1);
    search.choices.push_back(order);
  }
  search.pair_weight = ns > 1 ? 2.0 / (ns - 1) : 1.0;
  search.current.assign(ns, -1);
  search.used.assign(nt, 0);
  search.run(0, 0.0);
  std::vector<TipAssignment> out;
  for (const auto& leaf : search.leaves) {
    // (Named copies, not a structured binding: clang 14 cannot capture one in the lambda.)
    const auto& cost = std::get<0>(leaf);
    const auto& target_of = std::get<1>(leaf);
    if (static_cast<int>(out.size()) >= options.assignments) break;
    const bool distinct = std::all_of(out.begin(), out.end(), [&](const TipAssignment& a) {
      return differing(a.target_of, target_of) >= 2;
    });
    if (!distinct) continue;
    TipAssignment a{target_of, std::vector<double>(ns, 0.0), cost};
    // A tip's share: its unary term and half of each pairwise disagreement it takes part in.
    for (int i = 0; i < ns; ++i) {
      if (target_of[i] < 0) continue;
      a.cost_of[i] = unary[i][target_of[i]];
      for (int k = 0; k < ns; ++k)
        if (k != i && target_of[k] >= 0)
          a.cost_of[i] +=
              0.5 * search.pair_weight *
              std::abs(source_between[i][k] - target_between[target_of[i]][target_of[k]]);
    }
    out.push_back(std::move(a));
  }
  return out;
}

}  // namespace metamorph
