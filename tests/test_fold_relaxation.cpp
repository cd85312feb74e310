// The fold relaxation of in-between frames (frames/fold_relaxation.h) and the census of
// self-intersecting pairs (evaluation/intersection_census.h), on flat grids whose answers are
// known by construction: a vertex dragged across its ring turns its triangles over, the
// relaxation must turn them back and leave every other vertex where it was; the expected normal
// of a rigidly turned triangle is the turned normal; grid triangles k rings apart are k apart.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "evaluation/intersection_census.h"
#include "frames/fold_relaxation.h"

namespace metamorph::testing {
namespace {

/// n x n vertices at integer points of the z = 0 plane, two counter-clockwise triangles per cell.
TriangleMesh flat_grid(int n) {
  TriangleMesh m;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) m.positions.push_back({double(x), double(y), 0.0});
  for (int y = 0; y + 1 < n; ++y)
    for (int x = 0; x + 1 < n; ++x) {
      const int a = y * n + x, b = a + 1, c = a + n, d = c + 1;
      m.faces.push_back({a, b, d});
      m.faces.push_back({a, d, c});
    }
  return m;
}

double normal_z(const TriangleMesh& m, const Face& f) {
  const Vec3 n =
      (m.positions[f[1]] - m.positions[f[0]]).cross(m.positions[f[2]] - m.positions[f[0]]);
  return n.z() / n.norm();
}

TEST(FoldRelaxation, TurnsADraggedVertexsTrianglesBackAndLeavesTheRestAlone) {
  TriangleMesh m = flat_grid(7);
  const int dragged = 3 * 7 + 3;
  m.positions[dragged] = {4.6, 3.3, 0.0};  // past its right neighbour: some of its fan turns over
  const std::vector<Vec3> expected(m.faces.size(), Vec3::UnitZ());
  int turned = 0, beyond_onset = 0;
  std::vector<char> moves(m.positions.size(), 0);
  for (const Face& f : m.faces) {
    const double z = normal_z(m, f);
    turned += z < 0.0;
    if (z < 0.5) {  // more than 60 degrees from +z
      ++beyond_onset;
      for (int v : f) moves[v] = 1;
    }
  }
  ASSERT_GT(turned, 0);
  const TriangleMesh before = m;
  EXPECT_EQ(relax_folds(m, expected), beyond_onset);
  for (const Face& f : m.faces) EXPECT_GT(normal_z(m, f), 0.0);
  for (std::size_t v = 0; v < m.positions.size(); ++v) {
    if (moves[v]) continue;
    EXPECT_EQ(m.positions[v], before.positions[v]) << v;  // bit for bit
  }
  // A flat frame stays flat, and an unfolded one is left as it is.
  for (const Vec3& p : m.positions) EXPECT_EQ(p.z(), 0.0);
  const TriangleMesh relaxed = m;
  EXPECT_EQ(relax_folds(m, expected), 0);
  EXPECT_EQ(m.positions, relaxed.positions);
}

TEST(FoldRelaxation, ExpectedNormalOfARigidlyTurnedTriangleIsTheTurnedNormal) {
  // The target is the source turned by 90 degrees about x; the rigid frame at t turns the
  // source shape by slerp(identity, rotation, t), so the expected normal is z turned by 90 t.
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.faces = {{0, 1, 2}};
  const Eigen::Quaterniond rotation(Eigen::AngleAxisd(std::numbers::pi / 2, Vec3::UnitX()));
  std::vector<Vec3> target;
  for (const Vec3& p : m.positions) target.push_back(rotation * p);
  MotionPlan plan;
  plan.interpolation = Interpolation::rigid;
  plan.rotation = rotation;
  for (double t : {0.25, 0.5, 0.75}) {
    const std::vector<Vec3> n = expected_normals(m, m.positions, target, plan.frame(t));
    const Vec3 want = Eigen::AngleAxisd(t * std::numbers::pi / 2, Vec3::UnitX()) * Vec3::UnitZ();
    EXPECT_LT((n[0] - want).norm(), 1e-12) << t;
  }
  // Linear trajectories: the plain blend of the two normals, normalized (45 degrees at t = 1/2).
  const std::vector<Vec3> n = expected_normals(m, m.positions, target, linear_motion()->frame(0.5));
  EXPECT_LT((n[0] - Vec3(0, -1, 1).normalized()).norm(), 1e-12);
  // Ends facing opposite ways say nothing.
  std::vector<Vec3> flipped = {m.positions[0], m.positions[2], m.positions[1]};
  EXPECT_TRUE(expected_normals(m, m.positions, flipped, linear_motion()->frame(0.5))[0].isZero());
}

TEST(IntersectionCensus, DistancesFoldsAndTurnedTrianglesOfKnownPairs) {
  TriangleMesh m = flat_grid(12);
  const int cells = 11;
  auto face = [&](int x, int y, int half) { return 2 * (y * cells + x) + half; };
  // Pairs: sharing a vertex (0 edges), two cells apart along x (1 edge between their nearest
  // corners), ten cells apart (9 edges: distant).
  const std::vector<std::array<int, 2>> pairs = {{face(0, 0, 0), face(1, 0, 1)},
                                                 {face(0, 5, 0), face(2, 5, 1)},
                                                 {face(0, 8, 0), face(10, 8, 1)}};
  // The source ends are the flat grid; the target ends too; the frame turns one triangle over
  // (its corner dragged across the opposite edge) and folds its neighbours against it.
  const TriangleMesh rest = m;
  const Face turned = m.faces[face(10, 8, 1)];  // {a, d, c}: move c across the diagonal a-d
  m.positions[turned[2]] = {10.8, 8.2, 0.0};
  const IntersectionCensus c = census_intersections(
      m, pairs, expected_normals(m, rest.positions, rest.positions, linear_motion()->frame(0.5)));
  EXPECT_EQ(c.pairs, 3);
  EXPECT_EQ(c.near, 2);     // 0 and 1 edges apart
  EXPECT_EQ(c.distant, 1);  // 9 edges apart
  EXPECT_GE(c.turned_triangles, 1);
  EXPECT_EQ(c.turned_over, 1);  // only the third pair holds a turned triangle
  EXPECT_EQ(c.at_fold, 1);      // a flat grid has folds only where a triangle turned over
}

}  // namespace
}  // namespace metamorph::testing
