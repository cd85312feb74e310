// Closed meshes of genus g >= 1 (issue 17): the generated test shapes, the topology machinery
// (systems of loops, cutting into a disk) checked after every step, and the morph.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <set>
#include <tuple>
#include <unordered_set>

#include "core/errors.h"
#include "io/mesh_io.h"
#include "layout/system_of_loops.h"
#include "mesh/generate_genus.h"
#include "mesh/mesh_topology.h"
#include "mesh/punch_holes.h"
#include "pipeline/genus_pipeline.h"
#include "pipeline/morph_job.h"
#include "support.h"

namespace metamorph::testing {
namespace {

/// V - E + F counted here from the faces alone (independent of analyze_topology).
int euler_characteristic(const TriangleMesh& mesh) {
  std::map<std::pair<int, int>, int> edges;
  for (const Face& f : mesh.faces)
    for (int i = 0; i < 3; ++i)
      ++edges[{std::min(f[i], f[(i + 1) % 3]), std::max(f[i], f[(i + 1) % 3])}];
  for (const auto& [e, count] : edges) EXPECT_EQ(count, 2) << "edge " << e.first << " " << e.second;
  return mesh.num_vertices() - static_cast<int>(edges.size()) + mesh.num_faces();
}

/// The same for a surface with boundary (no edge check).
int euler_characteristic_open(const TriangleMesh& mesh) {
  std::set<std::pair<int, int>> edges;
  for (const Face& f : mesh.faces)
    for (int i = 0; i < 3; ++i)
      edges.insert({std::min(f[i], f[(i + 1) % 3]), std::max(f[i], f[(i + 1) % 3])});
  return mesh.num_vertices() - static_cast<int>(edges.size()) + mesh.num_faces();
}

TEST(GenusShapes, AreCleanClosedManifoldsOfTheirGenus) {
  for (int genus : {1, 2, 3, 5})
    for (int vertices : {300, 1500})
      for (std::uint64_t seed : {1, 2}) {
        SCOPED_TRACE("genus " + std::to_string(genus) + " vertices " + std::to_string(vertices) +
                     " seed " + std::to_string(seed));
        const TriangleMesh mesh = make_random_genus({.genus = genus, .vertices = vertices}, seed);
        const MeshTopology t = validate_mesh(mesh, "generated");
        EXPECT_TRUE(t.boundary_loops.empty());
        EXPECT_EQ(t.genus, genus);
        EXPECT_EQ(euler_characteristic(mesh), 2 - 2 * genus);
        EXPECT_NEAR(mesh.num_vertices(), std::max(vertices, 40 * genus), 0.1 * vertices);
      }
}

TEST(GenusShapes, AreDeterministicAndVaryWithTheSeed) {
  const TriangleMesh a = make_random_genus({.genus = 2, .vertices = 800}, 7);
  EXPECT_TRUE(identical(a, make_random_genus({.genus = 2, .vertices = 800}, 7)));
  EXPECT_FALSE(identical(a, make_random_genus({.genus = 2, .vertices = 800}, 8)));
}

/// The loops are 2g simple closed edge paths through the base, disjoint except there; cutting
/// along them one after the other leaves a connected surface whose Euler characteristic grows by
/// one per loop after the first, ending in a disk with 4g corners whose word uses every loop
/// once forwards and once backwards.
void expect_valid_system(const TriangleMesh& mesh, int genus, const LoopSystem& system) {
  ASSERT_EQ(static_cast<int>(system.loops.size()), 2 * genus);
  std::unordered_set<std::uint64_t> edges;
  for (const auto& [a, b] : unique_edges(mesh)) edges.insert(undirected_edge_key(a, b));
  std::map<int, int> uses;
  for (const auto& loop : system.loops) {
    ASSERT_GE(loop.size(), 4u);
    EXPECT_EQ(loop.front(), system.base);
    EXPECT_EQ(loop.back(), system.base);
    for (std::size_t i = 0; i + 1 < loop.size(); ++i)
      EXPECT_TRUE(edges.count(undirected_edge_key(loop[i], loop[i + 1])));
    for (std::size_t i = 1; i + 1 < loop.size(); ++i) ++uses[loop[i]];
  }
  for (const auto& [v, count] : uses) EXPECT_EQ(count, 1) << "vertex " << v << " on two loops";
  CutMesh cut = uncut(mesh);
  for (int k = 0; k < 2 * genus; ++k) {
    // Map the loop onto the current cut surface: its vertices away from the base have one copy
    // each until cut; the copies of the base are chosen by adjacency.
    std::vector<std::array<int, 2>> loop_edges;
    const auto& loop = system.loops[k];
    const auto cut_edges = unique_edges(cut.mesh);
    for (std::size_t i = 0; i + 1 < loop.size(); ++i)
      for (const auto& [a, b] : cut_edges)
        if ((cut.original[a] == loop[i] && cut.original[b] == loop[i + 1]) ||
            (cut.original[b] == loop[i] && cut.original[a] == loop[i + 1]))
          loop_edges.push_back({a, b});
    EXPECT_EQ(loop_edges.size(), loop.size() - 1) << "loop " << k << " meets an earlier cut";
    cut = cut_open(cut, loop_edges);
    EXPECT_FALSE(mesh_problem(cut.mesh)) << "after loop " << k;
    EXPECT_EQ(euler_characteristic_open(cut.mesh), 2 - 2 * genus + k) << "after loop " << k;
  }
  const MeshTopology disk = analyze_topology(cut.mesh);
  EXPECT_EQ(disk.boundary_loops.size(), 1u);
  EXPECT_EQ(disk.euler_characteristic, 1);
  EXPECT_EQ(cut.mesh.num_vertices(), system.disk.mesh.num_vertices());
  EXPECT_EQ(system.word.size(), 4u * genus);
  EXPECT_EQ(system.corners.size(), 4u * genus);
  std::map<std::array<int, 2>, int> sides;
  for (const auto& side : system.word) ++sides[side];
  for (int j = 0; j < 2 * genus; ++j) {
    EXPECT_EQ((sides[{j, 1}]), 1);
    EXPECT_EQ((sides[{j, -1}]), 1);
  }
}

/// Nearest vertex of `to` for every vertex of `from` (a dense map between two meshings of one
/// shape).
std::vector<int> nearest_vertices(const TriangleMesh& from, const TriangleMesh& to) {
  std::vector<int> map(from.num_vertices());
  for (int v = 0; v < from.num_vertices(); ++v) {
    int best = 0;
    for (int w = 1; w < to.num_vertices(); ++w)
      if ((to.positions[w] - from.positions[v]).squaredNorm() <
          (to.positions[best] - from.positions[v]).squaredNorm())
        best = w;
    map[v] = best;
  }
  return map;
}

TEST(SystemOfLoops, CutsGeneratedShapesIntoDisks) {
  for (const auto& [genus, seed] :
       {std::pair{1, 1}, {1, 2}, {1, 3}, {2, 1}, {2, 2}, {2, 3}, {3, 1}, {3, 2}, {3, 3}, {5, 1}}) {
    SCOPED_TRACE("genus " + std::to_string(genus) + " seed " + std::to_string(seed));
    TriangleMesh mesh = make_random_genus({.genus = genus, .vertices = 1200}, seed);
    const LoopSystem system = find_system_of_loops(mesh, genus, 0, {}, "generated").take();
    expect_valid_system(mesh, genus, system);
  }
}

TEST(SystemOfLoops, TheSecondMeshFollowsTheFirstsWord) {
  for (int genus : {1, 2}) {
    SCOPED_TRACE("genus " + std::to_string(genus));
    TriangleMesh a = make_random_genus({.genus = genus, .vertices = 900}, 5);
    TriangleMesh b = make_random_genus({.genus = genus, .vertices = 1400}, 5);
    const LoopSystem first = find_system_of_loops(a, genus, 0, {}, "a").take();
    const std::vector<int> map = nearest_vertices(a, b);
    LoopSystemOptions follow{.follow = &first};
    for (const auto& loop : first.loops) {
      follow.images.emplace_back();
      for (int v : loop) follow.images.back().push_back(map[v]);
    }
    const LoopSystem second = find_system_of_loops(b, genus, map[0], follow, "b").take();
    expect_valid_system(b, genus, second);
    EXPECT_EQ(second.word, first.word);
    // Each loop runs near its image: most of its vertices within a few edges of it.
    for (int j = 0; j < 2 * genus; ++j) {
      int near = 0;
      for (int v : second.loops[j]) {
        double best = 1e300;
        for (int w : follow.images[j])
          best = std::min(best, (b.positions[v] - b.positions[w]).norm());
        near += best < 0.15;
      }
      EXPECT_GT(near, 0.8 * second.loops[j].size()) << "loop " << j;
    }
  }
}

TEST(SystemOfLoops, CutsTheSharedModels) {
  for (const auto& [name, genus] : {std::pair{"torus.obj", 1}, {"eight.off", 2}}) {
    const auto file = shared_model(name);
    if (file.empty() || !std::filesystem::exists(file)) GTEST_SKIP() << "no ../shared/models";
    TriangleMesh mesh = read_mesh(file);
    ASSERT_EQ(validate_mesh(mesh, file).genus, genus);
    const LoopSystem system = find_system_of_loops(mesh, genus, 0, {}, file).take();
    expect_valid_system(mesh, genus, system);
    std::cout << name << ": " << system.steiner_vertices << " Steiner vertices, loops of";
    for (const auto& loop : system.loops) std::cout << " " << loop.size() - 1;
    std::cout << " edges\n";
  }
}

/// The genus pipeline in memory, checked like the genus-0 closed pipeline: exact end frames,
/// every frame (and the glued surface after every operation, on a sample) a closed manifold of
/// genus g, vertex counts within [min(m, n), m + n - k], frames depending on t alone.
/// A layout of triangular patches on a genus-g surface: every patch has three distinct corners,
/// every edge (a pair of features) is unique and borders two patches, V - E + F = 2 - 2g, and
/// every face of both meshes is in a patch.
void expect_simplicial_layout(const PatchLayout& layout, int genus) {
  std::map<std::pair<int, int>, int> borders;
  for (const auto& [a, b] : layout.edges) {
    EXPECT_NE(a, b);
    EXPECT_TRUE(borders.insert({{std::min(a, b), std::max(a, b)}, 0}).second)
        << "two layout edges join features " << a << " and " << b;
  }
  for (const auto& t : layout.patches) {
    EXPECT_TRUE(t[0] != t[1] && t[1] != t[2] && t[0] != t[2]);
    for (int i = 0; i < 3; ++i)
      ++borders[{std::min(t[i], t[(i + 1) % 3]), std::max(t[i], t[(i + 1) % 3])}];
  }
  for (const auto& [e, count] : borders) EXPECT_EQ(count, 2) << e.first << "-" << e.second;
  EXPECT_EQ(static_cast<int>(layout.features.size() - layout.edges.size() + layout.patches.size()),
            2 - 2 * genus);
  for (const auto* labels : {&layout.source_face_patch, &layout.target_face_patch})
    EXPECT_EQ(std::count(labels->begin(), labels->end(), -1), 0);
}

ClosedRun expect_genus_pair_morphs(const TriangleMesh& source, const TriangleMesh& target,
                                   std::size_t operation_sample, bool patches = false) {
  ClosedRun run{make_input_mesh(source, "source"), make_input_mesh(target, "target"), {}, {}};
  ClosedLayoutOptions options;
  options.genus_patches = patches;
  run.pair = prepare_genus_pair(run.source, run.target, options);
  const int genus = run.source.topology.genus;
  if (run.pair.patches.size() == 1) {
    EXPECT_FALSE(patches);
    EXPECT_EQ(run.pair.domain.corner_count(),
              4 * genus + 3 * static_cast<int>(run.source.topology.boundary_loops.size()));
  } else {
    EXPECT_EQ(run.pair.domain.corner_count(), 3);
    expect_simplicial_layout(run.pair.layout, genus);
  }
  for (const PatchPair& p : run.pair.patches) {
    EXPECT_EQ(first_folded_face(p.source_mesh.faces, p.source_embedding.positions), -1);
    EXPECT_EQ(first_folded_face(p.target_mesh.faces, p.target_embedding.positions), -1);
    EXPECT_EQ(first_folded_face(p.source_mesh.faces, p.matching.snapped_source), -1);
  }
  run.morph = make_surface_morph(run.pair, priority_control_preset("ease"));
  build_surface_transformation(run.morph, {CheckLevel::local});
  expect_closed_morph_invariants(run, 6);
  expect_closed_after_every_operation(run, operation_sample);
  return run;
}

TEST(GenusMorph, GeneratedToriMorph) {
  expect_genus_pair_morphs(make_random_genus({.genus = 1, .vertices = 700}, 1),
                           make_random_genus({.genus = 1, .vertices = 1100}, 2), 150);
}

TEST(GenusMorph, GeneratedDoubleToriMorph) {
  expect_genus_pair_morphs(make_random_genus({.genus = 2, .vertices = 1400}, 1),
                           make_random_genus({.genus = 2, .vertices = 900}, 4), 150);
}

TEST(GenusMorph, GeneratedGenus5PairsMorph) {
  // A 20-gon disk: before the loops stopped stacking ring splits beside a loop's end (ladders
  // squeezed below double precision), about half of such pairs folded over or ran for minutes.
  expect_genus_pair_morphs(make_random_genus({.genus = 5, .vertices = 1150}, 1),
                           make_random_genus({.genus = 5, .vertices = 1600}, 101), 100);
}

TEST(GenusMorph, TheDisksSplitIntoTriangularPatchesMorph) {
  // The layout a long-armed 4g-gon disk falls back to, asked for on a torus pair.
  expect_genus_pair_morphs(make_random_genus({.genus = 1, .vertices = 900}, 3),
                           make_random_genus({.genus = 1, .vertices = 1300}, 5), 100, true);
}

TEST(GenusMorph, TheSharedTorusAndEightMorphWithGeneratedShapes) {
  for (const auto& [name, genus, seed] : {std::tuple{"torus.obj", 1, 7}, {"eight.off", 2, 3}}) {
    const auto file = shared_model(name);
    if (file.empty() || !std::filesystem::exists(file)) GTEST_SKIP() << "no ../shared/models";
    expect_genus_pair_morphs(read_mesh(file),
                             make_random_genus({.genus = genus, .vertices = 1200}, seed), 100);
  }
}

/// One shape meshed twice (same seed), handles 5 radii apart; three seed pairs at true
/// correspondents break its near symmetry. Every source loop must end where it started: on the
/// corresponding handle of the target, not on a neighbouring one (1.5 away).
void expect_handles_keep_identity(int genus, int m, int n) {
  SCOPED_TRACE("genus " + std::to_string(genus) + ", " + std::to_string(m) + " -> " +
               std::to_string(n));
  const TriangleMesh a = make_random_genus({.genus = genus, .vertices = m, .hole_spacing = 5.0}, 9);
  const TriangleMesh b = make_random_genus({.genus = genus, .vertices = n, .hole_spacing = 5.0}, 9);
  const std::vector<int> map = nearest_vertices(a, b);
  ClosedLayoutOptions options;
  options.pairs = std::vector<VertexPair>{};
  for (int v : {0, a.num_vertices() / 3, 2 * a.num_vertices() / 3})
    options.pairs->push_back({v, map[v]});
  const InputMesh source = make_input_mesh(a, "a"), target = make_input_mesh(b, "b");
  const SurfacePair pair = prepare_genus_pair(source, target, options);
  const SurfaceMorph morph = make_surface_morph(pair, priority_control_preset("ease"));
  double worst = 0.0;
  for (const auto& loop : pair.layout.source_paths)
    for (int v : loop)
      worst = std::max(worst, (morph.vertices[v].target - morph.vertices[v].source).norm());
  EXPECT_LT(worst, 0.4) << "a loop vertex ends " << worst << " from where it started";
}

TEST(GenusMorph, HandlesFarApartKeepTheirIdentity) {
  expect_handles_keep_identity(2, 1000, 1500);
  // The source's lead strays from the map here (a target loop round a neighbouring handle,
  // 1.45 away): the target leads instead.
  expect_handles_keep_identity(3, 1000, 1500);
}

/// A generated genus-g shape with `holes` holes punched (mesh/punch_holes.h).
TriangleMesh holed_genus(int genus, int holes, int vertices, std::uint64_t seed) {
  const TriangleMesh closed = make_random_genus({.genus = genus, .vertices = vertices}, seed);
  return holes > 0 ? punch_holes(closed, holes, seed) : closed;
}

TEST(OpenGenusMorph, GeneratedHoledToriAndDoubleToriMorph) {
  // Every frame (and a sample of operation times) a manifold of genus g with the inputs'
  // boundary loops, V - E + F = 2 - 2g - b, exact ends; the one disk's corners are the 4g
  // copies of the base and two per hole (its arc's end on the rim, twice), its sides the loops
  // and arcs twice and every rim once.
  for (const auto& [genus, holes, m, n, a, b] :
       {std::tuple{1, 2, 900, 1300, 16, 116}, {2, 1, 1300, 900, 8, 108}}) {
    SCOPED_TRACE("genus " + std::to_string(genus) + ", " + std::to_string(holes) + " holes");
    const TriangleMesh source = holed_genus(genus, holes, m, a),
                       target = holed_genus(genus, holes, n, b);
    ASSERT_EQ(validate_mesh(source, "source").boundary_loops.size(),
              static_cast<std::size_t>(holes));
    ASSERT_EQ(euler_characteristic_open(source), 2 - 2 * genus - holes);
    const ClosedRun run = expect_genus_pair_morphs(source, target, 60);
    EXPECT_EQ(run.pair.domain.corner_count(), 4 * genus + 3 * holes);
  }
}

TEST(OpenGenusMorph, HolesAndHandlesKeepTheirPlaces) {
  // One holed shape meshed twice (same seed, shape 3 across, rims within 0.07 of each other):
  // every vertex of the source's loops and arcs must end near where it started (a loop round
  // the same handle, an arc to the same hole); a rim vertex ends on the corresponding rim, slid
  // along it by the difference of the two rims' arc-length parameters (up to 0.34 here: the
  // rims zigzag differently). With a pair on each rim (a rim vertex and the nearest of the
  // other mesh's) the arcs end at the pairs.
  const TriangleMesh a = holed_genus(1, 2, 900, 21), b = holed_genus(1, 2, 1600, 21);
  const InputMesh source = make_input_mesh(a, "a"), target = make_input_mesh(b, "b");
  ASSERT_EQ(source.topology.boundary_loops.size(), 2u);
  std::vector<VertexPair> on_rims;
  for (int l = 0; l < 2; ++l) {
    const int v = source.topology.boundary_loops[l][0];
    int best = target.topology.boundary_loops[0][0];
    for (const auto& rim : target.topology.boundary_loops)
      for (int w : rim)
        if ((b.positions[w] - a.positions[v]).norm() < (b.positions[best] - a.positions[v]).norm())
          best = w;
    on_rims.push_back({v, best});
  }
  for (const bool paired : {false, true}) {
    SCOPED_TRACE(paired ? "a pair on each rim" : "no pairs");
    ClosedLayoutOptions options;
    if (paired) options.pairs = on_rims;
    const SurfacePair pair = prepare_genus_pair(source, target, options);
    const SurfaceMorph morph = make_surface_morph(pair, priority_control_preset("ease"));
    const std::size_t paths = pair.layout.source_paths.size();
    for (std::size_t j = 0; j < paths; ++j) {
      const bool rim = j + 2 >= paths;
      double worst = 0.0;
      for (int v : pair.layout.source_paths[j])
        worst = std::max(worst, (morph.vertices[v].target - morph.vertices[v].source).norm());
      EXPECT_LT(worst, rim ? 0.4 : 0.2) << "path " << j << ": a vertex ends " << worst << " away";
    }
    if (paired)
      for (int l = 0; l < 2; ++l) {
        const int arc = static_cast<int>(paths) - 4 + l;
        const int end = pair.layout.source_paths[arc].back();
        EXPECT_TRUE(end == on_rims[0].source || end == on_rims[1].source) << "arc " << l;
        const VertexPair& p = end == on_rims[0].source ? on_rims[0] : on_rims[1];
        EXPECT_EQ(pair.layout.target_paths[arc].back(), p.target) << "arc " << l;
      }
  }
}

TEST(OpenGenusMorph, PairsThatTieOneHoleToTwoAreOneLine) {
  const TriangleMesh a = holed_genus(1, 2, 700, 21), b = holed_genus(1, 2, 900, 22);
  const InputMesh source = make_input_mesh(a, "a"), target = make_input_mesh(b, "b");
  const auto &sr = source.topology.boundary_loops, &tr = target.topology.boundary_loops;
  ClosedLayoutOptions options;
  options.pairs_file = "pairs.txt";
  options.pairs = std::vector<VertexPair>{{sr[0][0], tr[0][0]}, {sr[0][3], tr[1][0]}};
  try {
    (void)prepare_genus_pair(source, target, options);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("pairs.txt"), std::string::npos) << what;
    EXPECT_NE(what.find("two target loops"), std::string::npos) << what;
  }
}

TEST(OpenGenusMorph, TheCliMorphsGeneratedHoledToriAndTheSharedCheckerAgrees) {
  // `metamorph generate --holes` on a torus, the morph with --save-layout, and the shared
  // checker: exact ends, every frame a clean manifold with the inputs' Euler characteristic
  // (-2 for a torus with two holes) and boundary loops, vertex counts within the bound.
  const auto checker = shared_tool("verify_morph.py");
  if (checker.empty()) GTEST_SKIP() << "no ../shared/tools or python3";
  const ScratchFolder scratch("open_genus");
  const auto dir = scratch.path();
  const std::string cli = std::string(METAMORPH_CLI);
  for (const auto& [name, vertices, seed] : {std::tuple{"a.obj", 800, 16}, {"b.obj", 1200, 116}}) {
    const std::string generate = cli + " generate --shape torus --holes 2 --vertices " +
                                 std::to_string(vertices) + " --seed " + std::to_string(seed) +
                                 " " + (dir / name).string();
    ASSERT_EQ(std::system(generate.c_str()), 0) << generate;
  }
  const std::string morph = cli + " morph -q " + (dir / "a.obj").string() + " " +
                            (dir / "b.obj").string() + " -o " + (dir / "out").string() +
                            " --frames 6 --save-layout " + (dir / "layout").string();
  ASSERT_EQ(std::system(morph.c_str()), 0) << morph;
  const std::string verify = "/usr/bin/python3 " + checker.string() + " " +
                             (dir / "a.obj").string() + " " + (dir / "b.obj").string() + " " +
                             (dir / "out").string() + " > " + (dir / "verify.json").string();
  EXPECT_EQ(std::system(verify.c_str()), 0) << verify;
  std::ifstream paths(dir / "layout" / "source_paths.obj");
  int polylines = 0;
  for (std::string line; std::getline(paths, line);) polylines += line.rfind("l ", 0) == 0;
  EXPECT_EQ(polylines, 6) << "two loops, an arc to each hole and the two rims";
}

// Random generated pairs of genus 1 to METAMORPH_SOAK_MAX_GENUS (default 3;
// METAMORPH_SOAK_GENUS_PAIRS of them, default 6; a third with one or two holes) of 300 to
// METAMORPH_SOAK_MAX_VERTICES vertices (default 2500), checked like the fixed pairs on a sample of
// operation times (docs/architecture.md has the rates).
TEST(GenusSoak, RandomPairsMorphWithExactEnds) {
  const int pairs = static_cast<int>(env_or("METAMORPH_SOAK_GENUS_PAIRS", 6));
  const int max_genus = static_cast<int>(env_or("METAMORPH_SOAK_MAX_GENUS", 3));
  const int max_vertices = static_cast<int>(env_or("METAMORPH_SOAK_MAX_VERTICES", 2500));
  std::mt19937_64 rng(env_or("METAMORPH_SOAK_SEED", 17));
  for (int i = 0; i < pairs && !HasFailure(); ++i) {
    const int genus = 1 + static_cast<int>(rng() % max_genus);
    const int m = 300 + static_cast<int>(rng() % (max_vertices - 299));
    const int n = 300 + static_cast<int>(rng() % (max_vertices - 299));
    const std::uint64_t a = rng(), b = rng();
    // A third of the pairs open: one or two holes punched into both (the same number).
    const int holes = a % 3 == 0 ? 1 + static_cast<int>(b % 2) : 0;
    SCOPED_TRACE("pair " + std::to_string(i) + ": genus " + std::to_string(genus) + ", " +
                 std::to_string(holes) + " holes, " + std::to_string(m) + " (seed " +
                 std::to_string(a) + ") -> " + std::to_string(n) + " (seed " + std::to_string(b) +
                 ")");
    expect_genus_pair_morphs(holed_genus(genus, holes, m, a), holed_genus(genus, holes, n, b), 40);
  }
}

TEST(GenusMorph, AMismatchedGenusIsOneLine) {
  const InputMesh torus =
      make_input_mesh(make_random_genus({.genus = 1, .vertices = 400}, 1), "a.obj");
  const InputMesh pretzel =
      make_input_mesh(make_random_genus({.genus = 2, .vertices = 400}, 1), "b.obj");
  try {
    require_same_kind(torus, pretzel);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos);
    EXPECT_NE(what.find("genus 2"), std::string::npos) << what;
    EXPECT_NE(what.find("genus 1"), std::string::npos) << what;
  }
  EXPECT_EQ(require_same_kind(torus, torus), SurfaceKind::closed_genus);
  TriangleMesh inverted = torus.mesh;
  for (Face& f : inverted.faces) std::swap(f[1], f[2]);
  EXPECT_THROW(prepare_genus_pair(torus, make_input_mesh(inverted, "c.obj"), {}), InputError);
}

TEST(GenusMorph, SaveLayoutShowsTheCutLoops) {
  const ScratchFolder scratch("genus_layout");
  const auto dir = scratch.path();
  write_mesh(dir / "a.off", make_random_genus({.genus = 1, .vertices = 500}, 21));
  write_mesh(dir / "b.off", make_random_genus({.genus = 1, .vertices = 700}, 22));
  const std::string morph = std::string(METAMORPH_CLI) + " morph -q " + (dir / "a.off").string() +
                            " " + (dir / "b.off").string() + " -o " + (dir / "out").string() +
                            " --frames 2 --save-layout " + (dir / "layout").string();
  ASSERT_EQ(std::system(morph.c_str()), 0) << morph;
  for (const char* side : {"source", "target"}) {
    std::ifstream paths(dir / "layout" / (std::string(side) + "_paths.obj"));
    int polylines = 0;
    for (std::string line; std::getline(paths, line);) polylines += line.rfind("l ", 0) == 0;
    EXPECT_EQ(polylines, 2) << side << ": a torus is cut along two loops";
    EXPECT_TRUE(std::filesystem::exists(dir / "layout" / (std::string(side) + "_patches.ply")));
  }
  std::ifstream layout(dir / "layout" / "layout.txt");
  std::string first;
  std::getline(layout, first);
  EXPECT_NE(first.find("4g-gon"), std::string::npos) << first;
}

TEST(GenusMorph, TheCliMorphsTheSharedModelsAndTheSharedCheckerAgrees) {
  const auto checker = shared_tool("verify_morph.py");
  const auto torus = shared_model("torus.obj"), eight = shared_model("eight.off");
  if (checker.empty() || torus.empty() || !std::filesystem::exists(eight))
    GTEST_SKIP() << "no ../shared/tools, models or python3";
  const ScratchFolder scratch("genus");
  const auto dir = scratch.path();
  write_mesh(dir / "torus.off", make_random_genus({.genus = 1, .vertices = 900}, 11));
  write_mesh(dir / "pretzel.off", make_random_genus({.genus = 2, .vertices = 1500}, 12));
  for (const auto& [source, target] :
       {std::pair{torus, dir / "torus.off"}, {eight, dir / "pretzel.off"}}) {
    const auto out = dir / ("out_" + source.stem().string());
    const std::string morph = std::string(METAMORPH_CLI) + " morph -q " + source.string() + " " +
                              target.string() + " -o " + out.string() + " --frames 8";
    ASSERT_EQ(std::system(morph.c_str()), 0) << morph;
    const std::string verify = "/usr/bin/python3 " + checker.string() + " " + source.string() +
                               " " + target.string() + " " + out.string() + " > " +
                               (out.string() + ".json");
    EXPECT_EQ(std::system(verify.c_str()), 0) << verify;
  }
  // A torus against a double torus: one line, exit 1.
  const std::string mismatch = std::string(METAMORPH_CLI) + " morph -q " + torus.string() + " " +
                               (dir / "pretzel.off").string() + " -o " + (dir / "x").string() +
                               " 2> " + (dir / "err.txt").string();
  EXPECT_EQ(WEXITSTATUS(std::system(mismatch.c_str())), 1);
  std::ifstream err(dir / "err.txt");
  std::string line, extra;
  std::getline(err, line);
  EXPECT_NE(line.find("genus"), std::string::npos) << line;
  EXPECT_FALSE(std::getline(err, extra)) << "more than one line: " << extra;
}

}  // namespace
}  // namespace metamorph::testing
