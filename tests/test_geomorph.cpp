// Geomorphs and the popping measure (beyond the paper): inserted vertices start on the surface
// they split, removed ones end on the surface their hole leaves, the end frames stay exact, the
// frames depend on t alone and on no thread count, and the measured popping goes down.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <span>
#include <vector>

#include "frames/frame_sequence.h"
#include "frames/geomorph.h"
#include "frames/overlay_glide.h"
#include "frames/popping.h"
#include "frames/triangle_quality.h"
#include "mesh/generate.h"
#include "support.h"
#include "transform/operation_log.h"

namespace metamorph {
namespace {

using testing::closed;
using testing::ClosedRun;

std::vector<double> regular_times(int frames) {
  std::vector<double> times;
  for (int i = 0; i <= frames; ++i) times.push_back(i == frames ? 1.0 : double(i) / frames);
  return times;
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
  EXPECT_LT(smooth.max_vso, 1e-9) << "a glide starts exactly on the surface it splits";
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
  limit_overlay_glides(run.morph, every, options.overlay_min_jump);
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
  const std::vector<Point2> domain = {{0.5, 0.5},            {0.5 + offset, -0.5},
                                      {1.5, 0.5},            {1.5, 0.5 + h},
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

}  // namespace
}  // namespace metamorph
