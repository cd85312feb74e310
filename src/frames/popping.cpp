#include "frames/popping.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <optional>

#include "core/parallel.h"
#include "core/predicates.h"
#include "transform/triangulation.h"

namespace metamorph {
namespace {

struct Pop {
  double time;
  OperationKind kind;
  double jump;  ///< absolute
  bool glided;  ///< smoothed by an overlay glide
};

/// The triangles of one stamp's operations that edit connected triangles (the operations
/// an overlay glide groups, frames/overlay_glide.h): the ones they remove that existed before
/// the stamp, and the ones they add and keep.
struct StampGroup {
  std::vector<Face> old_faces, new_faces;
  std::vector<std::size_t> ops;  ///< log entries
  bool glided = false;
};

/// Buffers reused from stamp to stamp (the measure visits every stamp of every patch).
struct StampScratch {
  std::vector<int> parent, new_ids, made, slot, owner;
  std::vector<char> glided;
  std::vector<Face> old_faces;  ///< removed triangles that existed before the stamp, by owner
  std::vector<StampGroup> groups;
  std::size_t used = 0;  ///< groups[0, used) are this stamp's
  std::vector<int> old_v, new_v;
  std::vector<std::array<int, 2>> edges_a, edges_b, old_e, new_e;
};

void vertices_of(const std::vector<Face>& faces, std::vector<int>& out) {
  out.clear();
  for (const Face& f : faces) out.insert(out.end(), f.begin(), f.end());
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

void edges_of(const std::vector<Face>& faces, std::vector<std::array<int, 2>>& out) {
  out.clear();
  for (const Face& f : faces)
    for (int i = 0; i < 3; ++i)
      out.push_back({std::min(f[i], f[(i + 1) % 3]), std::max(f[i], f[(i + 1) % 3])});
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

/// The edges of the group's old triangles that are not edges of its new ones, and back.
void edges_only_on_one_side(const StampGroup& g, StampScratch& s) {
  edges_of(g.old_faces, s.edges_a);
  edges_of(g.new_faces, s.edges_b);
  s.old_e.clear();
  s.new_e.clear();
  std::set_difference(s.edges_a.begin(), s.edges_a.end(), s.edges_b.begin(), s.edges_b.end(),
                      std::back_inserter(s.old_e));
  std::set_difference(s.edges_b.begin(), s.edges_b.end(), s.edges_a.begin(), s.edges_a.end(),
                      std::back_inserter(s.new_e));
}

/// The largest distance between the surface before the group's stamp (its old triangles) and
/// after it (its new ones): the difference is linear on each face of their overlay, so it is
/// largest at an overlay vertex — a vertex only one side has (on the other side: the point of
/// the triangle holding it), or a crossing of an old-only and a new-only edge. A vertex the
/// group removes is taken where its glide left it (an instant before the stamp).
double group_jump(const std::vector<Point2>& domain, MotionAt& motion, const StampGroup& g,
                  StampScratch& s) {
  vertices_of(g.old_faces, s.old_v);
  vertices_of(g.new_faces, s.new_v);
  const std::vector<int>&old_v = s.old_v, &new_v = s.new_v;
  auto removed = [&](int v) { return !std::binary_search(new_v.begin(), new_v.end(), v); };
  auto before = [&](int v) {
    return removed(v) ? motion.position_before_removal(v) : motion.position(v);
  };
  auto after = [&](int v) { return motion.position(v); };
  auto surface = [&](const std::vector<Face>& faces, const Point2& p,
                     auto&& at) -> std::optional<Vec3> {
    const auto f = face_holding(domain, faces, p);
    if (!f) return std::nullopt;
    const auto w = barycentric_weights(domain[(*f)[0]], domain[(*f)[1]], domain[(*f)[2]], p);
    return Vec3(w[0] * at((*f)[0]) + w[1] * at((*f)[1]) + w[2] * at((*f)[2]));
  };
  double jump = 0.0;
  for (int v : old_v)
    if (removed(v))
      if (const auto q = surface(g.new_faces, domain[v], after))
        jump = std::max(jump, (before(v) - *q).norm());
  for (int v : new_v)
    if (!std::binary_search(old_v.begin(), old_v.end(), v))
      if (const auto q = surface(g.old_faces, domain[v], before))
        jump = std::max(jump, (after(v) - *q).norm());
  edges_only_on_one_side(g, s);
  for (const auto& [p, q] : s.old_e)
    for (const auto& [x, y] : s.new_e) {
      if (!segments_cross_properly(domain[p], domain[q], domain[x], domain[y])) continue;
      const auto [u, w] = segment_crossing(domain[p], domain[q], domain[x], domain[y]);
      const Vec3 b = (1.0 - u) * before(p) + u * before(q);
      const Vec3 a = (1.0 - w) * after(x) + w * after(y);
      jump = std::max(jump, (b - a).norm());
    }
  return jump;
}

/// The operations of one stamp, log entries [first, end), applied to `replay` and grouped into
/// s.groups[0, s.used). `marked`: triangles an overlay glide ending at the stamp replaces.
void apply_stamp(const OperationLog& log, std::size_t first, std::size_t end, Triangulation& replay,
                 const std::vector<char>& marked, std::vector<int>& made_by, StampScratch& s) {
  const std::size_t n = end - first;
  s.parent.resize(n);
  for (std::size_t k = 0; k < n; ++k) s.parent[k] = static_cast<int>(k);
  auto root = [&](int i) {
    while (s.parent[i] != i) i = s.parent[i] = s.parent[s.parent[i]];
    return i;
  };
  s.old_faces.clear();
  s.owner.clear();
  s.glided.assign(n, 0);
  s.made.clear();  // triangles made at this stamp (some removed again)
  for (std::size_t i = first; i < end; ++i) {
    const int local = static_cast<int>(i - first);
    for (int tri : log.removed(i)) {
      if (tri < static_cast<int>(marked.size()) && marked[tri]) s.glided[local] = 1;
      if (tri < static_cast<int>(made_by.size()) && made_by[tri] >= 0) {
        s.parent[root(local)] = root(made_by[tri]);
        made_by[tri] = -1;
      } else {
        s.old_faces.push_back(replay.triangle(tri).v);
        s.owner.push_back(local);
      }
    }
    replay.replace(log.removed(i), log.added(i), &s.new_ids);
    for (int tri : s.new_ids) {
      if (tri >= static_cast<int>(made_by.size())) made_by.resize(tri + 1, -1);
      made_by[tri] = local;
      s.made.push_back(tri);
    }
  }
  s.slot.assign(n, -1);
  s.used = 0;
  auto group_of = [&](int op) -> StampGroup& {
    const int r = root(op);
    if (s.slot[r] < 0) {
      s.slot[r] = static_cast<int>(s.used++);
      if (s.groups.size() < s.used) s.groups.emplace_back();
      StampGroup& g = s.groups[s.used - 1];
      g.old_faces.clear(), g.new_faces.clear(), g.ops.clear(), g.glided = false;
    }
    return s.groups[s.slot[r]];
  };
  for (std::size_t k = 0; k < n; ++k) {
    StampGroup& g = group_of(static_cast<int>(k));
    g.ops.push_back(first + k);
    g.glided = g.glided || s.glided[k];
  }
  for (std::size_t j = 0; j < s.old_faces.size(); ++j)
    group_of(s.owner[j]).old_faces.push_back(s.old_faces[j]);
  for (int tri : s.made)
    if (made_by[tri] >= 0) {
      group_of(made_by[tri]).new_faces.push_back(replay.triangle(tri).v);
      made_by[tri] = -1;
    }
}

std::vector<Pop> patch_pops(const MorphProblem& problem, const OperationLog& log,
                            const Geomorph& anchors, bool use_geomorph,
                            const OverlayGlides* overlays) {
  std::vector<Pop> pops(log.size());
  std::vector<Point2> domain;
  domain.reserve(problem.vertices.size());
  for (const MorphVertex& v : problem.vertices) domain.push_back(v.domain);
  Triangulation replay(domain, problem.source_faces);
  MotionAt motion(problem, use_geomorph ? &anchors : nullptr, 0.0);
  // The operations an overlay glide smooths: those of a group one of whose old triangles a
  // glide ending at their stamp replaces. At the stamp the glide's overlay is the new surface
  // exactly, so they do not jump.
  const bool glides = use_geomorph && overlays && !overlays->empty();
  std::vector<char> mark;
  std::vector<int> made_by;
  StampScratch scratch;
  std::vector<int> marked;
  std::size_t next_glide = 0;
  for (std::size_t first = 0; first < log.size();) {
    const double stamp = log.entry(first).time;
    std::size_t end = first + 1;
    while (end < log.size() && log.entry(end).time == stamp) ++end;
    marked.clear();
    if (glides) {
      const std::vector<OverlayGlide>& list = overlays->glides;
      while (next_glide < list.size() && list[next_glide].end < stamp) ++next_glide;
      for (std::size_t g = next_glide; g < list.size() && list[g].end == stamp; ++g)
        for (int tri : overlays->old_of(list[g])) {
          if (tri >= static_cast<int>(mark.size())) mark.resize(tri + 1, 0);
          mark[tri] = 1;
          marked.push_back(tri);
        }
    }
    apply_stamp(log, first, end, replay, mark, made_by, scratch);
    for (int tri : marked) mark[tri] = 0;
    motion.reset(stamp);
    for (std::size_t k = 0; k < scratch.used; ++k) {
      const StampGroup& g = scratch.groups[k];
      const double jump = g.glided ? 0.0 : group_jump(domain, motion, g, scratch);
      for (std::size_t i : g.ops) pops[i] = {stamp, log.entry(i).kind, jump, g.glided};
    }
    first = end;
  }
  return pops;
}

}  // namespace

PoppingReport measure_popping(const SurfaceMorph& morph, const SurfaceGeomorph& glides,
                              bool use_geomorph, const std::vector<double>& times, int threads) {
  PoppingReport report;
  report.geomorph = use_geomorph;
  report.diagonal = end_shapes_diagonal(morph);
  const double scale = report.diagonal > 0.0 ? 1.0 / report.diagonal : 1.0;

  std::vector<std::vector<Pop>> per_patch(morph.patches.size());
  parallel_for_largest_first(patch_sizes(morph), threads, [&](std::size_t i) {
    const PatchMorph& p = morph.patches[i];
    per_patch[i] = patch_pops(p.problem, p.transformation.log, glides.patches[i], use_geomorph,
                              i < glides.overlays.size() ? &glides.overlays[i] : nullptr);
  });

  std::vector<std::size_t> order(times.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return times[a] < times[b]; });
  std::vector<double> sorted(times.size());
  for (std::size_t k = 0; k < order.size(); ++k) sorted[k] = times[order[k]];
  std::vector<double> by_sorted(times.size(), 0.0);
  std::vector<double> jumps;
  double sum = 0.0;
  for (const std::vector<Pop>& pops : per_patch)
    for (const Pop& pop : pops) {
      const double jump = pop.jump * scale;
      if (pop.time >= 1.0) {
        // Shown only by the last frame, which is the target itself: no time left to glide.
        report.max_at_end = std::max(report.max_at_end, jump);
        continue;
      }
      ++report.operations;
      if (pop.glided) ++report.glided;
      sum += jump;
      jumps.push_back(jump);
      report.max = std::max(report.max, jump);
      if (jump > 0.005) ++report.above_half_percent[static_cast<std::size_t>(pop.kind)];
      double& kind_max = pop.kind == OperationKind::vso   ? report.max_vso
                         : pop.kind == OperationKind::vro ? report.max_vro
                                                          : report.max_swap;
      kind_max = std::max(kind_max, jump);
      // The first output time at or after the stamp shows this operation first.
      const auto at = std::lower_bound(sorted.begin(), sorted.end(), pop.time);
      if (at != sorted.end()) {
        double& slot = by_sorted[static_cast<std::size_t>(at - sorted.begin())];
        slot = std::max(slot, jump);
      }
    }
  report.mean = report.operations > 0 ? sum / static_cast<double>(report.operations) : 0.0;
  auto quantile = [&](double fraction) {
    if (jumps.empty()) return 0.0;
    const auto k = static_cast<std::size_t>(fraction * static_cast<double>(jumps.size() - 1));
    std::nth_element(jumps.begin(), jumps.begin() + static_cast<std::ptrdiff_t>(k), jumps.end());
    return jumps[k];
  };
  report.p50 = quantile(0.5);
  report.p90 = quantile(0.9);
  report.p99 = quantile(0.99);
  report.per_frame.assign(times.size(), 0.0);
  for (std::size_t k = 0; k < order.size(); ++k) report.per_frame[order[k]] = by_sorted[k];
  return report;
}

}  // namespace metamorph
