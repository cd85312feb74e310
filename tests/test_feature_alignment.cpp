// Features inside patches (paper section 3.2, --features): every feature's source vertex is
// matched to its partner, lives in every frame and moves on the straight line between the two;
// the warped embeddings are fold-over free (checked exactly by run_closed_pipeline); folding
// warps repartition the patch; dense features terminate; misplaced features are refused with
// --pairs and made corners otherwise.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>

#include "core/errors.h"
#include "embedding/disk_corners.h"
#include "embedding/feature_warp.h"
#include "frames/frame_builder.h"
#include "io/pairs_file.h"
#include "mesh/generate.h"
#include "mesh/mesh_topology.h"
#include "pipeline/closed_preparation.h"
#include "support.h"

namespace metamorph {
namespace {

using testing::closed;
using testing::ClosedRun;
using testing::run_closed_pipeline;

/// Interior vertices of a patch mesh none of whose neighbours is on the patch boundary, as
/// (local id, whole-mesh id): no layout path passes through or beside them, so avoiding them
/// leaves the layout as it is.
std::vector<std::array<int, 2>> deep_vertices(const TriangleMesh& mesh,
                                              const BoundaryLayout& layout,
                                              const std::vector<int>& global_of) {
  std::vector<char> near_boundary(mesh.num_vertices(), 0);
  for (const Face& f : mesh.faces)
    for (int i = 0; i < 3; ++i)
      if (layout.is_boundary(f[i]))
        near_boundary[f[(i + 1) % 3]] = near_boundary[f[(i + 2) % 3]] = 1;
  std::vector<std::array<int, 2>> out;
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (!layout.is_boundary(v) && !near_boundary[v]) out.push_back({v, global_of[v]});
  return out;
}

/// For each of `count` source vertices deep inside patch p: the deep target vertex of the same
/// patch nearest to its domain point moved by `jitter` (domain units) in a random direction.
std::vector<VertexPair> features_in_patch(const PatchPair& patch, int count, double jitter,
                                          std::uint64_t seed) {
  const auto sources = deep_vertices(patch.source_mesh, patch.source_layout, patch.source_vertex);
  const auto targets = deep_vertices(patch.target_mesh, patch.target_layout, patch.target_vertex);
  std::mt19937 rng(seed);
  std::vector<VertexPair> out;
  std::vector<int> used_target;
  std::vector<std::array<int, 2>> shuffled = sources;
  std::shuffle(shuffled.begin(), shuffled.end(), rng);
  std::uniform_real_distribution<double> angle(0.0, 6.283185307179586);
  for (const auto& [local, global] : shuffled) {
    if (static_cast<int>(out.size()) == count) break;
    const double a = angle(rng);
    Point2 p = patch.source_embedding.positions[local];
    p = {p.x + jitter * std::cos(a), p.y + jitter * std::sin(a)};
    int best = -1;
    double best_d = 1e300;
    for (const auto& [tl, tg] : targets) {
      if (std::count(used_target.begin(), used_target.end(), tg)) continue;
      const Point2 q = patch.target_embedding.positions[tl];
      const double d = std::hypot(p.x - q.x, p.y - q.y);
      if (d < best_d) best_d = d, best = tg;
    }
    if (best < 0) break;
    used_target.push_back(best);
    out.push_back({global, best});
  }
  return out;
}

/// Feature source vertex s is morph vertex s; it must be matched to t, exist in every frame
/// and sit on the segment between its two input positions at (1 - t, t).
void expect_features_meet(const ClosedRun& run, const std::vector<VertexPair>& features) {
  for (const VertexPair& f : features)
    EXPECT_EQ(run.morph.vertices[f.source].target_index, f.target)
        << "feature (" << f.source << " " << f.target << ") is not matched";
  SurfaceFrameBuilder frames(run.morph);
  for (double t : {0.1, 0.35, 0.5, 0.8, 0.95}) {
    const Frame frame = frames.frame_at(t);
    for (const VertexPair& f : features) {
      const auto it = std::find(frame.morph_ids.begin(), frame.morph_ids.end(), f.source);
      ASSERT_NE(it, frame.morph_ids.end()) << "feature " << f.source << " missing at t=" << t;
      const Vec3 p = frame.mesh.positions[it - frame.morph_ids.begin()];
      const Vec3 a = run.source.mesh.positions[f.source], b = run.target.mesh.positions[f.target];
      const Vec3 expected = a + t * (b - a);
      EXPECT_LT((p - expected).norm(), 1e-9 * (1.0 + (b - a).norm()))
          << "feature " << f.source << " leaves its line at t=" << t;
    }
  }
}

struct Case {
  InputMesh source, target;
  SurfacePair base;  ///< the layout without features
};

Case make_case(std::uint64_t seed) {
  Case c{closed(1400, seed, ClosedShape::blobby, "s.off"),
         closed(1700, seed + 1, ClosedShape::ellipsoid, "t.off"),
         {}};
  // The extrinsic automatic corners (feature_selection.h): these tests are about aligning
  // features inside a layout, not about choosing its corners (tests/test_correspondence.cpp).
  c.base = prepare_closed_pair(c.source, c.target, {.intrinsic = false});
  return c;
}

/// The patch with the most source vertices (where crossing warps are most likely).
int largest_patch(const SurfacePair& pair) {
  int largest = 0;
  for (int p = 0; p < static_cast<int>(pair.patches.size()); ++p)
    if (pair.patches[p].source_mesh.num_vertices() >
        pair.patches[largest].source_mesh.num_vertices())
      largest = p;
  return largest;
}

TEST(FeatureAlignment, ScatteredFeaturesMeetTheirPartnersOnStraightLines) {
  Case c = make_case(31);
  std::vector<VertexPair> features;
  for (int p = 0; p < 4 && p < static_cast<int>(c.base.patches.size()); ++p)
    for (const VertexPair& f : features_in_patch(c.base.patches[p], 2, 0.02, 100 + p))
      features.push_back(f);
  ASSERT_GE(features.size(), 6u);
  const ClosedRun run = run_closed_pipeline(c.source, c.target,
                                            {.pairs = c.base.layout.features,
                                             .inside_features = features,
                                             .features_file = "features.txt"},
                                            priority_control_preset("ease"), CheckLevel::full);
  EXPECT_EQ(run.pair.alignment.features, static_cast<int>(features.size()));
  EXPECT_TRUE(run.pair.alignment.features_as_corners.empty());
  int inside = 0;
  for (const PatchPair& p : run.pair.patches) inside += static_cast<int>(p.inside_features.size());
  EXPECT_EQ(inside + run.pair.alignment.repartitions, static_cast<int>(features.size()));
  EXPECT_GT(inside, 0);
  expect_features_meet(run, features);
  testing::expect_closed_morph_invariants(run, 6);
  testing::expect_closed_after_every_operation(run, 200);
}

TEST(FeatureAlignment, AFoldingWarpIsRepartitionedAndDenseFeaturesTerminate) {
  // Partners half an edge away are (nearly) all placed; partners scattered more than an
  // edge away cross each other's warps, and the ones no split or corner can place without
  // folding are reported unaligned (never folded, never lost silently).
  struct Dense {
    std::uint64_t seed;
    double jitter;
    std::size_t max_unaligned;
  };
  for (const auto& [seed, jitter, max_unaligned] :
       {Dense{41, 0.03, 1}, Dense{43, 0.03, 1}, Dense{41, 0.08, 6}, Dense{43, 0.08, 6}}) {
    Case c = make_case(seed);
    // The largest patch gets 12 features whose partners are scattered a few edges away: their
    // warps cross each other.
    const int largest = largest_patch(c.base);
    const std::vector<VertexPair> features =
        features_in_patch(c.base.patches[largest], 12, jitter, seed);
    ASSERT_EQ(features.size(), 12u);
    const ClosedRun run = run_closed_pipeline(
        c.source, c.target,
        {.intrinsic = false, .inside_features = features, .features_file = "features.txt"},
        priority_control_preset("ease"), CheckLevel::full);
    const FeatureAlignmentStats& a = run.pair.alignment;
    if (jitter > 0.05) {
      EXPECT_GE(a.repartitions, 1) << "seed " << seed << ": crossing warps";
    }
    int inside = 0;
    for (const PatchPair& p : run.pair.patches)
      inside += static_cast<int>(p.inside_features.size());
    // Every feature is accounted for, and unaligned ones are the exception.
    EXPECT_EQ(inside + a.repartitions +
                  static_cast<int>(a.features_as_corners.size() + a.features_unaligned.size()),
              12);
    std::printf("seed %d jitter %g: inside %d, repartitions %d, as corners %zu, unaligned %zu\n",
                static_cast<int>(seed), jitter, inside, a.repartitions,
                a.features_as_corners.size(), a.features_unaligned.size());
    EXPECT_LE(a.features_unaligned.size(), max_unaligned);
    std::vector<VertexPair> aligned;
    for (int i = 0; i < 12; ++i)
      if (std::find(a.features_unaligned.begin(), a.features_unaligned.end(), i) ==
          a.features_unaligned.end())
        aligned.push_back(features[i]);
    for (const PatchPair& p : run.pair.patches) {
      EXPECT_EQ(first_folded_face(p.source_mesh.faces, p.source_embedding.positions), -1);
      for (const auto& [s, t] : p.inside_features)
        EXPECT_EQ(p.source_embedding.positions[s].x, p.target_embedding.positions[t].x);
    }
    expect_features_meet(run, aligned);
    testing::expect_closed_morph_invariants(run, 4);
  }
}

TEST(FeatureAlignment, ARepartitionKeepsTheConformalSidesOfThePatchesItKeeps) {
  // With --side-params conformal a partial re-embedding keeps a kept patch's side parameters on
  // every side it holds (pipeline/conformal_sides.cpp), so both patches of a side still see one
  // parameterization: the glued frames are closed manifolds.
  Case c = make_case(41);
  const int largest = largest_patch(c.base);
  const std::vector<VertexPair> features = features_in_patch(c.base.patches[largest], 12, 0.08, 41);
  const ClosedRun run =
      run_closed_pipeline(c.source, c.target,
                          {.intrinsic = false,
                           .inside_features = features,
                           .features_file = "features.txt",
                           .side_parameterization = SideParameterization::conformal},
                          priority_control_preset("ease"), CheckLevel::local);
  EXPECT_GE(run.pair.alignment.repartitions, 1);
  for (const PatchPair& p : run.pair.patches)
    EXPECT_EQ(first_folded_face(p.source_mesh.faces, p.source_embedding.positions), -1);
  testing::expect_closed_morph_invariants(run, 4);
}

TEST(FeatureAlignment, FeaturesInDifferentPatchesAreRefusedWithPairsAndCornersOtherwise) {
  Case c = make_case(51);
  ASSERT_GE(c.base.patches.size(), 2u);
  const auto s = deep_vertices(c.base.patches[0].source_mesh, c.base.patches[0].source_layout,
                               c.base.patches[0].source_vertex);
  const auto t = deep_vertices(c.base.patches[1].target_mesh, c.base.patches[1].target_layout,
                               c.base.patches[1].target_vertex);
  ASSERT_FALSE(s.empty());
  ASSERT_FALSE(t.empty());
  const std::vector<VertexPair> crossed{{s.front()[1], t.front()[1]}};
  try {
    prepare_closed_pair(c.source, c.target,
                        {.pairs = c.base.layout.features,
                         .inside_features = crossed,
                         .features_file = "features.txt"});
    FAIL() << "a feature across two patches was accepted with --pairs";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("features.txt"), std::string::npos) << message;
    EXPECT_NE(message.find("pair 0"), std::string::npos) << message;
    EXPECT_NE(message.find("patch"), std::string::npos) << message;
  }
  // Without --pairs the layout is metamorph's choice: the feature becomes a corner instead.
  const ClosedRun run = run_closed_pipeline(
      c.source, c.target,
      {.intrinsic = false, .inside_features = crossed, .features_file = "features.txt"},
      priority_control_preset("ease"), CheckLevel::none);
  ASSERT_EQ(run.pair.alignment.features_as_corners.size(), 1u);
  EXPECT_EQ(run.pair.alignment.features_as_corners.front(), 0);
  EXPECT_EQ(run.morph.vertices[crossed[0].source].target_index, crossed[0].target);
  testing::expect_closed_morph_invariants(run, 4);
}

TEST(FeatureAlignment, AFeatureOnALayoutCornerIsRefused) {
  Case c = make_case(61);
  const VertexPair corner = c.base.layout.features[0];
  EXPECT_THROW(prepare_closed_pair(c.source, c.target,
                                   {.pairs = c.base.layout.features,
                                    .inside_features = {{corner.source, corner.target + 1}},
                                    .features_file = "features.txt"}),
               InputError);
}

// The examples/ features on real heads: eyes, mouth corners and ear tips of Max Planck meet
// Venus's (with the .pairs layout, so they stay inside patches and are warped, repartitioned
// where a warp folds); hoof tips and eyes of the cow meet the horse's (automatic layout).
TEST(FeatureAlignment, RealExamplesMeetTheirPartners) {
  struct Example {
    const char *source, *target, *pairs, *features;
  };
  for (const Example& e : {Example{"max-planck.obj", "venus.off", "max-planck-venus.pairs",
                                   "max-planck-venus.features"},
                           Example{"cow.off", "horse.off", nullptr, "cow-horse.features"}}) {
    const auto s = testing::shared_model(e.source), t = testing::shared_model(e.target);
    if (s.empty() || t.empty()) GTEST_SKIP() << "../shared/models not present";
    InputMesh source = load_input_mesh(s), target = load_input_mesh(t);
    const std::filesystem::path examples(METAMORPH_EXAMPLES);
    const int m = source.mesh.num_vertices(), n = target.mesh.num_vertices();
    ClosedLayoutOptions options;
    if (e.pairs) {
      options.pairs = read_vertex_pairs(examples / e.pairs, m, n);
      options.pairs_file = examples / e.pairs;
    }
    options.inside_features = read_vertex_pairs(examples / e.features, m, n);
    options.features_file = examples / e.features;
    const std::vector<VertexPair> features = options.inside_features;
    const ClosedRun run = run_closed_pipeline(std::move(source), std::move(target), options,
                                              priority_control_preset("ease"), CheckLevel::none);
    const FeatureAlignmentStats& a = run.pair.alignment;
    EXPECT_TRUE(a.features_unaligned.empty()) << e.features;
    if (e.pairs) {
      EXPECT_TRUE(a.features_as_corners.empty()) << e.features;
    }
    expect_features_meet(run, features);
    testing::expect_closed_morph_invariants(run, 2);
  }
}

}  // namespace
}  // namespace metamorph
