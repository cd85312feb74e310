// Geomorphs and the popping measure (beyond the paper): inserted vertices start on the surface
// they split, removed ones end on the surface their hole leaves, the end frames stay exact, the
// frames depend on t alone and on no thread count, and the measured popping goes down.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <ranges>
#include <span>
#include <tuple>
#include <vector>

#include "core/errors.h"
#include "frames/frame_sequence.h"
#include "frames/geomorph.h"
#include "frames/morph_replay_check.h"
#include "frames/overlay_glide.h"
#include "frames/popping.h"
#include "frames/triangle_quality.h"
#include "mesh/generate.h"
#include "support.h"
#include "transform/operation_log.h"
#include "transform/triangulation.h"

namespace metamorph {
namespace {

using testing::closed;
using testing::ClosedRun;

std::vector<double> regular_times(int frames) {
  std::vector<double> times;
  for (int i = 0; i <= frames; ++i) times.push_back(i == frames ? 1.0 : double(i) / frames);
  return times;
}

/// An anchor's window and terms, comparable (none: empty).
std::vector<double> anchor_of(const Geomorph& g, const SurfaceAnchor* a) {
  if (!a) return {};
  std::vector<double> out{a->begin, a->end};
  for (const AnchorTerm& t : g.terms(*a)) {
    out.push_back(t.vertex);
    out.push_back(t.weight);
  }
  return out;
}

ClosedRun generated_closed_run() {
  return testing::run_closed_pipeline(closed(900, 31, ClosedShape::blobby, "s"),
                                      closed(700, 32, ClosedShape::ellipsoid, "t"), std::nullopt,
                                      priority_control_preset("ease"), CheckLevel::none);
}

TEST(Geomorph, DiskFramesKeepEveryInvariant) {
  const testing::PipelineRun run =
      testing::run_pipeline(make_input_mesh(make_random_disk(500, 11), "s"),
                            make_input_mesh(make_random_disk(350, 12), "t"), std::nullopt,
                            priority_control_preset("ease"), CheckLevel::none);
  const Geomorph glides(run.problem(), run.transformation().log);
  EXPECT_FALSE(glides.empty());
  testing::expect_morph_invariants(run, 12, &glides);
}

TEST(Geomorph, ClosedFramesKeepEveryInvariant) {
  const ClosedRun run = generated_closed_run();
  const SurfaceGeomorph glides = compute_geomorphs(run.morph);
  testing::expect_closed_morph_invariants(run, 12, {.geomorph = &glides});
}

TEST(Geomorph, InsertedVerticesStartOnTheSurfaceAndPoppingGoesDown) {
  const ClosedRun run = generated_closed_run();
  const SurfaceGeomorph glides = compute_geomorphs(run.morph);
  const std::vector<double> times = regular_times(50);
  const PoppingReport plain = measure_popping(run.morph, glides, false, times);
  const PoppingReport smooth = measure_popping(run.morph, glides, true, times);
  ASSERT_EQ(plain.operations, smooth.operations);
  EXPECT_GT(plain.operations, 1000);
  EXPECT_GT(plain.max_vso, 1e-4) << "the plain trajectories should pop at VSOs";
  // A VSO's group holds the swaps refining around it, which may pop (below the overlay
  // glides' threshold); that the vertex itself starts on the surface it splits is
  // PositionsAreContinuousAcrossAnInsertion.
  EXPECT_LT(smooth.max_vso, 0.5 * plain.max_vso) << "inserted vertices glide";
  EXPECT_LT(smooth.mean, plain.mean);
  EXPECT_LT(smooth.p90, plain.p90);
  EXPECT_LE(smooth.max_vro, plain.max_vro * 1.1);
  EXPECT_EQ(smooth.max_swap, smooth.max_swap);  // (not NaN)
  ASSERT_EQ(smooth.per_frame.size(), times.size());
  EXPECT_EQ(smooth.per_frame.front(), 0.0) << "nothing happens at or before t = 0";
}

TEST(Geomorph, PositionsAreContinuousAcrossAnInsertion) {
  const ClosedRun run = generated_closed_run();
  const SurfaceGeomorph glides = compute_geomorphs(run.morph);
  // Every VSO of the largest patch: the vertex a moment after its stamp is where the host
  // triangle's surface was a moment before (up to the motion in that moment).
  std::size_t largest = 0;
  for (std::size_t i = 0; i < run.morph.patches.size(); ++i)
    if (run.morph.patches[i].problem.vertices.size() >
        run.morph.patches[largest].problem.vertices.size())
      largest = i;
  const PatchMorph& patch = run.morph.patches[largest];
  const Geomorph& g = glides.patches[largest];
  int checked = 0;
  for (std::size_t i = 0; i < patch.transformation.log.size(); ++i) {
    const OperationLog::Entry& e = patch.transformation.log.entry(i);
    if (e.kind != OperationKind::vso || e.time >= 0.99) continue;
    const SurfaceAnchor* anchor = g.insertion_anchor(e.vertex);
    ASSERT_NE(anchor, nullptr);
    // (A host inserted at the same stamp did not exist a moment before.)
    bool hosts_existed = true;
    for (const AnchorTerm& term : g.terms(*anchor))
      if (const SurfaceAnchor* h = g.insertion_anchor(term.vertex); h && h->begin >= e.time)
        hosts_existed = false;
    if (!hosts_existed) continue;
    MotionAt at(patch.problem, &g, e.time);
    MotionAt before(patch.problem, &g, e.time - 1e-9);
    const Vec3 surface_before = before.anchor_point(g, *anchor);
    EXPECT_LT((at.position(e.vertex) - surface_before).norm(), 1e-6);
    ++checked;
  }
  EXPECT_GT(checked, 10);
}

TEST(Geomorph, FramesAreTheSameForAnyThreadCount) {
  const ClosedRun run = generated_closed_run();
  const SurfaceGeomorph one = compute_geomorphs(run.morph, {}, 1);
  const SurfaceGeomorph two = compute_geomorphs(run.morph, {}, 2);
  const std::vector<double> times = regular_times(8);
  std::vector<TriangleMesh> a(times.size()), b(times.size());
  for_each_frame(run.morph, times, {.geomorph = &one}, 1,
                 [&](std::size_t k, Frame&& f) { a[k] = std::move(f.mesh); });
  for_each_frame(run.morph, times, {.geomorph = &two}, 2,
                 [&](std::size_t k, Frame&& f) { b[k] = std::move(f.mesh); });
  for (std::size_t k = 0; k < times.size(); ++k) {
    EXPECT_EQ(a[k].positions, b[k].positions) << "t=" << times[k];
    EXPECT_EQ(a[k].faces, b[k].faces) << "t=" << times[k];
  }
  // And geomorphs do change the in-between frames (they are not a no-op).
  SurfaceFrameBuilder plain(run.morph);
  EXPECT_NE(plain.frame_at(times[4]).mesh.positions, a[4].positions);
}

// The overlay glides skip, before building their overlay, the groups whose jump is below the
// keep threshold (OverlayJumpFilter): the kept glides must be those of building every group,
// measuring every jump and limiting afterwards.
TEST(Geomorph, OverlayJumpFilterKeepsTheSameGlides) {
  const ClosedRun run = generated_closed_run();
  GeomorphOptions options;
  options.overlay_min_jump = 0.0005;  // (a low threshold: glides kept and skipped)
  const SurfaceGeomorph filtered = compute_geomorphs(run.morph, options, 1);
  std::vector<OverlayGlides> every(run.morph.patches.size());
  long long built = 0;
  for (std::size_t i = 0; i < every.size(); ++i) {
    const PatchMorph& p = run.morph.patches[i];
    every[i] = compute_overlay_glides(p.problem, p.transformation.log, options.window);
    measure_overlay_jumps(p.problem, Geomorph(p.problem, p.transformation.log, options), every[i]);
    built += static_cast<long long>(every[i].glides.size());
  }
  limit_overlay_glides(run.morph, every, options.overlay_min_jump, options.overlay_min_window);
  long long kept = 0;
  ASSERT_EQ(filtered.overlays.size(), every.size());
  for (std::size_t i = 0; i < every.size(); ++i) {
    const OverlayGlides &a = filtered.overlays[i], &b = every[i];
    kept += static_cast<long long>(b.glides.size());
    ASSERT_EQ(a.glides.size(), b.glides.size()) << "patch " << i;
    for (std::size_t g = 0; g < a.glides.size(); ++g) {
      EXPECT_EQ(a.glides[g].begin, b.glides[g].begin);
      EXPECT_EQ(a.glides[g].end, b.glides[g].end);
    }
    EXPECT_EQ(a.old_triangles, b.old_triangles);
    EXPECT_EQ(a.faces, b.faces);
    ASSERT_EQ(a.terms.size(), b.terms.size());
    for (std::size_t k = 0; k < a.terms.size(); ++k) {
      EXPECT_EQ(a.terms[k].vertex, b.terms[k].vertex);
      EXPECT_EQ(a.terms[k].weight, b.terms[k].weight);
    }
  }
  EXPECT_GT(kept, 0);
  EXPECT_LT(kept, built);  // the threshold dropped some: the filter had groups to skip
}

/// The directed edges of `faces` that no other face holds reversed, sorted; `manifold` false
/// when a directed edge is held twice.
std::vector<std::array<int, 2>> open_edges(std::span<const Face> faces, bool& manifold) {
  std::vector<std::array<int, 2>> edges, open;
  for (const Face& f : faces)
    for (int k = 0; k < 3; ++k) edges.push_back({f[k], f[(k + 1) % 3]});
  std::sort(edges.begin(), edges.end());
  manifold = std::adjacent_find(edges.begin(), edges.end()) == edges.end();
  for (const auto& e : edges)
    if (!std::binary_search(edges.begin(), edges.end(), std::array<int, 2>{e[1], e[0]}))
      open.push_back(e);
  return open;
}

/// A group whose old edges (a, b1) and (a, b2) are one side-grid step apart at their far end,
/// both crossed by the new edge (d, e) at `offset` from a: pentagon a, d, b1, b2, e triangulated
/// as the fan from a (old) and the fan from d (new), swapped at t = 0.5.
OverlayGlides crowded_group_glides(double offset, OverlayGlideStats& stats) {
  const double h = 1.0 / 274877906944.0;  // 2^-38, one step of the side grid
  const std::vector<Point2> domain = {{0.5, 0.5},
                                      {0.5 + offset, -0.5},
                                      {1.5, 0.5},
                                      {1.5, 0.5 + h},
                                      {0.5 + offset, 1.5}};  // a, d, b1, b2, e
  MorphProblem problem;
  for (const Point2& p : domain) {
    MorphVertex v;
    v.domain = p;
    v.source = v.target = Vec3(p.x, p.y, 0.0);
    problem.vertices.push_back(v);
  }
  problem.source_vertex_count = problem.target_vertex_count = problem.matched_vertices = 5;
  problem.source_faces = {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}};
  problem.target_faces = {{1, 2, 3}, {1, 3, 4}, {1, 4, 0}};
  OperationLog log;
  const std::vector<int> removed = {0, 1, 2};
  log.append(0.5, OperationKind::eso_first_pass, -1, removed, problem.target_faces);
  return compute_overlay_glides(problem, log, 0.1, &stats);
}

// Crossings of distinct edges can round to one double point when the edges are nearly parallel
// (crowded patch sides); an overlay triangulated on the rounded points then has holes (cracks
// in the frames). A group whose overlay is not a clean disk with the region's boundary gets no
// glide.
TEST(Geomorph, OverlayGlidesAreCleanDisksOrNone) {
  for (const double offset : {1.0 / 1024.0, 1.0 / 1048576.0}) {
    SCOPED_TRACE(offset);
    OverlayGlideStats stats;
    const OverlayGlides glides = crowded_group_glides(offset, stats);
    EXPECT_EQ(stats.groups, 1);
    EXPECT_EQ(stats.glides + stats.failed, 1);
    if (offset > 1e-4) {
      EXPECT_EQ(stats.glides, 1) << "distinct crossings: a glide";
    }
    if (glides.empty()) continue;
    bool manifold = false;
    const auto open = open_edges(glides.faces_of(glides.glides[0]), manifold);
    EXPECT_TRUE(manifold);
    const std::vector<std::array<int, 2>> pentagon = {{0, 1}, {1, 2}, {2, 3}, {3, 4}, {4, 0}};
    EXPECT_EQ(open, pentagon) << "the overlay's boundary is the region's";
  }
}

/// The triangles of `x` whose three corners (rounded to `grid`) are no triangle of `y`: what
/// changed between two frames a moment apart.
std::vector<Face> changed_faces(const TriangleMesh& x, const TriangleMesh& y, double grid) {
  using Key = std::array<long long, 9>;
  auto key = [&](const TriangleMesh& m, const Face& f) {
    std::array<std::array<long long, 3>, 3> c;
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) c[i][k] = std::llround(m.positions[f[i]][k] / grid);
    std::sort(c.begin(), c.end());
    return Key{c[0][0], c[0][1], c[0][2], c[1][0], c[1][1], c[1][2], c[2][0], c[2][1], c[2][2]};
  };
  std::vector<Key> in_y;
  for (const Face& f : y.faces) in_y.push_back(key(y, f));
  std::sort(in_y.begin(), in_y.end());
  std::vector<Face> out;
  for (const Face& f : x.faces)
    if (!std::binary_search(in_y.begin(), in_y.end(), key(x, f))) out.push_back(f);
  return out;
}

/// The largest distance from points spread over the changed triangles of `x` (a barycentric
/// grid, 66 points each) to the surface of `y`, and back.
double changed_hausdorff(const TriangleMesh& x, const TriangleMesh& y, double grid) {
  auto one_sided = [&](const TriangleMesh& from, const TriangleMesh& to) {
    double worst = 0.0;
    for (const Face& f : changed_faces(from, to, grid))
      for (int i = 0; i <= 10; ++i)
        for (int j = 0; i + j <= 10; ++j) {
          const Vec3 p = (i * from.positions[f[0]] + j * from.positions[f[1]] +
                          (10 - i - j) * from.positions[f[2]]) /
                         10.0;
          double best = std::numeric_limits<double>::infinity();
          for (const Face& g : to.faces)
            best =
                std::min(best, testing::point_triangle_distance(
                                   p, to.positions[g[0]], to.positions[g[1]], to.positions[g[2]]));
          worst = std::max(worst, best);
        }
    return worst;
  };
  return std::max(one_sided(x, y), one_sided(y, x));
}

// The popping measure takes the operations of one stamp that edit connected triangles
// together (a frame never shows the state between them). Its jump at a stamp bounds how far
// any vertex of the frame just before is from the frame at the stamp, and back (the frames
// themselves, no second pass, are the reference: points spread over the triangles that
// change, their distance to the other frame's surface); the six largest stamps are checked.
TEST(Geomorph, PoppingBoundsTheJumpBetweenTheFramesAroundAStamp) {
  const ClosedRun run = generated_closed_run();
  GeomorphOptions options;
  options.overlays = false;  // every swap pops: many stamps with a jump to check
  const SurfaceGeomorph glides = compute_geomorphs(run.morph, options, 1);
  std::vector<double> stamps;
  for (const PatchMorph& p : run.morph.patches)
    for (std::size_t i = 0; i < p.transformation.log.size(); ++i)
      if (const double t = p.transformation.log.entry(i).time; t > 0.01 && t < 0.99)
        stamps.push_back(t);
  std::sort(stamps.begin(), stamps.end());
  stamps.erase(std::unique(stamps.begin(), stamps.end()), stamps.end());
  // The jump of each stamp alone: per_frame of the times {s - eps, s}.
  const double eps = 1e-9;
  std::vector<double> times;
  for (double s : stamps) times.push_back(s - eps), times.push_back(s);
  const PoppingReport report = measure_popping(run.morph, glides, true, times);
  std::vector<std::size_t> order(stamps.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return report.per_frame[2 * a + 1] > report.per_frame[2 * b + 1];
  });
  ASSERT_GT(order.size(), 6u);
  SurfaceFrameBuilder frames(
      run.morph, {.second_pass = false, .flat_overlay_swaps = false, .geomorph = &glides});
  double largest_seen = 0.0;
  for (std::size_t k = 0; k < 6; ++k) {
    const double s = stamps[order[k]];
    const double jump = report.per_frame[2 * order[k] + 1] * report.diagonal;
    const TriangleMesh before = frames.frame_at(s - eps).mesh;
    const TriangleMesh after = frames.frame_at(s).mesh;
    const double seen = changed_hausdorff(before, after, 1e-6 * report.diagonal);
    EXPECT_LE(seen, jump + 1e-6 * report.diagonal) << "t=" << s;
    largest_seen = std::max(largest_seen, seen / jump);
  }
  // (A nearest-point distance is at most the jump at one domain point, and less where the
  // surface slides along itself; a measure 3 times too large fails here.)
  EXPECT_GT(largest_seen, 0.3) << "the frames show a jump of the measured size somewhere";
}

/// A made-up morph for limit_overlay_glides: 10 vertices (m + n - k = 10), four of them
/// removed at 0.5, and one patch of glides with the given windows and extra vertices.
SurfaceMorph ten_vertex_morph() {
  SurfaceMorph morph;
  morph.vertices.resize(10);
  for (int v = 0; v < 10; ++v) {
    MorphVertex& x = morph.vertices[v];
    x.source_index = v;
    x.source = x.target = Vec3(v, 0, 0);
    if (v < 4)
      x.removal = 0.5;
    else
      x.target_index = v - 4;
  }
  morph.source_vertex_count = 10;
  morph.target_vertex_count = 6;
  morph.matched_vertices = 6;
  return morph;
}

OverlayGlides made_up_glides(const std::vector<std::array<double, 2>>& windows, int extra) {
  OverlayGlides o;
  for (const auto& [begin, end] : windows) {
    o.glides.push_back({.begin = begin, .end = end});
    o.jumps.push_back(1.0);
    o.extra_vertices.push_back(extra);
    o.side_vertex.push_back(-1);
  }
  return o;
}

TEST(Geomorph, OverlayGlidesShortenTheirWindowToFitTheVertexBound) {
  const SurfaceMorph morph = ten_vertex_morph();
  // All 10 vertices until 0.5, then 6: a glide with 3 extra vertices fits only after 0.5.
  std::vector<OverlayGlides> patches{
      made_up_glides({{0.45, 0.505}, {0.45, 0.55}, {0.55, 0.65}}, 3)};
  const OverlayGlideLimits limits = limit_overlay_glides(morph, patches, 0.0, 0.01);
  EXPECT_EQ(limits.shortened, 1);
  EXPECT_EQ(limits.dropped, 1) << "(0.5, 0.505) is shorter than the shortest window";
  ASSERT_EQ(patches[0].glides.size(), 2u);
  EXPECT_EQ(patches[0].glides[0].begin, 0.5) << "begins where the count allows it";
  EXPECT_EQ(patches[0].glides[0].end, 0.55);
  EXPECT_EQ(patches[0].glides[1].begin, 0.55) << "a window that fits stays whole";
  // Three glides of 2 extra vertices over (0.5, 0.6), 6 vertices there: two fit, whole.
  std::vector<OverlayGlides> crowded{made_up_glides({{0.5, 0.6}, {0.5, 0.6}, {0.5, 0.6}}, 2)};
  const OverlayGlideLimits c = limit_overlay_glides(morph, crowded, 0.0, 0.01);
  EXPECT_EQ(c.dropped, 1) << "6 + 2 + 2 <= 10 < 6 + 2 + 2 + 2";
  EXPECT_EQ(c.shortened, 0);
  ASSERT_EQ(crowded[0].glides.size(), 2u);
  EXPECT_EQ(crowded[0].glides[1].begin, 0.5);
}

TEST(Geomorph, StepWindowsHoldEachTimeOnce) {
  // Every double t of (begin, end) lies in exactly one step's open window, the boundaries and
  // their neighbours included (counted by brute force over the steps).
  for (const auto& [begin, end, count] :
       {std::tuple{0.5, 0.6, 2}, std::tuple{0.988805, 0.998805, 19}, std::tuple{0.0, 1.0, 7}}) {
    std::vector<double> times{std::nextafter(begin, 2.0), std::nextafter(end, -1.0)};
    for (int k = 0; k < count; ++k) {
      const auto [b, e] = step_window(begin, end, k, count);
      EXPECT_LT(b, e);
      for (double t : {b, e, std::nextafter(e, -1.0), std::nextafter(e, 2.0), 0.5 * (b + e)})
        if (t > begin && t < end) times.push_back(t);
    }
    EXPECT_EQ(step_window(begin, end, 0, count)[0], begin);
    EXPECT_EQ(step_window(begin, end, count - 1, count)[1], end);
    for (double t : times) {
      int holding = 0;
      for (int k = 0; k < count; ++k) {
        const auto [b, e] = step_window(begin, end, k, count);
        holding += b < t && t < e;
      }
      EXPECT_EQ(holding, 1) << "t=" << t;
    }
  }
}

TEST(Geomorph, GroupsGlideInStepsWhereTheirWholeGlideDoesNotFit) {
  const SurfaceMorph morph = ten_vertex_morph();
  // Three groups over (0.5, 0.6), 3 extra vertices each, or 2 steps of 1: 6 vertices there and
  // a bound of 10, so one whole glide and two stepped ones would not fit (6 + 3 + 1 + 1 = 11)
  // but three stepped ones do (9).
  auto stepped_group = [](OverlayGlides& o) {
    for (int k = 0; k < 3; ++k) {
      o.glides.push_back({.begin = 0.45, .end = 0.6});
      o.jumps.push_back(1.0);
      o.extra_vertices.push_back(k == 0 ? 3 : 1);
      o.side_vertex.push_back(-1);
      o.steps.push_back(k == 0 ? 2 : -1);
    }
  };
  std::vector<OverlayGlides> crowded(1);
  for (int g = 0; g < 3; ++g) stepped_group(crowded[0]);
  const OverlayGlideLimits c = limit_overlay_glides(morph, crowded, 0.0, 0.01);
  EXPECT_EQ(c.dropped, 0);
  EXPECT_EQ(c.stepped, 3);
  EXPECT_EQ(c.step_glides, 6);
  ASSERT_EQ(crowded[0].glides.size(), 6u);
  EXPECT_TRUE(crowded[0].steps.empty());
  // In stamp (end) order: the three first steps (0.5, 0.55), then the three second ones.
  for (int k = 0; k < 6; ++k) {
    const auto [b, e] = step_window(0.5, 0.6, k / 3, 2);
    EXPECT_EQ(crowded[0].glides[k].begin, b) << k;
    EXPECT_EQ(crowded[0].glides[k].end, e) << k;
  }
  // One such group alone fits whole (6 + 3): its steps are not used.
  std::vector<OverlayGlides> alone(1);
  stepped_group(alone[0]);
  const OverlayGlideLimits a = limit_overlay_glides(morph, alone, 0.0, 0.01);
  EXPECT_EQ(a.stepped, 0);
  ASSERT_EQ(alone[0].glides.size(), 1u);
  EXPECT_EQ(alone[0].glides[0].begin, 0.5);
  EXPECT_EQ(alone[0].glides[0].end, 0.6);
}

/// Whether `mesh` is a closed 2-manifold: every directed edge once, and its reverse once.
bool closed_manifold(const TriangleMesh& mesh) {
  std::vector<std::array<int, 2>> directed;
  for (const Face& f : mesh.faces)
    for (int i = 0; i < 3; ++i) directed.push_back({f[i], f[(i + 1) % 3]});
  std::sort(directed.begin(), directed.end());
  if (std::adjacent_find(directed.begin(), directed.end()) != directed.end()) return false;
  for (const auto& [a, b] : directed)
    if (!std::binary_search(directed.begin(), directed.end(), std::array<int, 2>{b, a}))
      return false;
  return true;
}

// Under a bound that leaves room for a few crossings only, the swap chains glide one swap at
// a time. The frames are the reference: at each step's end (the largest double below it, in
// that step, against the end itself, in the next) they are the same surface, they stay clean
// closed manifolds within the bound, and at the stamp of a stepped group the frames an instant
// apart differ by no more than the popping measure's unglided jump there.
TEST(Geomorph, SwapChainsGlideInStepsUnderATightBound) {
  const ClosedRun run = generated_closed_run();
  const GeomorphOptions options;
  std::vector<OverlayGlides> overlays(run.morph.patches.size());
  for (std::size_t i = 0; i < overlays.size(); ++i) {
    const PatchMorph& p = run.morph.patches[i];
    overlays[i] = compute_overlay_glides(p.problem, p.transformation.log, options.window);
    measure_overlay_jumps(p.problem, Geomorph(p.problem, p.transformation.log, options),
                          overlays[i]);
  }
  // The most vertices any time holds without glides, plus 3: the bound of `tight`.
  std::vector<std::pair<double, int>> events;
  for (const MorphVertex& v : run.morph.vertices) {
    events.push_back({v.insertion > 0.0 ? v.insertion : 0.0, 1});
    if (v.removal < 1.0) events.push_back({v.removal, -1});
  }
  std::sort(events.begin(), events.end());
  long long count = 0, most = 0;
  for (std::size_t k = 0; k < events.size(); ++k) {
    count += events[k].second;
    if (k + 1 == events.size() || events[k + 1].first != events[k].first)
      most = std::max(most, count);
  }
  SurfaceMorph tight = run.morph;
  const long long bound = most + 3;
  tight.matched_vertices = static_cast<int>(
      std::max<long long>(tight.source_vertex_count + tight.target_vertex_count - bound,
                          static_cast<long long>(tight.source_mesh->positions.size() +
                                                 tight.target_mesh->positions.size()) -
                              bound));
  const OverlayGlideLimits limits =
      limit_overlay_glides(tight, overlays, options.overlay_min_jump, options.overlay_min_window);
  ASSERT_GT(limits.stepped, 0);
  const SurfaceGeomorph glides = compute_geomorphs(run.morph, options, overlays, 1);
  SurfaceFrameBuilder frames(run.morph, {.geomorph = &glides});
  SurfaceFrameBuilder plain_frames(
      run.morph, {.second_pass = false, .flat_overlay_swaps = false, .geomorph = &glides});
  const double diagonal = end_shapes_diagonal(run.morph);
  int boundaries = 0, stamps = 0;
  for (std::size_t i = 0; i < overlays.size() && boundaries < 12; ++i) {
    const OperationLog& log = run.morph.patches[i].transformation.log;
    std::vector<double> stamp_times;
    for (std::size_t k = 0; k < log.size(); ++k) stamp_times.push_back(log.entry(k).time);
    for (const OverlayGlide& g : overlays[i].glides) {
      const bool step_end = !std::binary_search(stamp_times.begin(), stamp_times.end(), g.end);
      if (!step_end) continue;
      const double e = g.end, before = std::nextafter(e, -1.0);
      const TriangleMesh a = plain_frames.frame_at(before).mesh, b = plain_frames.frame_at(e).mesh;
      EXPECT_LE(changed_hausdorff(a, b, 1e-9 * diagonal), 1e-7 * diagonal) << "t=" << e;
      for (double t : {before, e, 0.5 * (g.begin + g.end)}) {
        const TriangleMesh m = frames.frame_at(t).mesh;
        EXPECT_TRUE(closed_manifold(m)) << "t=" << t;
        EXPECT_LE(static_cast<long long>(m.positions.size()), bound) << "t=" << t;
      }
      ++boundaries;
    }
    // The stamps that end a group's last step: no jump beyond the unglided groups' there.
    for (std::size_t k = 1; k < overlays[i].glides.size() && stamps < 4; ++k) {
      const OverlayGlide& g = overlays[i].glides[k];
      if (!std::binary_search(stamp_times.begin(), stamp_times.end(), g.end)) continue;
      const auto old = overlays[i].old_of(g);
      bool last_step = false;
      for (const OverlayGlide& h : overlays[i].glides)
        last_step = last_step || (h.end < g.end && h.end > g.begin &&
                                  std::ranges::equal(overlays[i].old_of(h), old));
      if (!last_step) continue;
      const double before = std::nextafter(g.end, -1.0);
      const PoppingReport report = measure_popping(run.morph, glides, true, {before, g.end});
      const double seen = changed_hausdorff(plain_frames.frame_at(before).mesh,
                                            plain_frames.frame_at(g.end).mesh, 1e-9 * diagonal);
      EXPECT_LE(seen, (report.per_frame[1] + 1e-7) * diagonal) << "t=" << g.end;
      ++stamps;
    }
  }
  EXPECT_GT(boundaries, 0);
  EXPECT_GT(stamps, 0);
}

TEST(TriangleQuality, MeasuresAnglesAndAspectRatios) {
  TriangleMesh m;
  m.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.5, std::sqrt(3.0) / 2, 0), Vec3(2, 0, 0),
                 Vec3(1.5, 0.01, 0)};
  m.faces = {{0, 1, 2}};
  TriangleQuality q = measure_triangle_quality(m);
  EXPECT_NEAR(q.min_angle_degrees, 60.0, 1e-9);
  EXPECT_NEAR(q.aspect_min, 1.0, 1e-12);
  m.faces.push_back({1, 3, 4});  // a sliver
  q = measure_triangle_quality(m);
  EXPECT_NEAR(q.min_angle_degrees, std::atan2(0.01, 0.5) * 180.0 / 3.141592653589793, 1e-9);
  EXPECT_LT(q.aspect_min, 0.05);
  // The median of two is the lower one here (quantiles are resolved to 1/4096).
  EXPECT_NEAR(q.aspect_median, q.aspect_min, 1.0 / 4096);
}

// compute_geomorphs derives the final glides from the plain ones (Geomorph::with_overlay_removed)
// instead of replaying every log again: they must be the glides the constructor builds.
TEST(Geomorph, DerivedGlidesAreBuiltOnes) {
  const ClosedRun run = generated_closed_run();
  GeomorphOptions options;
  options.overlay_min_jump = 0.0005;  // (more overlay glides, so more overlay-removed vertices)
  const SurfaceGeomorph derived = compute_geomorphs(run.morph, options, 1);
  const SurfaceGeomorph built = compute_geomorphs(run.morph, options, derived.overlays, 1);
  ASSERT_EQ(derived.patches.size(), built.patches.size());
  auto same = [](const Geomorph& a, const Geomorph& b, const SurfaceAnchor* x,
                 const SurfaceAnchor* y) {
    if (!x || !y) return !x && !y;
    if (x->begin != y->begin || x->end != y->end || x->term_count != y->term_count) return false;
    for (std::uint32_t k = 0; k < x->term_count; ++k)
      if (a.terms(*x)[k].vertex != b.terms(*y)[k].vertex ||
          a.terms(*x)[k].weight != b.terms(*y)[k].weight)
        return false;
    return true;
  };
  int instant = 0;  // removal anchors with an empty window: the overlay-removed vertices
  for (std::size_t i = 0; i < built.patches.size(); ++i) {
    const Geomorph &a = derived.patches[i], &b = built.patches[i];
    for (int v = 0; v < run.morph.patches[i].problem.morph_vertex_count(); ++v) {
      EXPECT_TRUE(same(a, b, a.insertion_anchor(v), b.insertion_anchor(v))) << i << " " << v;
      EXPECT_TRUE(same(a, b, a.removal_anchor(v), b.removal_anchor(v))) << i << " " << v;
      if (const SurfaceAnchor* r = b.removal_anchor(v); r && r->begin == r->end) ++instant;
    }
  }
  EXPECT_GT(instant, 0);
}

// Geomorph::on_plain_trajectory reads one per-vertex window instead of both anchors; it must
// answer as the anchors do at every window's own ends and just beside them (where < and <=
// differ), for the plain glides and for the derived ones (with_overlay_removed re-indexes).
TEST(Geomorph, PlainTrajectoryWindowsAnswerAsTheAnchorsDo) {
  const ClosedRun run = generated_closed_run();
  GeomorphOptions options;
  options.overlay_min_jump = 0.0005;  // (overlay-removed vertices: removal windows of length 0)
  const SurfaceGeomorph glides = compute_geomorphs(run.morph, options, 1);
  auto by_anchors = [](const Geomorph& g, int v, double t) {
    const SurfaceAnchor* in = g.insertion_anchor(v);
    if (in && t < in->end) return false;
    const SurfaceAnchor* out = g.removal_anchor(v);
    return !out || (t < out->end && (t <= out->begin || out->end <= out->begin));
  };
  long long checked = 0, glides_under_way = 0;
  for (std::size_t i = 0; i < glides.patches.size(); ++i) {
    const Geomorph& g = glides.patches[i];
    for (int v = 0; v < run.morph.patches[i].problem.morph_vertex_count(); ++v) {
      std::vector<double> times{0.0, 0.5, 1.0};
      for (const SurfaceAnchor* a : {g.insertion_anchor(v), g.removal_anchor(v)})
        if (a)
          for (double x : {a->begin, a->end})
            times.insert(times.end(), {x, std::nextafter(x, -1.0), std::nextafter(x, 2.0)});
      for (double t : times) {
        ASSERT_EQ(g.on_plain_trajectory(v, t), by_anchors(g, v, t)) << i << " " << v << " " << t;
        ++checked;
        glides_under_way += !by_anchors(g, v, t);
      }
    }
  }
  EXPECT_GT(checked, 1000);
  EXPECT_GT(glides_under_way, 100);
}

// The morph file's reader builds the plain glides in the replay that checks the log
// (ReplayWatcher): they must be the ones the constructor builds without it, and the final glides
// derived from them (compute_geomorphs with `plain`) the ones built with the overlay-removed
// vertices.
TEST(Geomorph, GlidesOfTheCheckedReplayAreTheConstructorsOnes) {
  const ClosedRun run = generated_closed_run();
  GeomorphOptions options;
  options.overlay_min_jump = 0.0005;
  const SurfaceGeomorph built = compute_geomorphs(run.morph, options, 1);
  std::vector<Geomorph> checked;
  for (const PatchMorph& patch : run.morph.patches) {
    checked.push_back(replay_checked("generated.morph", patch, options));
    const Geomorph plain(patch.problem, patch.transformation.log, options);
    for (int v = 0; v < patch.problem.morph_vertex_count(); ++v) {
      EXPECT_EQ(anchor_of(checked.back(), checked.back().insertion_anchor(v)),
                anchor_of(plain, plain.insertion_anchor(v)));
      EXPECT_EQ(anchor_of(checked.back(), checked.back().removal_anchor(v)),
                anchor_of(plain, plain.removal_anchor(v)));
    }
  }
  const SurfaceGeomorph derived = compute_geomorphs(run.morph, options, built.overlays, checked);
  ASSERT_EQ(derived.patches.size(), built.patches.size());
  for (std::size_t i = 0; i < built.patches.size(); ++i)
    for (int v = 0; v < run.morph.patches[i].problem.morph_vertex_count(); ++v) {
      const Geomorph &a = derived.patches[i], &b = built.patches[i];
      EXPECT_EQ(anchor_of(a, a.removal_anchor(v)), anchor_of(b, b.removal_anchor(v))) << i;
    }
}

// The checked replay refuses a log whose edit removes two triangles that are not neighbours (the
// shortcut for one triangle or two neighbours must not take them), and one whose added
// triangles do not cover what it removes.
TEST(Geomorph, CheckedReplayRefusesTwoTrianglesApartAndAddedFacesThatDoNotFit) {
  const ClosedRun run = generated_closed_run();
  const PatchMorph& patch = run.morph.patches.front();
  const OperationLog& log = patch.transformation.log;
  std::size_t swap = 0;  // the first edit that removes two triangles and adds two
  while (swap < log.size() && !(log.removed(swap).size() == 2 && log.added(swap).size() == 2))
    ++swap;
  ASSERT_LT(swap, log.size());
  std::vector<Point2> domain;
  for (const MorphVertex& v : patch.problem.vertices) domain.push_back(v.domain);
  Triangulation before(domain, patch.problem.source_faces);
  for (std::size_t i = 0; i < swap; ++i) log.apply(i, before);
  const int first = log.removed(swap)[0];
  int far = -1;  // an alive triangle that shares no corner with `first`
  for (int t = 0; t < before.triangle_capacity() && far < 0; ++t) {
    if (!before.is_alive(t)) continue;
    bool apart = true;
    for (const int a : before.triangle(t).v)
      for (const int b : before.triangle(first).v) apart = apart && a != b;
    if (apart) far = t;
  }
  ASSERT_GE(far, 0);
  auto refused = [&](std::span<const int> removed, std::span<const Face> added,
                     const std::string& fragment) {
    PatchMorph bad = patch;
    bad.transformation.log = OperationLog();
    for (std::size_t i = 0; i < log.size(); ++i) {
      const OperationLog::Entry& e = log.entry(i);
      bad.transformation.log.append(e.time, e.kind, e.vertex, i == swap ? removed : log.removed(i),
                                    i == swap ? added : log.added(i));
    }
    try {
      replay_checked("bad.morph", bad, {});
      ADD_FAILURE() << "accepted: " << fragment;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  const std::vector<int> apart{first, far};
  refused(apart, log.added(swap), "the region an edit removes is not a disk");
  refused(log.removed(swap), log.added(swap).first(1),
          "the triangles an edit adds do not fit the region it removes");
  EXPECT_NO_THROW(replay_checked("good.morph", patch, {}));
}

}  // namespace
}  // namespace metamorph
