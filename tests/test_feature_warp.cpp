// The thin-plate feature warp (paper section 3.2): features land exactly, the boundary stays,
// small displacements keep the embedding fold-over free, and a fold is reported, not hidden.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "core/errors.h"
#include "embedding/feature_warp.h"
#include "embedding/map_relaxation.h"
#include "embedding/side_parameterization.h"
#include "mesh/generate.h"
#include "support.h"

namespace metamorph::testing {
namespace {

struct EmbeddedDisk {
  InputMesh mesh;
  SurfacePair pair;
};

EmbeddedDisk embedded(int n, std::uint64_t seed) {
  InputMesh s = make_input_mesh(make_random_disk(n, seed), "s");
  const InputMesh t = make_input_mesh(make_random_disk(n, seed + 1), "t");
  SurfacePair pair = embed_disk_pair(s, t, std::nullopt);
  return {std::move(s), std::move(pair)};
}

std::vector<int> interior_vertices(const BoundaryLayout& layout, int n) {
  std::vector<int> out;
  for (int v = 0; v < n; ++v)
    if (!layout.is_boundary(v)) out.push_back(v);
  return out;
}

TEST(FeatureWarp, FeaturesLandExactlyAndTheBoundaryStays) {
  const EmbeddedDisk d = embedded(1500, 3);
  const BoundaryLayout& layout = d.pair.patches[0].source_layout;
  const std::vector<Point2>& before = d.pair.patches[0].source_embedding.positions;
  const std::vector<int> inner = interior_vertices(layout, d.mesh.mesh.num_vertices());
  std::mt19937 rng(5);
  std::vector<WarpFeature> features;
  for (int i = 0; i < 6; ++i) {
    const int v = inner[rng() % inner.size()];
    bool repeated = false;
    for (const WarpFeature& f : features) repeated |= f.vertex == v;
    if (repeated) continue;
    // A small move, about a tenth of the domain radius.
    features.push_back({v, {before[v].x * 0.9 + 0.02, before[v].y * 0.9 - 0.01}});
  }
  const FeatureWarp warp = warp_to_features(d.mesh.mesh, layout, before, features);
  EXPECT_EQ(warp.first_folded_face, -1);
  EXPECT_EQ(first_folded_face(d.mesh.mesh.faces, warp.positions), -1);
  for (const WarpFeature& f : features) {
    EXPECT_EQ(warp.positions[f.vertex].x, f.target.x);
    EXPECT_EQ(warp.positions[f.vertex].y, f.target.y);
  }
  for (int v : layout.loop) {
    EXPECT_EQ(warp.positions[v].x, before[v].x);
    EXPECT_EQ(warp.positions[v].y, before[v].y);
  }
  // Something moved besides the features: the warp is smooth, not a jump of six vertices.
  int moved = 0;
  for (int v : inner) moved += warp.positions[v].x != before[v].x;
  EXPECT_GT(moved, static_cast<int>(features.size()) * 10);
}

TEST(FeatureWarp, NoDisplacementChangesNothing) {
  const EmbeddedDisk d = embedded(600, 7);
  const BoundaryLayout& layout = d.pair.patches[0].source_layout;
  const std::vector<Point2>& before = d.pair.patches[0].source_embedding.positions;
  const int v = interior_vertices(layout, d.mesh.mesh.num_vertices())[10];
  const FeatureWarp warp = warp_to_features(d.mesh.mesh, layout, before, {{v, before[v]}});
  for (std::size_t i = 0; i < before.size(); ++i) {
    EXPECT_NEAR(warp.positions[i].x, before[i].x, 1e-15);
    EXPECT_NEAR(warp.positions[i].y, before[i].y, 1e-15);
  }
  EXPECT_EQ(warp.first_folded_face, -1);
}

TEST(FeatureWarp, ASwapOfTwoFeaturesIsReportedAsAFold) {
  // Two features traded across the domain cannot both land without folding the embedding.
  const EmbeddedDisk d = embedded(800, 9);
  const BoundaryLayout& layout = d.pair.patches[0].source_layout;
  const std::vector<Point2>& before = d.pair.patches[0].source_embedding.positions;
  const std::vector<int> inner = interior_vertices(layout, d.mesh.mesh.num_vertices());
  int a = inner.front(), b = inner.front();
  for (int v : inner) {
    if (before[v].x < before[a].x) a = v;
    if (before[v].x > before[b].x) b = v;
  }
  const FeatureWarp warp =
      warp_to_features(d.mesh.mesh, layout, before, {{a, before[b]}, {b, before[a]}});
  EXPECT_GE(warp.first_folded_face, 0);
  EXPECT_EQ(warp.first_folded_face, first_folded_face(d.mesh.mesh.faces, warp.positions));
}

TEST(FeatureWarp, BoundaryVerticesCannotBeFeatures) {
  const EmbeddedDisk d = embedded(300, 11);
  const BoundaryLayout& layout = d.pair.patches[0].source_layout;
  EXPECT_THROW(warp_to_features(d.mesh.mesh, layout, d.pair.patches[0].source_embedding.positions,
                                {{layout.loop[3], {0.0, 0.0}}}),
               UsageError);
}

// The map relaxation (embedding/map_relaxation.h) on a known answer: a mesh against itself,
// one copy's embedding warped smoothly away from the other's. The identity map is the
// distortion's global minimum, so relaxing must bring the warped copy's triangles, laid on the
// other copy, back towards their own shapes, with the boundary and the fixed vertex untouched
// and no fold-over.
TEST(MapRelaxation, AWarpedCopyRelaxesBackTowardsTheIdentity) {
  const EmbeddedDisk d = embedded(1500, 3);
  const TriangleMesh& mesh = d.mesh.mesh;
  const BoundaryLayout& layout = d.pair.patches[0].source_layout;
  const std::vector<Point2>& reference = d.pair.patches[0].source_embedding.positions;
  const std::vector<int> inner = interior_vertices(layout, mesh.num_vertices());
  std::vector<WarpFeature> pulls;
  for (int i : {50, 400, 900}) {
    const Point2 p = reference[inner[i]];
    pulls.push_back({inner[i], {p.x * 0.5 + 0.12, p.y * 0.5 - 0.1}});
  }
  const FeatureWarp warp = warp_to_features(mesh, layout, reference, pulls);
  ASSERT_EQ(warp.first_folded_face, -1);
  std::vector<Point2> moving = warp.positions;
  const int fixed = inner[700];
  MapStretch before, after;
  add_map_stretch(mesh, moving, mesh, reference, before);
  const int moves = relax_embedding(mesh, reference, mesh, layout, {fixed}, moving,
                                    {.enabled = true, .sweeps = 20});
  add_map_stretch(mesh, moving, mesh, reference, after);
  EXPECT_GT(moves, 0);
  EXPECT_EQ(first_folded_face(mesh.faces, moving), -1);
  for (int v : layout.loop) {
    EXPECT_EQ(moving[v].x, reference[v].x);
    EXPECT_EQ(moving[v].y, reference[v].y);
  }
  EXPECT_EQ(moving[fixed].x, warp.positions[fixed].x);
  EXPECT_EQ(moving[fixed].y, warp.positions[fixed].y);
  const double own = median_of(after.own_aspects);
  const double warped = median_of(before.aspects), relaxed = median_of(after.aspects);
  EXPECT_GT(warped, own * 1.1) << "the warp should distort the map";
  // Local sweeps are slow on a smooth, domain-wide warp (measured: 3.34 -> 3.14 against the
  // identity's 2.44 in 20 sweeps, 2.92 in 300; docs/trajectories.md): ask for a fifth of the way.
  EXPECT_LT(relaxed - own, 0.8 * (warped - own)) << own << " " << warped << " " << relaxed;
}

/// The triangle a, b, c split into n² triangles by the barycentric lattice (flat, z = 0),
/// with its corner vertices.
struct LatticeTriangle {
  TriangleMesh mesh;
  std::array<int, 3> corners{};
};

LatticeTriangle lattice_triangle(const Point2& a, const Point2& b, const Point2& c, int n) {
  LatticeTriangle out;
  std::vector<std::vector<int>> id(n + 1);
  for (int i = 0; i <= n; ++i)
    for (int j = 0; i + j <= n; ++j) {  // the point a + (i (b - a) + j (c - a)) / n
      id[i].push_back(out.mesh.num_vertices());
      out.mesh.positions.push_back({a.x + (i * (b.x - a.x) + j * (c.x - a.x)) / n,
                                    a.y + (i * (b.y - a.y) + j * (c.y - a.y)) / n, 0.0});
    }
  for (int i = 0; i < n; ++i)
    for (int j = 0; i + j < n; ++j) {
      out.mesh.faces.push_back({id[i][j], id[i + 1][j], id[i][j + 1]});
      if (i + j + 1 < n) out.mesh.faces.push_back({id[i + 1][j], id[i + 1][j + 1], id[i][j + 1]});
    }
  out.corners = {id[0][0], id[n][0], id[0][n]};
  return out;
}

/// Each side's (arc-length parameter, conformal parameter) in loop order.
std::vector<std::vector<std::array<double, 2>>> side_params_of(const LatticeTriangle& t,
                                                               const DiskDomain& domain) {
  const BoundaryLayout layout = make_boundary_layout(
      t.mesh, analyze_topology(t.mesh).boundary_loops[0], {t.corners.begin(), t.corners.end()});
  const std::vector<double> u = conformal_side_params(t.mesh, layout, domain);
  std::vector<std::vector<std::array<double, 2>>> sides(3);
  if (u.empty()) return sides;
  for (int v : layout.loop)
    if (layout.corner_index_of[v] < 0)
      sides[layout.side_of[v]].push_back({layout.param_of[v], u[v]});
  return sides;
}

TEST(ConformalSideParams, AMeshOfTheDomainItselfKeepsItsSidePoints) {
  // The identity is conformal, so the side points stay where they are (the cotangent weights
  // of an acute mesh are exact: no clamping).
  const DiskDomain domain(3);
  const LatticeTriangle t =
      lattice_triangle(domain.corner(0), domain.corner(1), domain.corner(2), 12);
  const auto sides = side_params_of(t, domain);
  for (const auto& side : sides) {
    ASSERT_EQ(side.size(), 11u);
    for (const auto& [arc, conformal] : side) EXPECT_NEAR(conformal, arc, 1e-9);
  }
}

TEST(ConformalSideParams, PointsCrowdTowardsASharpCorner) {
  // A corner of 20° opened to the domain's 60° by a conformal map goes like z^3 near it, so
  // the points on its two sides crowd towards it; the side opposite it keeps its midpoint by
  // the mirror symmetry. Arc length would keep every point where it is.
  const DiskDomain domain(3);
  const double half = 10.0 * std::numbers::pi / 180.0;
  const LatticeTriangle t = lattice_triangle({0.0, 0.0}, {std::cos(half), -std::sin(half)},
                                             {std::cos(half), std::sin(half)}, 24);
  const auto sides = side_params_of(t, domain);
  ASSERT_EQ(sides[0].size(), 23u);
  ASSERT_EQ(sides[2].size(), 23u);
  // Side 0 leaves the sharp corner, side 2 ends at it; the middle point of each.
  EXPECT_NEAR(sides[0][11][0], 0.5, 1e-9);
  EXPECT_LT(sides[0][11][1], 0.4);
  // Near the corner the cube law itself: the point at an eighth of the side (0.00184 measured).
  EXPECT_NEAR(sides[0][2][0], 0.125, 1e-9);
  EXPECT_NEAR(sides[0][2][1], std::pow(0.125, 3.0), 0.15 * std::pow(0.125, 3.0));
  EXPECT_GT(sides[2][11][1], 0.6);
  EXPECT_NEAR(sides[0][11][1], 1.0 - sides[2][11][1], 1e-3);
  EXPECT_NEAR(sides[1][11][1], 0.5, 2e-3);
  for (const auto& side : sides)
    for (std::size_t i = 1; i < side.size(); ++i) EXPECT_GE(side[i][1], side[i - 1][1]);
}

}  // namespace
}  // namespace metamorph::testing
