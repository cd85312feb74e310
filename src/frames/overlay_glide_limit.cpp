// limit_overlay_glides (frames/overlay_glide.h): which overlay glides a morph keeps — the ones
// that remove a jump worth their narrow triangles, side twins together, under the vertex bound.
#include <algorithm>
#include <array>
#include <limits>
#include <map>
#include <optional>
#include <utility>
#include <vector>

#include "frames/overlay_glide.h"

namespace metamorph {
namespace {

/// Range add, range max over elements 0..n-1.
class MaxTree {
 public:
  explicit MaxTree(const std::vector<long long>& values) : n_(values.size()) {
    size_ = 1;
    while (size_ < n_) size_ *= 2;
    max_.assign(2 * size_, std::numeric_limits<long long>::min() / 4);
    add_.assign(2 * size_, 0);
    for (std::size_t i = 0; i < n_; ++i) max_[size_ + i] = values[i];
    for (std::size_t i = size_ - 1; i > 0; --i) max_[i] = std::max(max_[2 * i], max_[2 * i + 1]);
  }
  long long max(std::size_t lo, std::size_t hi) const { return query(1, 0, size_, lo, hi); }
  void add(std::size_t lo, std::size_t hi, long long v) { update(1, 0, size_, lo, hi, v); }

 private:
  long long query(std::size_t node, std::size_t l, std::size_t r, std::size_t lo,
                  std::size_t hi) const {
    if (hi <= l || r <= lo) return std::numeric_limits<long long>::min() / 4;
    if (lo <= l && r <= hi) return max_[node];
    const std::size_t m = (l + r) / 2;
    return add_[node] + std::max(query(2 * node, l, m, lo, hi), query(2 * node + 1, m, r, lo, hi));
  }
  void update(std::size_t node, std::size_t l, std::size_t r, std::size_t lo, std::size_t hi,
              long long v) {
    if (hi <= l || r <= lo) return;
    if (lo <= l && r <= hi) {
      max_[node] += v;
      add_[node] += v;
      return;
    }
    const std::size_t m = (l + r) / 2;
    update(2 * node, l, m, lo, hi, v);
    update(2 * node + 1, m, r, lo, hi, v);
    max_[node] = add_[node] + std::max(max_[2 * node], max_[2 * node + 1]);
  }
  std::size_t n_, size_;
  std::vector<long long> max_, add_;
};

}  // namespace

double overlay_jump_floor(const SurfaceMorph& morph, double min_jump) {
  return min_jump * end_shapes_diagonal(morph);
}

/// The glides' twins: a glide of a group that changes a patch side and the glide of the same
/// stamp and side vertex in the other patch. Per patch, per glide: {patch, glide} of its twin,
/// {-1, -1} for a glide inside its patch, {-2, -2} for a side glide without a twin (its other
/// patch's group got no glide).
std::vector<std::vector<std::array<int, 2>>> glide_twins(
    const SurfaceMorph& morph, const std::vector<OverlayGlides>& patches) {
  std::vector<std::vector<std::array<int, 2>>> twin(patches.size());
  std::map<std::pair<double, int>, std::vector<std::array<int, 2>>> by_side;
  for (std::size_t p = 0; p < patches.size(); ++p) {
    const OverlayGlides& o = patches[p];
    twin[p].assign(o.glides.size(), {-1, -1});
    for (std::size_t i = 0; i < o.glides.size() && i < o.side_vertex.size(); ++i)
      if (o.side_vertex[i] >= 0)
        by_side[{o.glides[i].end, morph.patches[p].global_ids[o.side_vertex[i]]}].push_back(
            {static_cast<int>(p), static_cast<int>(i)});
  }
  for (const auto& [key, list] : by_side) {
    const bool pair = list.size() == 2 && list[0][0] != list[1][0];
    for (std::size_t k = 0; k < list.size(); ++k)
      twin[list[k][0]][list[k][1]] = pair ? list[1 - k] : std::array<int, 2>{-2, -2};
  }
  return twin;
}

/// Twins get one window (the later begin: both replaced triangle sets are alive from it) and
/// the larger jump; side glides without a twin are dropped.
void pair_side_glides(const SurfaceMorph& morph, std::vector<OverlayGlides>& patches) {
  const auto twin = glide_twins(morph, patches);
  std::vector<std::vector<char>> keep(patches.size());
  for (std::size_t p = 0; p < patches.size(); ++p) {
    keep[p].assign(patches[p].glides.size(), 1);
    for (std::size_t i = 0; i < keep[p].size(); ++i) {
      const auto [q, j] = twin[p][i];
      if (q == -2) keep[p][i] = 0;
      if (q < 0) continue;
      OverlayGlide& a = patches[p].glides[i];
      a.begin = std::max(a.begin, patches[q].glides[j].begin);
      if (i < patches[p].jumps.size() && static_cast<std::size_t>(j) < patches[q].jumps.size())
        patches[p].jumps[i] = std::max(patches[p].jumps[i], patches[q].jumps[j]);
    }
  }
  for (std::size_t p = 0; p < patches.size(); ++p) patches[p].retain(keep[p]);
}

namespace {

/// The frame vertex counts over time, as glides are kept: the times where a count can change
/// (every stamp, every glide's begin and end, and each glide's shortest begin), element 2j of
/// the tree the time x[j], element 2j + 1 the open interval (x[j], x[j + 1]).
class VertexBudget {
 public:
  VertexBudget(const SurfaceMorph& morph, const std::vector<OverlayGlides>& patches,
               double min_window)
      : x_(times(morph, patches, min_window)), tree_(counts(morph)) {}

  std::size_t index(double t) const {
    return static_cast<std::size_t>(std::lower_bound(x_.begin(), x_.end(), t) - x_.begin());
  }
  double time(std::size_t j) const { return x_[j]; }
  /// Whether `extra` more vertices shown over (x[b], x[last]) keep every time under `bound`.
  bool fits(std::size_t b, std::size_t last, long long extra, long long bound) const {
    return tree_.max(2 * b + 1, 2 * last) + extra <= bound;
  }
  void add(std::size_t b, std::size_t last, long long extra) {
    tree_.add(2 * b + 1, 2 * last, extra);
  }
  /// The earliest b in [lo, hi) that fits, else hi: the tree's maximum over (x[b], x[last])
  /// does not grow with b, so a binary search finds it.
  std::size_t earliest_fit(std::size_t lo, std::size_t hi, std::size_t last, long long extra,
                           long long bound) const {
    while (lo < hi) {
      const std::size_t mid = lo + (hi - lo) / 2;
      if (fits(mid, last, extra, bound))
        hi = mid;
      else
        lo = mid + 1;
    }
    return lo;
  }

 private:
  static std::vector<double> times(const SurfaceMorph& morph,
                                   const std::vector<OverlayGlides>& patches, double min_window) {
    std::vector<double> x{0.0, 1.0};
    for (const MorphVertex& v : morph.vertices) {
      if (v.insertion > 0.0 && v.insertion < 1.0) x.push_back(v.insertion);
      if (v.removal > 0.0 && v.removal < 1.0) x.push_back(v.removal);
    }
    for (const OverlayGlides& p : patches)
      for (const OverlayGlide& g : p.glides) {
        x.push_back(g.begin), x.push_back(g.end);
        if (g.end - min_window > g.begin) x.push_back(g.end - min_window);
      }
    std::sort(x.begin(), x.end());
    x.erase(std::unique(x.begin(), x.end()), x.end());
    return x;
  }
  /// Vertices present at x[j] (and on the interval after it): insertion <= t < removal.
  std::vector<long long> counts(const SurfaceMorph& morph) const {
    std::vector<long long> delta(x_.size() + 1, 0);
    for (const MorphVertex& v : morph.vertices) {
      const std::size_t in = v.insertion > 0.0 ? index(std::min(v.insertion, 1.0)) : 0;
      const std::size_t out = v.removal < 1.0 ? index(v.removal) : x_.size();
      if (in < out) ++delta[in], --delta[out];
    }
    std::vector<long long> count(2 * x_.size(), 0);
    long long running = 0;
    for (std::size_t j = 0; j < x_.size(); ++j) {
      running += delta[j];
      count[2 * j] = count[2 * j + 1] = running;
    }
    return count;
  }
  std::vector<double> x_;
  MaxTree tree_;
};

/// m + n - k of the refined meshes, and of the input files where they differ (Steiner vertices
/// count in m and n but not in the files; stats.json's check uses the files).
long long vertex_bound(const SurfaceMorph& morph) {
  long long bound = static_cast<long long>(morph.source_vertex_count) + morph.target_vertex_count -
                    morph.matched_vertices;
  if (morph.source_mesh && morph.target_mesh)
    bound = std::min(bound, static_cast<long long>(morph.source_mesh->positions.size() +
                                                   morph.target_mesh->positions.size()) -
                                morph.matched_vertices);
  return bound;
}

/// One glide to place: its jump, where it is, its twin's {patch, glide} or {-1, -1}, the
/// extra vertices of both, and its steps (OverlayGlides::steps: how many, the most extra
/// vertices of one; 0, 0 for none).
struct GlideCandidate {
  double jump;
  std::size_t patch, glide;
  std::array<int, 2> twin;
  long long extra;
  int steps = 0;
  long long step_extra = 0;
};

/// The glides, largest jump first, twins once (the first of the two; extra vertices summed).
std::vector<GlideCandidate> candidates(const SurfaceMorph& morph,
                                       const std::vector<OverlayGlides>& patches) {
  const auto twin = glide_twins(morph, patches);
  auto extra_of = [&](std::size_t p, std::size_t i) -> long long {
    return patches[p].extra_vertices.empty() ? 0 : patches[p].extra_vertices[i];
  };
  std::vector<GlideCandidate> order;
  for (std::size_t p = 0; p < patches.size(); ++p)
    for (std::size_t i = 0; i < patches[p].glides.size(); ++i) {
      const int steps = i < patches[p].steps.size() ? patches[p].steps[i] : 0;
      if (steps < 0) continue;  // placed with its group's glide
      const auto [q, j] = twin[p][i];
      if (q >= 0 && (static_cast<std::size_t>(q) < p ||
                     (static_cast<std::size_t>(q) == p && static_cast<std::size_t>(j) < i)))
        continue;
      const double jump = patches[p].jumps.empty() ? 0.0 : patches[p].jumps[i];
      order.push_back({jump, p, i, twin[p][i], extra_of(p, i) + (q >= 0 ? extra_of(q, j) : 0)});
      for (int k = 1; k <= steps; ++k) {
        order.back().steps = steps;
        order.back().step_extra = std::max(order.back().step_extra, extra_of(p, i + k));
      }
    }
  std::stable_sort(
      order.begin(), order.end(),
      [](const GlideCandidate& a, const GlideCandidate& b) { return a.jump > b.jump; });
  return order;
}

/// Keeps the placed glides (a stepped group: its steps, over its window), in stamp order.
void keep_placed(const std::vector<GlideCandidate>& order, const std::vector<char>& kept,
                 const std::vector<char>& stepped, std::vector<OverlayGlides>& patches) {
  std::vector<std::vector<char>> keep(patches.size());
  for (std::size_t p = 0; p < patches.size(); ++p) keep[p].assign(patches[p].glides.size(), 0);
  for (std::size_t k = 0; k < order.size(); ++k) {
    if (!kept[k]) continue;
    OverlayGlides& o = patches[order[k].patch];
    const std::size_t i = order[k].glide;
    if (const auto [q, j] = order[k].twin; q >= 0) keep[q][j] = 1;
    if (!stepped[k]) {
      keep[order[k].patch][i] = 1;
      continue;
    }
    for (int s = 0; s < order[k].steps; ++s) {
      OverlayGlide& step = o.glides[i + 1 + s];
      const auto [begin, end] = step_window(o.glides[i].begin, o.glides[i].end, s, order[k].steps);
      step.begin = begin, step.end = end;
      keep[order[k].patch][i + 1 + s] = 1;
    }
  }
  for (std::size_t p = 0; p < patches.size(); ++p) {
    OverlayGlides& o = patches[p];
    std::vector<std::size_t> by_end;
    for (std::size_t i = 0; i < o.glides.size(); ++i)
      if (keep[p][i]) by_end.push_back(i);
    std::stable_sort(by_end.begin(), by_end.end(), [&](std::size_t a, std::size_t b) {
      return o.glides[a].end < o.glides[b].end;
    });
    o.reorder(by_end);
    o.steps.clear();
  }
}

}  // namespace

OverlayGlideLimits limit_overlay_glides(const SurfaceMorph& morph,
                                        std::vector<OverlayGlides>& patches, double min_jump,
                                        double min_window) {
  const double least = overlay_jump_floor(morph, min_jump);
  pair_side_glides(morph, patches);
  for (OverlayGlides& p : patches) {
    std::vector<char> keep(p.glides.size(), 1);
    for (std::size_t i = 0; i < keep.size() && i < p.jumps.size(); ++i)
      keep[i] = i < p.steps.size() && p.steps[i] < 0 ? keep[i - 1] : p.jumps[i] >= least;
    p.retain(keep);
  }
  const long long bound = vertex_bound(morph);
  VertexBudget budget(morph, patches, min_window);
  const std::vector<GlideCandidate> order = candidates(morph, patches);
  // First as many glides as fit, each with its shortest window (its own, or the last
  // min_window before its stamp) and its fewest extra vertices (its steps, where it has
  // them), largest jump first; then, in the same order, each glide whole where it fits, its
  // window made as long as what is left allows, up to its own. A glide's old triangles are
  // alive over any part of its window, so a later begin is always valid.
  std::vector<std::size_t> shortest(order.size());
  std::vector<char> kept(order.size(), 0), stepped(order.size(), 0);
  auto extra = [&](std::size_t k) { return stepped[k] ? order[k].step_extra : order[k].extra; };
  OverlayGlideLimits out;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const OverlayGlide& g = patches[order[k].patch].glides[order[k].glide];
    const std::size_t last = budget.index(g.end);
    shortest[k] = std::max(budget.index(g.begin), budget.index(g.end - min_window));
    if (order[k].extra <= 0 || shortest[k] >= last) {
      kept[k] = 1;
      continue;
    }
    stepped[k] = order[k].steps > 0 && order[k].step_extra < order[k].extra;
    if (!budget.fits(shortest[k], last, extra(k), bound)) {
      out.dropped += order[k].twin[0] >= 0 ? 2 : 1;
      continue;
    }
    budget.add(shortest[k], last, extra(k));
    kept[k] = 1;
  }
  for (std::size_t k = 0; k < order.size(); ++k) {
    OverlayGlide& g = patches[order[k].patch].glides[order[k].glide];
    const std::size_t first = budget.index(g.begin), last = budget.index(g.end);
    if (!kept[k] || order[k].extra <= 0 || shortest[k] >= last) continue;
    budget.add(shortest[k], last, -extra(k));
    if (stepped[k] && budget.fits(shortest[k], last, order[k].extra, bound)) stepped[k] = 0;
    const std::size_t b = budget.earliest_fit(first, shortest[k], last, extra(k), bound);
    budget.add(b, last, extra(k));
    out.stepped += stepped[k];
    out.step_glides += stepped[k] ? order[k].steps : 0;
    if (b == first) continue;
    g.begin = budget.time(b);
    if (const auto [q, j] = order[k].twin; q >= 0) patches[q].glides[j].begin = g.begin;
    ++out.shortened;
  }
  keep_placed(order, kept, stepped, patches);
  return out;
}

}  // namespace metamorph
