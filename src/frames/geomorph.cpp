#include "frames/geomorph.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "core/parallel.h"
#include "transform/triangulation.h"

namespace metamorph {
namespace {

/// Glide chains deeper than this (a vertex hosted by a vertex hosted by ...) use plain
/// trajectories below, so evaluation never exhausts the stack.
constexpr int kMaxGlideDepth = 512;
/// Passes over a cycle of glides (each shrinks the error by the product of the glide weights
/// around the cycle, well below 1/2).
constexpr int kCyclePasses = 8;

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

Point2 minus(const Point2& a, const Point2& b) { return {a.x - b.x, a.y - b.y}; }
double cross(const Point2& a, const Point2& b) { return a.x * b.y - a.y * b.x; }

}  // namespace

std::array<double, 3> barycentric_weights(const Point2& a, const Point2& b, const Point2& c,
                                          const Point2& p) {
  auto area = [](const Point2& u, const Point2& v, const Point2& w) {
    return (v.x - u.x) * (w.y - u.y) - (v.y - u.y) * (w.x - u.x);
  };
  std::array<double, 3> w{std::max(0.0, area(p, b, c)), std::max(0.0, area(a, p, c)),
                          std::max(0.0, area(a, b, p))};
  const double sum = w[0] + w[1] + w[2];
  if (!(sum > 0.0)) return {1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0};
  for (double& x : w) x /= sum;
  return w;
}

std::optional<Face> face_holding(const std::vector<Point2>& domain, std::span<const Face> faces,
                                 const Point2& p) {
  for (const Face& f : faces)
    if (in_closed_triangle(domain[f[0]], domain[f[1]], domain[f[2]], p)) return f;
  return std::nullopt;
}

std::array<double, 2> segment_crossing(const Point2& p, const Point2& q, const Point2& x,
                                       const Point2& y) {
  const Point2 d1 = minus(q, p), d2 = minus(y, x), px = minus(x, p);
  const double denom = cross(d1, d2);
  if (denom == 0.0) return {0.5, 0.5};
  return {std::clamp(cross(px, d2) / denom, 0.0, 1.0), std::clamp(cross(px, d1) / denom, 0.0, 1.0)};
}

void spoke_crossings(const std::vector<Point2>& domain, int v, std::span<const Face> star,
                     std::span<const Face> hole, std::vector<SpokeCrossing>& out) {
  out.clear();
  std::vector<int> spokes;
  for (const Face& f : star)
    for (int k : f)
      if (k != v && std::find(spokes.begin(), spokes.end(), k) == spokes.end()) spokes.push_back(k);
  for (const Face& f : hole)
    for (int k = 0; k < 3; ++k) {
      const int a = f[k], b = f[(k + 1) % 3];
      if (a > b) continue;  // each hole edge once (interior edges appear in two faces)
      for (int r : spokes) {
        if (r == a || r == b ||
            !segments_cross_properly(domain[v], domain[r], domain[a], domain[b]))
          continue;
        const auto [u, w] = segment_crossing(domain[v], domain[r], domain[a], domain[b]);
        out.push_back({r, a, b, u, w});
      }
    }
}

Geomorph::Geomorph(const MorphProblem& problem, const OperationLog& log, GeomorphOptions options,
                   const std::vector<char>& overlay_removed, ReplayWatcher* watcher) {
  const int n = problem.morph_vertex_count();
  insertion_.assign(n, -1);
  removal_.assign(n, -1);
  std::vector<Point2> domain;
  domain.reserve(n);
  for (const MorphVertex& v : problem.vertices) domain.push_back(v.domain);
  Triangulation replay(domain, problem.source_faces);
  if (watcher) watcher->started(replay);
  const double window = std::max(0.0, options.window);
  auto add_anchor = [&](std::vector<int>& slot, int v, double begin, double end) {
    slot[v] = static_cast<int>(anchors_.size());
    anchors_.push_back({static_cast<std::uint32_t>(terms_.size()), 0, begin, end});
  };
  auto add_term = [&](int vertex, double weight) {
    terms_.push_back({vertex, weight});
    ++anchors_.back().term_count;
  };
  std::vector<Face> host;  // the triangles an operation removes, as faces
  std::vector<SpokeCrossing> crossings;
  std::vector<int> added_ids;  // (for the watcher)
  for (std::size_t i = 0; i < log.size(); ++i) {
    if (watcher) watcher->before_edit(i, replay);
    const OperationLog::Entry& e = log.entry(i);
    const Point2& p = domain[e.vertex < 0 ? 0 : e.vertex];
    host.clear();
    for (int tri : log.removed(i)) host.push_back(replay.triangle(tri).v);
    if (e.kind == OperationKind::vso) {
      const auto face = face_holding(domain, host, p);
      if (face) {
        add_anchor(insertion_, e.vertex, e.time, std::min(1.0, e.time + window));
        const auto w =
            barycentric_weights(domain[(*face)[0]], domain[(*face)[1]], domain[(*face)[2]], p);
        for (int k = 0; k < 3; ++k)
          if (w[k] != 0.0) add_term((*face)[k], w[k]);
      }
    }
    if (watcher) {
      replay.replace(log.removed(i), log.added(i), &added_ids);
      watcher->after_edit(i, replay, added_ids);
    } else {
      log.apply(i, replay);
    }
    if (e.kind != OperationKind::vro) continue;
    const std::span<const Face> hole = log.added(i);
    const auto face = face_holding(domain, hole, p);
    if (!face) continue;
    if (e.vertex < static_cast<int>(overlay_removed.size()) && overlay_removed[e.vertex]) {
      // An overlay glide moves the surface instead; once removed, the vertex sits on the
      // hole's surface (for glides that still refer to it).
      add_anchor(removal_, e.vertex, e.time, e.time);
      const auto b =
          barycentric_weights(domain[(*face)[0]], domain[(*face)[1]], domain[(*face)[2]], p);
      for (int k = 0; k < 3; ++k)
        if (b[k] != 0.0) add_term((*face)[k], b[k]);
      continue;
    }
    // Least squares over the overlay vertices of old star and new hole: at the vertex,
    // x_v = new(v); at a crossing of spoke (v, r) at u with hole edge (a, b) at w,
    // (1 - u) x_v + u x_r = (1 - w) x_a + w x_b. Minimizing the sum of squared jumps gives
    // x_v = [new(v) + sum (1 - u)((1 - w) x_a + w x_b - u x_r)] / [1 + sum (1 - u)^2],
    // an affine combination (its weights sum to 1).
    add_anchor(removal_, e.vertex, std::max(0.0, e.time - window), e.time);
    double denominator = 1.0;
    const auto w =
        barycentric_weights(domain[(*face)[0]], domain[(*face)[1]], domain[(*face)[2]], p);
    for (int k = 0; k < 3; ++k)
      if (w[k] != 0.0) add_term((*face)[k], w[k]);
    spoke_crossings(domain, e.vertex, host, hole, crossings);
    for (const SpokeCrossing& c : crossings) {
      add_term(c.a, (1.0 - c.u) * (1.0 - c.w));
      add_term(c.b, (1.0 - c.u) * c.w);
      add_term(c.r, -(1.0 - c.u) * c.u);
      denominator += (1.0 - c.u) * (1.0 - c.u);
    }
    const SurfaceAnchor& anchor = anchors_.back();
    for (std::uint32_t k = 0; k < anchor.term_count; ++k)
      terms_[anchor.first_term + k].weight /= denominator;
  }
  if (watcher) watcher->finished(replay);
  index_plain_windows();
}

void Geomorph::index_plain_windows() {
  constexpr double inf = std::numeric_limits<double>::infinity();
  plain_.assign(insertion_.size(), {-inf, inf});
  for (std::size_t v = 0; v < plain_.size(); ++v) {
    if (const SurfaceAnchor* in = insertion_anchor(static_cast<int>(v))) plain_[v][0] = in->end;
    // t <= begin is t < the next double above begin.
    if (const SurfaceAnchor* out = removal_anchor(static_cast<int>(v)))
      plain_[v][1] = out->end <= out->begin ? out->end : std::nextafter(out->begin, inf);
  }
}

Geomorph Geomorph::with_overlay_removed(const MorphProblem& problem, const OperationLog& log,
                                        const std::vector<char>& overlay_removed) const {
  // Only the removal anchors of the overlay-removed vertices differ from this one's, and they
  // need no replay: the hole triangulation is the log's own. A vertex's anchor is its last VRO
  // whose hole holds it, as in the constructor.
  Geomorph out = *this;
  std::vector<Point2> domain;
  domain.reserve(problem.vertices.size());
  for (const MorphVertex& v : problem.vertices) domain.push_back(v.domain);
  std::vector<std::optional<std::pair<double, Face>>> last(overlay_removed.size());
  for (std::size_t i = 0; i < log.size(); ++i) {
    const OperationLog::Entry& e = log.entry(i);
    if (e.kind != OperationKind::vro || e.vertex < 0 ||
        e.vertex >= static_cast<int>(overlay_removed.size()) || !overlay_removed[e.vertex])
      continue;
    if (const auto face = face_holding(domain, log.added(i), domain[e.vertex]))
      last[e.vertex] = std::pair{e.time, *face};
  }
  for (std::size_t v = 0; v < last.size(); ++v) {
    if (!last[v] || removal_[v] < 0) continue;
    const auto& [time, f] = *last[v];
    SurfaceAnchor& anchor = out.anchors_[removal_[v]];
    anchor = {static_cast<std::uint32_t>(out.terms_.size()), 0, time, time};
    const auto b = barycentric_weights(domain[f[0]], domain[f[1]], domain[f[2]], domain[v]);
    for (int k = 0; k < 3; ++k)
      if (b[k] != 0.0) {
        out.terms_.push_back({f[k], b[k]});
        ++anchor.term_count;
      }
  }
  out.index_plain_windows();
  return out;
}

namespace {

/// The vertices whose removal an overlay glide smooths (Geomorph's `overlay_removed`).
std::vector<char> overlay_removed_vertices(const MorphProblem& problem,
                                           const OverlayGlides& overlays) {
  std::vector<char> removed(problem.vertices.size(), 0);
  for (const OverlayPoint& q : overlays.points)
    if (q.vertex >= 0 && q.old_terms == 1 && overlays.terms[q.first_term].vertex == q.vertex)
      removed[q.vertex] = 1;
  return removed;
}

/// The surface's geomorph around given overlay glides: per patch (in parallel, largest first)
/// `glides(i, patch, overlay_removed)`, the vertex glides without the vertices the patch's
/// overlays take over (none for a patch without overlays).
template <class PatchGlides>
SurfaceGeomorph glides_beside_overlays(const SurfaceMorph& morph, const GeomorphOptions& options,
                                       std::vector<OverlayGlides> overlays, int threads,
                                       const PatchGlides& glides) {
  SurfaceGeomorph out;
  out.options = options;
  out.overlays = std::move(overlays);
  out.patches.resize(morph.patches.size());
  parallel_for_largest_first(patch_sizes(morph), threads, [&](std::size_t i) {
    const PatchMorph& p = morph.patches[i];
    std::vector<char> overlay_removed;
    if (i < out.overlays.size())
      overlay_removed = overlay_removed_vertices(p.problem, out.overlays[i]);
    out.patches[i] = glides(i, p, overlay_removed);
  });
  return out;
}

}  // namespace

SurfaceGeomorph compute_geomorphs(const SurfaceMorph& morph, GeomorphOptions options, int threads) {
  if (!(options.overlays && options.window > 0.0))
    return compute_geomorphs(morph, options, {}, threads);
  std::vector<OverlayGlides> overlays(morph.patches.size());
  std::vector<OverlayGlideStats> stats(morph.patches.size());
  std::vector<Geomorph> plain(morph.patches.size());  // the vertex glides without overlays
  const double least = overlay_jump_floor(morph, options.overlay_min_jump);
  parallel_for_largest_first(patch_sizes(morph), threads, [&](std::size_t i) {
    const PatchMorph& p = morph.patches[i];
    // Each group's jump with the vertex glides it would otherwise have; the groups that
    // limit_overlay_glides would drop for it are skipped before their overlay is built.
    plain[i] = Geomorph(p.problem, p.transformation.log, options);
    const OverlayJumpFilter filter{&plain[i], least};
    overlays[i] =
        compute_overlay_glides(p.problem, p.transformation.log, options.window, &stats[i], &filter);
    measure_overlay_jumps(p.problem, plain[i], overlays[i]);
  });
  const OverlayGlideLimits limits =
      limit_overlay_glides(morph, overlays, options.overlay_min_jump, options.overlay_min_window);
  // The final glides from the plain ones (no second replay of the logs; the same glides as
  // Geomorph(problem, log, options, overlay_removed), test Geomorph.DerivedGlidesAreBuiltOnes).
  SurfaceGeomorph out = glides_beside_overlays(
      morph, options, std::move(overlays), threads,
      [&](std::size_t i, const PatchMorph& p, const std::vector<char>& overlay_removed) {
        return plain[i].with_overlay_removed(p.problem, p.transformation.log, overlay_removed);
      });
  for (const OverlayGlides& o : out.overlays)
    out.overlay_stats.glides += static_cast<long long>(o.glides.size());
  for (const OverlayGlideStats& s : stats) {
    out.overlay_stats.groups += s.groups;
    out.overlay_stats.side_groups += s.side_groups;
    out.overlay_stats.failed += s.failed;
    out.overlay_stats.empty_window += s.empty_window;
  }
  out.overlays_dropped = limits.dropped;
  out.overlays_shortened = limits.shortened;
  out.overlays_stepped = limits.stepped;
  // A stepped group is one glide of the edit (its steps are glides of the morph file).
  out.overlay_stats.glides -= limits.step_glides - limits.stepped;
  return out;
}

SurfaceGeomorph compute_geomorphs(const SurfaceMorph& morph, GeomorphOptions options,
                                  std::vector<OverlayGlides> overlays,
                                  const std::vector<Geomorph>& plain, int threads) {
  return glides_beside_overlays(
      morph, options, std::move(overlays), threads,
      [&](std::size_t i, const PatchMorph& p, const std::vector<char>& overlay_removed) {
        return plain[i].with_overlay_removed(p.problem, p.transformation.log, overlay_removed);
      });
}

SurfaceGeomorph compute_geomorphs(const SurfaceMorph& morph, GeomorphOptions options,
                                  std::vector<OverlayGlides> overlays, int threads) {
  return glides_beside_overlays(
      morph, options, std::move(overlays), threads,
      [&](std::size_t, const PatchMorph& p, const std::vector<char>& overlay_removed) {
        return Geomorph(p.problem, p.transformation.log, options, overlay_removed);
      });
}

MotionAt::MotionAt(const MorphProblem& problem, const Geomorph* geomorph, double t)
    : problem_(problem),
      geomorph_(geomorph && !geomorph->empty() ? geomorph : nullptr),
      t_(t),
      motion_(problem.motion_frame(t)),
      shapes_(vertex_shapes(problem)) {
  if (geomorph_) memo_.resize(problem.vertices.size());
}

void MotionAt::reset(double t, const Vec3* shaped) {
  t_ = t;
  motion_ = problem_.motion_frame(t);
  motion_.shaped = shaped;
  if (++epoch_ == 0) {  // (after 2^32 resets: start the epochs over)
    for (Memo& m : memo_) m.epoch = 0;
    epoch_ = 1;
  }
}

MotionAt::Memo& MotionAt::memo(int v) {
  Memo& m = memo_[v];
  if (m.epoch != epoch_) m = Memo{epoch_, 0, false, Vec3::Zero()};
  return m;
}

Vec3 MotionAt::position(int v) {
  if (!geomorph_) return problem_.position_at(v, motion_, shapes_);
  // Most vertices are outside their glides' windows at t: their position is the plain
  // trajectory, which evaluate() returns without touching another vertex and the memo would
  // only repeat (below the depth bound, where the memo path returns exactly that value too).
  if (depth_ < kMaxGlideDepth && on_plain_trajectory(v))
    return problem_.position_at(v, motion_, shapes_);
  Memo& m = memo(v);
  if (m.state == 2) return m.value;
  if (m.state == 1 || depth_ >= kMaxGlideDepth) {
    // A cycle (v glides onto a surface through a vertex that glides onto one through v), or a
    // chain too deep for the stack: use the last guess and solve by repeated passes below.
    cycle_ = true;
    return m.has_value ? m.value : problem_.position_at(v, motion_, shapes_);
  }
  if (depth_ > 0) return resolve(v);
  // The glides are linear in each other with weights below 1, so passes that start from the
  // previous pass's values converge fast; each pass evaluates the same vertices in the same
  // order, so the result is deterministic.
  for (int pass = 0;; ++pass) {
    cycle_ = false;
    touched_.clear();
    const Vec3 value = resolve(v);
    if (!cycle_ || pass + 1 == kCyclePasses) return value;
    for (int u : touched_) memo(u).state = 0;
  }
}

bool MotionAt::on_plain_trajectory(int v) const {
  // The cases in which evaluate(v, false) returns problem_.position_at(v, motion_, shapes_)
  // unchanged: t at or after the insertion glide's end, before the removal glide (t <= its
  // begin, or t < its end when its window is empty).
  return geomorph_->on_plain_trajectory(v, t_);
}

Vec3 MotionAt::resolve(int v) {
  memo(v).state = 1;
  touched_.push_back(v);
  ++depth_;
  const Vec3 value = evaluate(v, false);
  --depth_;
  Memo& m = memo(v);
  m.state = 2;
  m.value = value;
  m.has_value = true;
  return value;
}

Vec3 MotionAt::position_before_removal(int v) { return evaluate(v, true); }

Vec3 MotionAt::anchor_point(const Geomorph& anchors, const SurfaceAnchor& anchor) {
  Vec3 p = Vec3::Zero();
  for (const AnchorTerm& term : anchors.terms(anchor)) p += term.weight * position(term.vertex);
  return p;
}

Vec3 MotionAt::evaluate(int v, bool removal_complete) {
  Vec3 p = problem_.position_at(v, motion_, shapes_);
  if (!geomorph_) return p;
  // Outside its lifetime a vertex is taken to sit on the surface it will split or has left:
  // a glide toward a surface that holds a vertex not inserted yet (or removed already) is then
  // continuous when that vertex appears (or goes).
  const SurfaceAnchor* in = geomorph_->insertion_anchor(v);
  const SurfaceAnchor* out = geomorph_->removal_anchor(v);
  if (in && t_ < in->begin) return anchor_point(*geomorph_, *in);
  if (out && t_ >= out->end && !removal_complete) return anchor_point(*geomorph_, *out);
  if (in && t_ < in->end) {
    const double on_own = smoothstep((t_ - in->begin) / (in->end - in->begin));
    p += (1.0 - on_own) * (anchor_point(*geomorph_, *in) - p);
  }
  if (out && out->end > out->begin) {
    double on_surface = 0.0;
    if (removal_complete)
      on_surface = 1.0;
    else if (t_ > out->begin)
      on_surface = smoothstep((t_ - out->begin) / (out->end - out->begin));
    if (on_surface > 0.0) p += on_surface * (anchor_point(*geomorph_, *out) - p);
  }
  return p;
}

}  // namespace metamorph
