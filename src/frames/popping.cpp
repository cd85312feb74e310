#include "frames/popping.h"

#include <algorithm>
#include <cmath>

#include "core/parallel.h"
#include "transform/triangulation.h"

namespace metamorph {
namespace {

struct Pop {
  double time;
  OperationKind kind;
  double jump;  ///< absolute
  bool glided;  ///< smoothed by an overlay glide
};

/// The vertices of the two triangles of a swap: the old diagonal (p, q) they share and the
/// two others (x, y), which the new diagonal joins.
bool swap_quad(const Face& a, const Face& b, std::array<int, 4>& pxqy) {
  for (int i = 0; i < 3; ++i) {
    const int p = a[(i + 1) % 3], q = a[(i + 2) % 3];
    for (int j = 0; j < 3; ++j)
      if (b[(j + 1) % 3] == q && b[(j + 2) % 3] == p) {
        pxqy = {p, a[i], q, b[j]};
        return true;
      }
  }
  return false;
}

std::vector<Pop> patch_pops(const MorphProblem& problem, const OperationLog& log,
                            const Geomorph& anchors, bool use_geomorph,
                            const OverlayGlides* overlays) {
  std::vector<Pop> pops;
  pops.reserve(log.size());
  std::vector<Point2> domain;
  domain.reserve(problem.vertices.size());
  for (const MorphVertex& v : problem.vertices) domain.push_back(v.domain);
  Triangulation replay(domain, problem.source_faces);
  std::vector<Face> host;  // the triangles an operation removes, as faces
  std::vector<SpokeCrossing> crossings;
  auto point_of = [&](MotionAt& motion, const Face& f, const Point2& p) {
    const auto w = barycentric_weights(domain[f[0]], domain[f[1]], domain[f[2]], p);
    return Vec3(w[0] * motion.position(f[0]) + w[1] * motion.position(f[1]) +
                w[2] * motion.position(f[2]));
  };
  MotionAt motion(problem, use_geomorph ? &anchors : nullptr, 0.0);
  // The operations an overlay glide smooths: those removing a triangle a glide ending at their
  // stamp replaces, or one made by such an operation at that stamp. At the stamp the glide's
  // overlay is the new surface exactly, so they do not jump.
  const bool glides = use_geomorph && overlays && !overlays->empty();
  std::vector<char> mark;
  std::vector<int> marked, new_ids;
  std::size_t next_glide = 0;
  double stamp = -1.0;
  auto set_mark = [&](int tri) {
    if (tri >= static_cast<int>(mark.size())) mark.resize(tri + 1, 0);
    mark[tri] = 1;
    marked.push_back(tri);
  };
  for (std::size_t i = 0; i < log.size(); ++i) {
    const OperationLog::Entry& e = log.entry(i);
    bool glided = false;
    if (glides) {
      if (e.time != stamp) {
        for (int tri : marked) mark[tri] = 0;
        marked.clear();
        stamp = e.time;
        const std::vector<OverlayGlide>& list = overlays->glides;
        while (next_glide < list.size() && list[next_glide].end < e.time) ++next_glide;
        for (std::size_t g = next_glide; g < list.size() && list[g].end == e.time; ++g)
          for (int tri : overlays->old_of(list[g])) set_mark(tri);
      }
      for (int tri : log.removed(i))
        if (tri < static_cast<int>(mark.size()) && mark[tri]) glided = true;
    }
    if (glided) {
      pops.push_back({e.time, e.kind, 0.0, true});
      replay.replace(log.removed(i), log.added(i), &new_ids);
      for (int tri : new_ids) set_mark(tri);
      continue;
    }
    motion.reset(e.time);
    double jump = 0.0;
    const std::span<const int> removed = log.removed(i);
    host.clear();
    for (int tri : removed) host.push_back(replay.triangle(tri).v);
    if (e.kind == OperationKind::vso) {
      if (const auto face = face_holding(domain, host, domain[e.vertex])) {
        const Vec3 inserted_at = motion.position(e.vertex);
        jump = (inserted_at - point_of(motion, *face, domain[e.vertex])).norm();
      }
    } else if (e.kind == OperationKind::vro) {
      const Vec3 removed_at = motion.position_before_removal(e.vertex);
      if (const auto face = face_holding(domain, log.added(i), domain[e.vertex]))
        jump = (removed_at - point_of(motion, *face, domain[e.vertex])).norm();
      spoke_crossings(domain, e.vertex, host, log.added(i), crossings);
      for (const SpokeCrossing& c : crossings) {
        const Vec3 before = (1.0 - c.u) * removed_at + c.u * motion.position(c.r);
        const Vec3 after = (1.0 - c.w) * motion.position(c.a) + c.w * motion.position(c.b);
        jump = std::max(jump, (before - after).norm());
      }
    } else if (removed.size() == 2) {
      std::array<int, 4> quad{};
      if (swap_quad(host[0], host[1], quad)) {
        const auto [p, x, q, y] = quad;
        const auto [u, w] = segment_crossing(domain[p], domain[q], domain[x], domain[y]);
        const Vec3 before = (1.0 - u) * motion.position(p) + u * motion.position(q);
        const Vec3 after = (1.0 - w) * motion.position(x) + w * motion.position(y);
        jump = (before - after).norm();
      }
    }
    pops.push_back({e.time, e.kind, jump, false});
    log.apply(i, replay);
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
