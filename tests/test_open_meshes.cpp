// Open meshes as they come (issue 16): disks with ears, chords and long straight boundary runs
// morph with no flags (dividing edges split by Steiner vertices, exact end frames), checked in
// memory and, through the CLI, by the independent ../shared/tools/verify_morph.py.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <string>

#include "io/mesh_io.h"
#include "mesh/generate.h"
#include "mesh/punch_holes.h"
#include "open_meshes.h"
#include "support.h"

namespace metamorph::testing {
namespace {

/// The pair morphs with automatic corners, checked after every operation, with exact ends.
/// Returns the Steiner vertices both meshes needed.
int expect_disk_pair_morphs(const TriangleMesh& source, const TriangleMesh& target) {
  const PipelineRun run =
      run_pipeline(make_input_mesh(source, "source"), make_input_mesh(target, "target"),
                   std::nullopt, priority_control_preset("ease"), CheckLevel::local);
  EXPECT_FALSE(find_dividing_edge(run.pair.source.mesh, run.pair.patches[0].source_layout));
  EXPECT_FALSE(find_dividing_edge(run.pair.target.mesh, run.pair.patches[0].target_layout));
  expect_morph_invariants(run, 4);
  return run.pair.layout.source_steiner_vertices + run.pair.layout.target_steiner_vertices;
}

TEST(OpenMeshes, DisksWithEarsMorphWithSteinerVertices) {
  const TriangleMesh eared = with_boundary_ears(make_random_disk(400, 3), 12);
  EXPECT_GT(expect_disk_pair_morphs(eared, make_random_disk(300, 4)), 0);
  EXPECT_GT(expect_disk_pair_morphs(make_random_disk(250, 5), eared), 0);
}

TEST(OpenMeshes, AStripOfChordsMorphs) {
  const TriangleMesh strip = triangle_strip(40);
  EXPECT_GT(expect_disk_pair_morphs(strip, make_random_disk(300, 6)), 0);
  EXPECT_GT(expect_disk_pair_morphs(with_boundary_ears(make_random_disk(200, 7), 5), strip), 0);
}

TEST(OpenMeshes, AGridWithStraightRunsMorphs) {
  EXPECT_GT(expect_disk_pair_morphs(grid_disk(16), triangle_strip(25)), 0);
  expect_disk_pair_morphs(make_random_disk(500, 8), grid_disk(12));
}

TEST(OpenMeshes, TheCliMorphsThemAndTheSharedCheckerAgrees) {
  const std::string checker = std::string(METAMORPH_SHARED_MODELS) + "/../tools/verify_morph.py";
  if (!std::filesystem::exists(checker) || std::system("/usr/bin/python3 -c 'import numpy'") != 0)
    GTEST_SKIP() << "no ../shared/tools or numpy";
  const ScratchFolder scratch("open_meshes");
  const auto dir = scratch.path();
  write_mesh(dir / "eared.off", with_boundary_ears(make_random_disk(600, 11), 20));
  write_mesh(dir / "strip.off", triangle_strip(60));
  write_mesh(dir / "grid.off", grid_disk(20));
  for (const auto& [s, t] : {std::pair{"eared", "strip"}, {"grid", "eared"}}) {
    const auto source = dir / (std::string(s) + ".off"), target = dir / (std::string(t) + ".off");
    const auto out = dir / (std::string(s) + "_" + t);
    std::string output;
    ASSERT_EQ(run_cli("morph " + source.string() + " " + target.string() + " -o " + out.string() +
                          " --frames 8 -q",
                      output),
              0)
        << output;
    const std::string verify = "/usr/bin/python3 " + checker + " " + source.string() + " " +
                               target.string() + " " + out.string() + " > /dev/null";
    EXPECT_EQ(std::system(verify.c_str()), 0) << s << " -> " << t;
  }
}

}  // namespace
}  // namespace metamorph::testing

namespace metamorph::testing {
namespace {

TEST(OpenMeshes, PunchedSpheresHaveTheirHolesAsLoops) {
  for (int holes : {2, 3, 5})
    for (std::uint64_t seed : {1u, 2u}) {
      const TriangleMesh m =
          punch_holes(make_random_closed(1500, seed, ClosedShape::sphere), holes, seed);
      const MeshTopology t = validate_mesh(m, "punched");
      EXPECT_EQ(t.boundary_loops.size(), static_cast<std::size_t>(holes));
      EXPECT_EQ(t.genus, 0);
    }
}

TEST(OpenMeshes, DifferentNumbersOfLoopsAreRefusedWithOneLine) {
  const ScratchFolder scratch("open_meshes_loops");
  const auto dir = scratch.path();
  write_mesh(dir / "three.off", punch_holes(make_random_closed(800, 3, ClosedShape::sphere), 3, 3));
  write_mesh(dir / "two.off", punch_holes(make_random_closed(800, 4, ClosedShape::sphere), 2, 4));
  std::string output;
  EXPECT_EQ(run_cli("morph " + (dir / "two.off").string() + " " + (dir / "three.off").string() +
                        " -o " + (dir / "out").string(),
                    output),
            1);
  EXPECT_NE(output.find("three.off: is an open mesh with 3 boundary loop(s)"), std::string::npos)
      << output;
  EXPECT_NE(output.find("both must be of the same kind"), std::string::npos) << output;
  EXPECT_EQ(std::count(output.begin(), output.end(), '\n'), 1) << output;
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

TEST(OpenMeshes, SeveralLoopsMorphAndTheSharedCheckerAgrees) {
  // Generated spheres with 2, 3 and 4 holes morph into blobby shapes with as many holes and
  // other vertex counts (in memory, loop by loop: test_open_loops.cpp); the files are checked
  // by the independent verify_morph.py (clean manifolds with the inputs' loops, exact ends).
  const std::string checker = std::string(METAMORPH_SHARED_MODELS) + "/../tools/verify_morph.py";
  if (!std::filesystem::exists(checker) || std::system("/usr/bin/python3 -c 'import numpy'") != 0)
    GTEST_SKIP() << "no ../shared/tools or numpy";
  const ScratchFolder scratch("open_meshes_several");
  const auto dir = scratch.path();
  for (int holes : {2, 3, 4}) {
    const std::string k = std::to_string(holes);
    const auto source = dir / std::string("s").append(k).append(".off");
    const auto target = dir / std::string("t").append(k).append(".off");
    write_mesh(source, punch_holes(make_random_closed(600, 80 + holes, ClosedShape::sphere), holes,
                                   80 + holes));
    write_mesh(target, punch_holes(make_random_closed(1100, 90 + holes, ClosedShape::blobby), holes,
                                   90 + holes));
    const auto out = dir / std::string("out").append(k);
    std::string output;
    ASSERT_EQ(run_cli("morph " + source.string() + " " + target.string() + " -o " + out.string() +
                          " --frames 8 -q",
                      output),
              0)
        << output;
    const std::string verify = "/usr/bin/python3 " + checker + " " + source.string() + " " +
                               target.string() + " " + out.string() + " > /dev/null";
    EXPECT_EQ(std::system(verify.c_str()), 0) << holes << " loops";
  }
}

}  // namespace
}  // namespace metamorph::testing
