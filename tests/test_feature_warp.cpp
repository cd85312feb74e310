// The thin-plate feature warp (paper section 3.2): features land exactly, the boundary stays,
// small displacements keep the embedding fold-over free, and a fold is reported, not hidden.

#include <gtest/gtest.h>

#include <random>

#include "core/errors.h"
#include "embedding/feature_warp.h"
#include "embedding/map_relaxation.h"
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

}  // namespace
}  // namespace metamorph::testing
