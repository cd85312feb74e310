// Unit and mutation tests of the evolving triangulation and its operations. The consistency
// check (adjacency, exact orientation, incidences, single-fan stars, Euler characteristic) runs
// after every edit, as in geometry-central's mutation tests.

#include <gtest/gtest.h>

#include <random>

#include "transform/first_pass_edge_swap.h"
#include "transform/progressive_transformation.h"
#include "transform/vertex_removal.h"
#include "transform/vertex_split.h"

namespace metamorph {
namespace {

/// A (size+1)^2 grid on integer coordinates, each square split along alternating diagonals,
/// plus `extra` vertices (positions given) that are not yet in any triangle.
MorphProblem grid_problem(int size, const std::vector<Point2>& extra) {
  MorphProblem p;
  auto id = [&](int x, int y) { return y * (size + 1) + x; };
  for (int y = 0; y <= size; ++y)
    for (int x = 0; x <= size; ++x) {
      MorphVertex v;
      v.domain = {static_cast<double>(x), static_cast<double>(y)};
      v.source = v.target = Vec3(x, y, 0.1 * x * y);
      v.source_index = id(x, y);
      v.removal = 0.25;  // due before the operations below, which run at t = 0.5
      p.vertices.push_back(v);
    }
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const int a = id(x, y), b = id(x + 1, y), c = id(x + 1, y + 1), d = id(x, y + 1);
      if ((x + y) % 2 == 0) {
        p.source_faces.push_back({a, b, c});
        p.source_faces.push_back({a, c, d});
      } else {
        p.source_faces.push_back({a, b, d});
        p.source_faces.push_back({b, c, d});
      }
    }
  for (const Point2& q : extra) {
    MorphVertex v;
    v.domain = q;
    v.source = v.target = Vec3(q.x, q.y, 0.0);
    v.target_index = static_cast<int>(p.vertices.size());
    p.vertices.push_back(v);
  }
  p.source_vertex_count = (size + 1) * (size + 1);
  return p;
}

/// The 8 x 8 grid_problem with `count` extra vertices at random eighths inside it (drawn from
/// `rng`, which the caller goes on using).
MorphProblem random_eighths_problem(std::mt19937& rng, int count) {
  std::uniform_int_distribution<int> coordinate(1, 63);
  std::vector<Point2> extra;
  for (int i = 0; i < count; ++i) extra.push_back({coordinate(rng) / 8.0, coordinate(rng) / 8.0});
  return grid_problem(8, extra);
}

TEST(Triangulation, BuildsConsistentAdjacency) {
  const MorphProblem p = grid_problem(4, {});
  TransformContext ctx(p, CheckLevel::full);
  EXPECT_NO_THROW(ctx.triangulation.check_consistency());
  EXPECT_EQ(ctx.triangulation.alive_triangle_count(), 32);
  EXPECT_EQ(ctx.triangulation.present_vertex_count(), 25);
  EXPECT_TRUE(ctx.triangulation.is_boundary_vertex(0));
  EXPECT_FALSE(ctx.triangulation.is_boundary_vertex(6));
}

TEST(Triangulation, LocateFindsFaceEdgeAndVertex) {
  const MorphProblem p = grid_problem(4, {});
  const TransformContext ctx(p, CheckLevel::none);
  const Triangulation& t = ctx.triangulation;
  using Kind = Triangulation::Location::Kind;
  const auto in_face = t.locate({2.25, 1.5}, 0);
  EXPECT_EQ(in_face.kind, Kind::in_face);
  const auto& tri = t.triangle(in_face.tri);
  EXPECT_TRUE(in_closed_triangle(t.position(tri.v[0]), t.position(tri.v[1]), t.position(tri.v[2]),
                                 {2.25, 1.5}));
  EXPECT_EQ(t.locate({2.5, 2.0}, 24).kind, Kind::on_edge);  // on the edge (2,2)-(3,2)
  EXPECT_EQ(t.locate({4.0, 2.5}, 12).kind, Kind::on_edge);  // on the boundary
  const auto on_vertex = t.locate({3.0, 1.0}, 0);           // walk passes exactly through vertices
  EXPECT_EQ(on_vertex.kind, Kind::on_vertex);
  EXPECT_EQ(on_vertex.vertex, 1 * 5 + 3);
  // Every start vertex reaches the same answer.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 4.0);
  for (int i = 0; i < 500; ++i) {
    const Point2 q{u(rng), u(rng)};
    const auto loc = t.locate(q, static_cast<int>(rng() % 25));
    ASSERT_NE(loc.kind, Kind::on_vertex);
    const auto& f = t.triangle(loc.tri);
    EXPECT_TRUE(in_closed_triangle(t.position(f.v[0]), t.position(f.v[1]), t.position(f.v[2]), q));
  }
}

TEST(VertexSplit, InFaceOnEdgeAndOnBoundary) {
  const MorphProblem p = grid_problem(4, {{1.25, 1.5}, {2.5, 2.0}, {4.0, 2.5}});
  TransformContext ctx(p, CheckLevel::full);
  const int faces = ctx.triangulation.alive_triangle_count();
  vertex_split(ctx, 25, -1);  // 1:3
  EXPECT_EQ(ctx.triangulation.alive_triangle_count(), faces + 2);
  vertex_split(ctx, 26, -1);  // 2:4
  EXPECT_EQ(ctx.triangulation.alive_triangle_count(), faces + 4);
  vertex_split(ctx, 27, -1);  // 1:2 on the boundary
  EXPECT_EQ(ctx.triangulation.alive_triangle_count(), faces + 5);
  EXPECT_TRUE(ctx.triangulation.is_boundary_vertex(27));
  EXPECT_NO_THROW(ctx.triangulation.check_consistency());
  EXPECT_EQ(ctx.stats.vso, 3);
}

TEST(VertexSplit, RemovesASourceVertexAtTheSamePosition) {
  const MorphProblem p = grid_problem(4, {{2.0, 2.0}});
  TransformContext ctx(p, CheckLevel::full);
  vertex_split(ctx, 25, -1);
  EXPECT_FALSE(ctx.triangulation.has_vertex(12));
  EXPECT_TRUE(ctx.triangulation.has_vertex(25));
  EXPECT_EQ(ctx.stats.forced_vro, 1);
}

TEST(VertexRemoval, InteriorAndBoundary) {
  const MorphProblem p = grid_problem(4, {});
  TransformContext ctx(p, CheckLevel::full);
  const int faces = ctx.triangulation.alive_triangle_count();
  vertex_removal(ctx, 12);  // interior
  EXPECT_FALSE(ctx.triangulation.has_vertex(12));
  EXPECT_EQ(ctx.triangulation.alive_triangle_count(), faces - 2);
  vertex_removal(ctx, 2);  // on the bottom side, not a corner
  EXPECT_FALSE(ctx.triangulation.has_vertex(2));
  EXPECT_EQ(ctx.triangulation.alive_triangle_count(), faces - 3);
  EXPECT_TRUE(ctx.triangulation.find_edge(1, 3).has_value());  // the side closes straight
  EXPECT_NO_THROW(ctx.triangulation.check_consistency());
}

TEST(EdgeSwap, CheckThenDo) {
  const MorphProblem p = grid_problem(2, {});
  TransformContext ctx(p, CheckLevel::full);
  Triangulation& t = ctx.triangulation;
  // Boundary edges are never flippable.
  EXPECT_FALSE(t.is_flip_ok(*t.find_edge(0, 1)));
  // The diagonal of a square is flippable, and flipping twice restores the edge.
  const auto diagonal = t.find_edge(0, 4);
  ASSERT_TRUE(diagonal.has_value());
  ASSERT_TRUE(t.is_flip_ok(*diagonal));
  const auto swapped = t.flip(*diagonal);
  t.check_consistency();
  EXPECT_FALSE(t.find_edge(0, 4).has_value());
  EXPECT_TRUE(t.find_edge(swapped[0], swapped[1]).has_value());
  t.flip(*t.find_edge(swapped[0], swapped[1]));
  t.check_consistency();
  EXPECT_TRUE(t.find_edge(0, 4).has_value());
  // is_flip_ok agrees with exact strict convexity of the quadrilateral for every edge.
  for (int a = 0; a < 9; ++a)
    for (int b = a + 1; b < 9; ++b)
      if (const auto e = t.find_edge(a, b); e && !t.is_boundary_edge(*e)) {
        const Triangulation::Quad k = t.quad(*e);
        const bool convex = orient2d(t.position(k.x), t.position(k.p), t.position(k.y)) > 0 &&
                            orient2d(t.position(k.x), t.position(k.y), t.position(k.q)) > 0;
        EXPECT_EQ(t.is_flip_ok(*e), convex);
      }
}

TEST(FirstPassEdgeSwap, InsertsALongEdgeAndRemovesVerticesOnIt) {
  // (0.5, 0.25) -> (3.5, 3.25) has y - x = -1/4, so no grid vertex lies on it; (0.5, 1) -> (1.5, 3)
  // does not cross it and passes exactly through grid vertex (1, 2) = 11, which must go first.
  MorphProblem p = grid_problem(4, {{0.5, 0.25}, {3.5, 3.25}, {0.5, 1.0}, {1.5, 3.0}});
  p.target_edge_set.set(25, 26, 0.5);
  p.target_edge_set.set(27, 28, 0.5);
  TransformContext ctx(p, CheckLevel::full);
  for (int v = 25; v < 29; ++v) vertex_split(ctx, v, -1);
  ctx.now = 0.5;
  EXPECT_TRUE(insert_target_edge(ctx, 25, 26).inserted);
  EXPECT_TRUE(ctx.triangulation.find_edge(25, 26).has_value());
  const int before = ctx.stats.forced_vro;
  EXPECT_TRUE(insert_target_edge(ctx, 27, 28).inserted);
  EXPECT_TRUE(ctx.triangulation.find_edge(27, 28).has_value());
  EXPECT_TRUE(ctx.triangulation.find_edge(25, 26).has_value())
      << "target edges are never swapped away";
  EXPECT_FALSE(ctx.triangulation.has_vertex(11));
  EXPECT_EQ(ctx.stats.forced_vro, before + 1);
  ctx.triangulation.check_consistency();
}

TEST(FirstPassEdgeSwap, WaitsForTheRemovalStampOfAVertexOnTheEdge) {
  MorphProblem p = grid_problem(4, {{0.5, 1.0}, {1.5, 3.0}});
  p.vertices[11].removal = 0.75;  // the grid vertex on the segment leaves later than now
  p.target_edge_set.set(25, 26, 0.5);
  TransformContext ctx(p, CheckLevel::full);
  vertex_split(ctx, 25, -1);
  vertex_split(ctx, 26, -1);
  ctx.now = 0.5;
  const EdgeInsertion result = insert_target_edge(ctx, 25, 26);
  EXPECT_FALSE(result.inserted);
  EXPECT_EQ(result.postpone_to, 0.75);
  EXPECT_TRUE(ctx.triangulation.has_vertex(11));
  ctx.now = 0.75;
  EXPECT_TRUE(insert_target_edge(ctx, 25, 26).inserted);
  EXPECT_FALSE(ctx.triangulation.has_vertex(11));
}

TEST(FirstPassEdgeSwap, PostponesBehindAProtectedSourceEdge) {
  MorphProblem p = grid_problem(4, {{0.5, 0.25}, {3.5, 3.25}});
  p.target_edge_set.set(25, 26, 0.5);
  // Protect every grid edge until 0.9.
  for (const Face& f : p.source_faces)
    for (int i = 0; i < 3; ++i) p.source_edge_dissolve.set(f[i], f[(i + 1) % 3], 0.9);
  TransformContext ctx(p, CheckLevel::full);
  ctx.now = 0.1;
  vertex_split(ctx, 25, -1);
  vertex_split(ctx, 26, -1);
  ctx.now = 0.5;
  const EdgeInsertion result = insert_target_edge(ctx, 25, 26);
  EXPECT_FALSE(result.inserted);
  EXPECT_EQ(result.postpone_to, 0.9);
  ctx.now = 0.9;
  EXPECT_TRUE(insert_target_edge(ctx, 25, 26).inserted);
  EXPECT_GT(ctx.stats.eso_first_pass, 0);
}

TEST(Triangulation, RandomMutationsStayConsistentAndReplay) {
  std::mt19937 rng(11);
  const MorphProblem p = random_eighths_problem(rng, 300);
  TransformContext ctx(p, CheckLevel::full);
  const int first_extra = 81;
  int inserted = 0;
  for (int step = 0; step < 600; ++step) {
    const int action = static_cast<int>(rng() % 3);
    if (action == 0 && inserted < 300) {
      // Skip points that coincide with an inserted vertex (the grid ones are removed by VSO).
      const int v = first_extra + inserted++;
      const auto loc = locate_vertex_split(ctx, v, -1);
      if (loc.kind == Triangulation::Location::Kind::on_vertex &&
          p.vertices[loc.vertex].target_index >= 0)
        continue;
      vertex_split(ctx, v, -1);
    } else if (action == 1) {
      const int v = static_cast<int>(rng() % 81);
      const int x = v % 9, y = v / 9;
      const bool corner = (x == 0 || x == 8) && (y == 0 || y == 8);
      if (!corner && ctx.triangulation.has_vertex(v)) vertex_removal(ctx, v);
    } else {
      const int t = static_cast<int>(rng() % ctx.triangulation.triangle_capacity());
      if (!ctx.triangulation.is_alive(t)) continue;
      const Triangulation::EdgeRef e{t, static_cast<int>(rng() % 3)};
      if (ctx.triangulation.is_flip_ok(e)) ctx.swap(e, OperationKind::eso_first_pass);
    }
  }
  // Replaying the log from the source reproduces the same triangulation, triangle for triangle.
  std::vector<Point2> positions;
  for (const MorphVertex& v : p.vertices) positions.push_back(v.domain);
  Triangulation replay(positions, p.source_faces);
  for (std::size_t i = 0; i < ctx.log.size(); ++i) ctx.log.apply(i, replay);
  replay.check_consistency();
  ASSERT_EQ(replay.triangle_capacity(), ctx.triangulation.triangle_capacity());
  for (int t = 0; t < replay.triangle_capacity(); ++t) {
    ASSERT_EQ(replay.is_alive(t), ctx.triangulation.is_alive(t));
    if (replay.is_alive(t)) {
      EXPECT_EQ(replay.triangle(t).v, ctx.triangulation.triangle(t).v);
    }
  }
}

TEST(Triangulation, FlipIsReplace) {
  // flip() writes the state directly; it must be the one replace() of the two triangles by the
  // flipped pair leaves (triangle ids, adjacency, incidences), or replays would diverge.
  std::mt19937 rng(5);
  const MorphProblem p = random_eighths_problem(rng, 120);
  TransformContext ctx(p, CheckLevel::full);
  for (int v = 81; v < 81 + 120; ++v) {  // an irregular mesh with a used free list
    const auto loc = locate_vertex_split(ctx, v, -1);
    if (loc.kind != Triangulation::Location::Kind::on_vertex) vertex_split(ctx, v, -1);
  }
  Triangulation flipped = ctx.triangulation, replaced = ctx.triangulation;
  std::vector<int> ids_flipped, ids_replaced;
  int flips = 0;
  for (int step = 0; step < 3000; ++step) {
    const Triangulation::EdgeRef e{static_cast<int>(rng() % flipped.triangle_capacity()),
                                   static_cast<int>(rng() % 3)};
    if (!flipped.is_alive(e.tri) || !flipped.is_flip_ok(e)) continue;
    const Triangulation::Quad k = replaced.quad(e);
    const int old_ids[2] = {k.tri, k.other};
    const Face faces[2] = {{k.x, k.p, k.y}, {k.x, k.y, k.q}};
    replaced.replace(old_ids, faces, &ids_replaced);
    EXPECT_EQ(flipped.flip(e, &ids_flipped), (std::array<int, 2>{k.x, k.y}));
    ASSERT_EQ(ids_flipped, ids_replaced);
    ++flips;
  }
  EXPECT_GT(flips, 500);
  flipped.check_consistency();
  ASSERT_EQ(flipped.triangle_capacity(), replaced.triangle_capacity());
  for (int t = 0; t < flipped.triangle_capacity(); ++t) {
    ASSERT_EQ(flipped.is_alive(t), replaced.is_alive(t));
    if (!flipped.is_alive(t)) continue;
    EXPECT_EQ(flipped.triangle(t).v, replaced.triangle(t).v) << t;
    EXPECT_EQ(flipped.triangle(t).n, replaced.triangle(t).n) << t;
  }
  for (int v = 0; v < flipped.vertex_capacity(); ++v)
    EXPECT_EQ(flipped.vertex_triangle(v), replaced.vertex_triangle(v)) << v;
  EXPECT_EQ(flipped.present_vertex_count(), replaced.present_vertex_count());
  EXPECT_EQ(flipped.alive_triangle_count(), replaced.alive_triangle_count());
}

}  // namespace
}  // namespace metamorph
