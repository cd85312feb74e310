// Real closed meshes from ../shared/models (the paper's own kinds of examples): each pair morphs
// with automatic features and with the hand-picked pairs in examples/, every frame a closed
// 2-manifold with Euler characteristic 2, exact end frames, counts within [min(m,n), m+n-k].

#include <gtest/gtest.h>

#include <algorithm>

#include "core/errors.h"
#include "embedding/disk_corners.h"
#include "embedding/map_relaxation.h"
#include "io/pairs_file.h"
#include "support.h"

namespace metamorph::testing {
namespace {

struct RealPair {
  const char* source;
  const char* target;
  const char* pairs;  ///< file in examples/, or nullptr
};

class RealClosedPairs : public ::testing::TestWithParam<RealPair> {};

TEST_P(RealClosedPairs, MorphWithAutomaticFeaturesAndWithTheExamplePairs) {
  const RealPair rp = GetParam();
  const auto s = shared_model(rp.source), t = shared_model(rp.target);
  if (s.empty() || t.empty()) GTEST_SKIP() << "../shared/models not present";
  for (bool with_pairs : {false, true}) {
    if (with_pairs && !rp.pairs) continue;
    SCOPED_TRACE(with_pairs ? "example pairs" : "automatic features");
    InputMesh source = load_input_mesh(s), target = load_input_mesh(t);
    std::optional<std::vector<VertexPair>> pairs;
    if (with_pairs)
      pairs = read_vertex_pairs(std::filesystem::path(METAMORPH_EXAMPLES) / rp.pairs,
                                source.mesh.num_vertices(), target.mesh.num_vertices());
    const ClosedRun run = run_closed_pipeline(std::move(source), std::move(target), pairs,
                                              priority_control_preset("ease"), CheckLevel::none,
                                              Interpolation::automatic);
    if (pairs) {
      // The user's features are the layout corners, in the user's order, and stay matched.
      ASSERT_EQ(run.pair.layout.features.size(), pairs->size());
      for (std::size_t i = 0; i < pairs->size(); ++i) {
        EXPECT_EQ(run.pair.layout.features[i].source, (*pairs)[i].source);
        EXPECT_EQ(run.morph.vertices[(*pairs)[i].source].target_index, (*pairs)[i].target);
      }
    }
    expect_closed_morph_invariants(run, 4);
  }
}

INSTANTIATE_TEST_SUITE_P(
    SharedModels, RealClosedPairs,
    ::testing::Values(RealPair{"cow.off", "horse.off", "cow-horse.pairs"},
                      RealPair{"pig.off", "triceratops.off", "pig-triceratops.pairs"},
                      RealPair{"bunny.off", "horse.off", "bunny-horse.pairs"},
                      RealPair{"max-planck.obj", "venus.off", "max-planck-venus.pairs"},
                      RealPair{"sphere.off", "bunny.off", "sphere-bunny.pairs"},
                      RealPair{"horse.off", "cow.off", nullptr}),
    [](const auto& param_info) {
      std::string name = std::string(param_info.param.source) + "_" + param_info.param.target;
      for (char& c : name)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      return name;
    });

/// Median aspect ratio of the source mesh laid on the target through the morph's embeddings.
double source_on_target_aspect(const SurfacePair& pair) {
  MapStretch stretch;
  for (const PatchPair& p : pair.patches)
    add_map_stretch(p.source_mesh, p.matching.snapped_source, p.target_mesh,
                    p.target_embedding.positions, stretch);
  return median_of(stretch.aspects);
}

TEST(RealClosed, ConformalSideParametersStretchTheMapLessAndKeepTheInvariants) {
  // pig -> triceratops with its example pairs: the pig laid on the triceratops has median aspect
  // 7.9 with the arc-length sides and 4.05 with the conformal ones (docs/trajectories.md).
  const auto s = shared_model("pig.off"), t = shared_model("triceratops.off");
  if (s.empty() || t.empty()) GTEST_SKIP() << "../shared/models not present";
  double aspect[2] = {0.0, 0.0};
  for (SideParameterization sides :
       {SideParameterization::arc_length, SideParameterization::conformal}) {
    InputMesh source = load_input_mesh(s), target = load_input_mesh(t);
    const std::vector<VertexPair> pairs =
        read_vertex_pairs(std::filesystem::path(METAMORPH_EXAMPLES) / "pig-triceratops.pairs",
                          source.mesh.num_vertices(), target.mesh.num_vertices());
    const ClosedRun run = run_closed_pipeline(
        std::move(source), std::move(target), {.pairs = pairs, .side_parameterization = sides},
        priority_control_preset("ease"), CheckLevel::none, Interpolation::automatic);
    // Each shared side has one parameterization for both of its patches.
    int checked = 0;
    for (std::size_t e = 0; e < run.pair.layout.edges.size(); ++e)
      for (const PatchPair& p : run.pair.patches)
        for (int l : p.source_layout.loop)
          if (const auto it =
                  std::find(run.pair.layout.source_paths[e].begin() + 1,
                            run.pair.layout.source_paths[e].end() - 1, p.source_vertex[l]);
              it != run.pair.layout.source_paths[e].end() - 1) {
            const double s_e =
                run.pair.source_side_params[e][it - run.pair.layout.source_paths[e].begin()];
            const double local = p.source_layout.param_of[l];
            EXPECT_TRUE(local == s_e || local == 1.0 - s_e);
            ++checked;
          }
    EXPECT_GT(checked, 100);
    expect_closed_morph_invariants(run, 4);
    aspect[sides == SideParameterization::conformal] = source_on_target_aspect(run.pair);
  }
  EXPECT_GT(aspect[0], 7.0);
  EXPECT_LT(aspect[1], 0.6 * aspect[0]);
}

TEST(RealClosed, CowToHorseIsAClosedManifoldAfterOperations) {
  const auto s = shared_model("cow.off"), t = shared_model("horse.off");
  if (s.empty() || t.empty()) GTEST_SKIP() << "../shared/models not present";
  const ClosedRun run = run_closed_pipeline(load_input_mesh(s), load_input_mesh(t), std::nullopt,
                                            priority_control_preset("ease"), CheckLevel::local);
  expect_closed_after_every_operation(run, 1500);
}

TEST(RealClosed, TorusPairsAreClosedGenusAndKindsMustMatch) {
  const auto torus = shared_model("torus.obj"), cow = shared_model("cow.off");
  if (torus.empty() || cow.empty()) GTEST_SKIP() << "../shared/models not present";
  // Two tori morph since issue 17 (tests/test_genus.cpp); a torus and a sphere do not.
  EXPECT_EQ(require_same_kind(load_input_mesh(torus), load_input_mesh(torus)),
            SurfaceKind::closed_genus);
  EXPECT_THROW(require_same_kind(load_input_mesh(cow), load_input_mesh(torus)), InputError);
  try {
    require_same_kind(load_input_mesh(cow), load_input_mesh(shared_model("face.obj")));
    FAIL() << "closed and open accepted together";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("face.obj"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("same kind"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace metamorph::testing
