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

std::vector<int> vertices_of(const std::vector<Face>& faces) {
  std::vector<int> out;
  for (const Face& f : faces) out.insert(out.end(), f.begin(), f.end());
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

/// The edges of `faces` that are not edges of `other`, each once as (min, max).
std::vector<std::array<int, 2>> edges_not_in(const std::vector<Face>& faces,
                                             const std::vector<Face>& other) {
  auto edges = [](const std::vector<Face>& list) {
    std::vector<std::array<int, 2>> out;
    for (const Face& f : list)
      for (int i = 0; i < 3; ++i)
        out.push_back({std::min(f[i], f[(i + 1) % 3]), std::max(f[i], f[(i + 1) % 3])});
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  };
  const auto mine = edges(faces), theirs = edges(other);
  std::vector<std::array<int, 2>> out;
  std::set_difference(mine.begin(), mine.end(), theirs.begin(), theirs.end(),
                      std::back_inserter(out));
  return out;
}

/// The largest distance between the surface before the group's stamp (its old triangles) and
/// after it (its new ones): the difference is linear on each face of their overlay, so it is
/// largest at an overlay vertex — a vertex only one side has (on the other side: the point of
/// the triangle holding it), or a crossing of an old-only and a new-only edge. A vertex the
/// group removes is taken where its glide left it (an instant before the stamp).
double group_jump(const std::vector<Point2>& domain, MotionAt& motion, const StampGroup& g) {
  const std::vector<int> old_v = vertices_of(g.old_faces), new_v = vertices_of(g.new_faces);
  auto removed = [&](int v) { return !std::binary_search(new_v.begin(), new_v.end(), v); };
  auto before = [&](int v) { return removed(v) ? motion.position_before_removal(v) : motion.position(v); };
  auto after = [&](int v) { return motion.position(v); };
  auto surface = [&](const std::vector<Face>& faces, const Point2& p, auto&& at)
      -> std::optional<Vec3> {
    const auto f = face_holding(domain, faces, p);
    if (!f) return std::nullopt;
    const auto w = barycentric_weights(domain[(*f)[0]], domain[(*f)[1]], domain[(*f)[2]], p);
    return Vec3(w[0] * at((*f)[0]) + w[1] * at((*f)[1]) + w[2] * at((*f)[2]));
  };
  double jump = 0.0;
  for (int v : old_v)
    if (removed(v))
      if (const auto q = surface(g.new_faces, domain[v], after)) jump = std::max(jump, (before(v) - *q).norm());
  for (int v : new_v)
    if (!std::binary_search(old_v.begin(), old_v.end(), v))
      if (const auto q = surface(g.old_faces, domain[v], before)) jump = std::max(jump, (after(v) - *q).norm());
  const auto old_e = edges_not_in(g.old_faces, g.new_faces);
  const auto new_e = edges_not_in(g.new_faces, g.old_faces);
  for (const auto& [p, q] : old_e)
    for (const auto& [x, y] : new_e) {
      if (!segments_cross_properly(domain[p], domain[q], domain[x], domain[y])) continue;
      const auto [u, w] = segment_crossing(domain[p], domain[q], domain[x], domain[y]);
      const Vec3 b = (1.0 - u) * before(p) + u * before(q);
      const Vec3 a = (1.0 - w) * after(x) + w * after(y);
      jump = std::max(jump, (b - a).norm());
    }
  return jump;
}

/// The operations of one stamp, log entries [first, end), applied to `replay` and grouped.
/// `marked`: triangles an overlay glide ending at the stamp replaces.
std::vector<StampGroup> apply_stamp(const OperationLog& log, std::size_t first, std::size_t end,
                                    Triangulation& replay, const std::vector<char>& marked,
                                    std::vector<int>& made_by) {
  std::vector<int> parent(end - first), new_ids;
  for (std::size_t k = 0; k < parent.size(); ++k) parent[k] = static_cast<int>(k);
  auto root = [&](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  std::vector<std::vector<Face>> old_faces(parent.size());
  std::vector<char> glided(parent.size(), 0);
  std::vector<int> made;  // triangles made at this stamp (some removed again)
  for (std::size_t i = first; i < end; ++i) {
    const int local = static_cast<int>(i - first);
    for (int tri : log.removed(i)) {
      if (tri < static_cast<int>(marked.size()) && marked[tri]) glided[local] = 1;
      if (tri < static_cast<int>(made_by.size()) && made_by[tri] >= 0) {
        parent[root(local)] = root(made_by[tri]);
        made_by[tri] = -1;
      } else {
        old_faces[local].push_back(replay.triangle(tri).v);
      }
    }
    replay.replace(log.removed(i), log.added(i), &new_ids);
    for (int tri : new_ids) {
      if (tri >= static_cast<int>(made_by.size())) made_by.resize(tri + 1, -1);
      made_by[tri] = local;
      made.push_back(tri);
    }
  }
  std::vector<int> slot(parent.size(), -1);
  std::vector<StampGroup> groups;
  for (std::size_t k = 0; k < parent.size(); ++k) {
    const int r = root(static_cast<int>(k));
    if (slot[r] < 0) slot[r] = static_cast<int>(groups.size()), groups.emplace_back();
    StampGroup& g = groups[slot[r]];
    g.ops.push_back(first + k);
    g.old_faces.insert(g.old_faces.end(), old_faces[k].begin(), old_faces[k].end());
    g.glided = g.glided || glided[k];
  }
  for (int tri : made)
    if (made_by[tri] >= 0) {
      groups[slot[root(made_by[tri])]].new_faces.push_back(replay.triangle(tri).v);
      made_by[tri] = -1;
    }
  return groups;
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
  std::size_t next_glide = 0;
  for (std::size_t first = 0; first < log.size();) {
    const double stamp = log.entry(first).time;
    std::size_t end = first + 1;
    while (end < log.size() && log.entry(end).time == stamp) ++end;
    std::vector<int> marked;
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
    const std::vector<StampGroup> groups = apply_stamp(log, first, end, replay, mark, made_by);
    for (int tri : marked) mark[tri] = 0;
    motion.reset(stamp);
    for (const StampGroup& g : groups) {
      const double jump = g.glided ? 0.0 : group_jump(domain, motion, g);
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
