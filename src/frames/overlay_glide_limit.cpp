// limit_overlay_glides (frames/overlay_glide.h): which overlay glides a morph keeps — the ones
// that remove a jump worth their narrow triangles, side twins together, under the vertex bound.
#include <algorithm>
#include <array>
#include <map>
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
std::vector<std::vector<std::array<int, 2>>> glide_twins(const SurfaceMorph& morph,
                                                         const std::vector<OverlayGlides>& patches) {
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

long long limit_overlay_glides(const SurfaceMorph& morph, std::vector<OverlayGlides>& patches,
                               double min_jump) {
  const double least = overlay_jump_floor(morph, min_jump);
  pair_side_glides(morph, patches);
  for (OverlayGlides& p : patches) {
    std::vector<char> keep(p.glides.size(), 1);
    for (std::size_t i = 0; i < keep.size() && i < p.jumps.size(); ++i)
      keep[i] = p.jumps[i] >= least;
    p.retain(keep);
  }
  // m + n - k of the refined meshes, and of the input files where they differ (Steiner
  // vertices count in m and n but not in the files; stats.json's check uses the files).
  long long bound = static_cast<long long>(morph.source_vertex_count) +
                    morph.target_vertex_count - morph.matched_vertices;
  if (morph.source_mesh && morph.target_mesh)
    bound = std::min(bound, static_cast<long long>(morph.source_mesh->positions.size() +
                                                   morph.target_mesh->positions.size()) -
                                morph.matched_vertices);
  // Times where the count can change: every stamp and every glide's begin. Element 2j is the
  // time X[j], element 2j + 1 the open interval (X[j], X[j + 1]).
  std::vector<double> x{0.0, 1.0};
  for (const MorphVertex& v : morph.vertices) {
    if (v.insertion > 0.0 && v.insertion < 1.0) x.push_back(v.insertion);
    if (v.removal > 0.0 && v.removal < 1.0) x.push_back(v.removal);
  }
  for (const OverlayGlides& p : patches)
    for (const OverlayGlide& g : p.glides) x.push_back(g.begin), x.push_back(g.end);
  std::sort(x.begin(), x.end());
  x.erase(std::unique(x.begin(), x.end()), x.end());
  auto index = [&](double t) {
    return static_cast<std::size_t>(std::lower_bound(x.begin(), x.end(), t) - x.begin());
  };
  // Vertices present at X[j] (and on the interval after it): insertion <= t < removal.
  std::vector<long long> delta(x.size() + 1, 0);
  for (const MorphVertex& v : morph.vertices) {
    const std::size_t in = v.insertion > 0.0 ? index(std::min(v.insertion, 1.0)) : 0;
    const std::size_t out = v.removal < 1.0 ? index(v.removal) : x.size();
    if (in < out) ++delta[in], --delta[out];
  }
  std::vector<long long> count(2 * x.size(), 0);
  long long running = 0;
  for (std::size_t j = 0; j < x.size(); ++j) {
    running += delta[j];
    count[2 * j] = count[2 * j + 1] = running;
  }
  MaxTree tree(count);
  struct Candidate {
    double jump;
    std::size_t patch, glide;
  };
  std::vector<Candidate> order;
  for (std::size_t p = 0; p < patches.size(); ++p)
    for (std::size_t i = 0; i < patches[p].glides.size(); ++i)
      order.push_back({patches[p].jumps.empty() ? 0.0 : patches[p].jumps[i], p, i});
  std::stable_sort(order.begin(), order.end(),
                   [](const Candidate& a, const Candidate& b) { return a.jump > b.jump; });
  std::vector<std::vector<char>> keep(patches.size()), decided(patches.size());
  for (std::size_t p = 0; p < patches.size(); ++p) {
    keep[p].assign(patches[p].glides.size(), 0);
    decided[p].assign(patches[p].glides.size(), 0);
  }
  // Twins (one window) are kept or dropped together, their extra vertices added up.
  const auto twin = glide_twins(morph, patches);
  auto extra_of = [&](std::size_t p, std::size_t i) -> long long {
    return patches[p].extra_vertices.empty() ? 0 : patches[p].extra_vertices[i];
  };
  long long dropped = 0;
  for (const Candidate& c : order) {
    if (decided[c.patch][c.glide]) continue;
    const OverlayGlide& g = patches[c.patch].glides[c.glide];
    const auto [q, j] = twin[c.patch][c.glide];
    long long extra = extra_of(c.patch, c.glide);
    if (q >= 0) extra += extra_of(q, j), decided[q][j] = 1;
    // Shown for begin < t < end: elements 2 * index(begin) + 1 .. 2 * index(end) - 1.
    const std::size_t lo = 2 * index(g.begin) + 1, hi = 2 * index(g.end);
    if (extra > 0 && lo < hi) {
      if (tree.max(lo, hi) + extra > bound) {
        dropped += q >= 0 ? 2 : 1;
        continue;
      }
      tree.add(lo, hi, extra);
    }
    keep[c.patch][c.glide] = 1;
    if (q >= 0) keep[q][j] = 1;
  }
  for (std::size_t p = 0; p < patches.size(); ++p) patches[p].retain(keep[p]);
  return dropped;
}

}  // namespace metamorph
