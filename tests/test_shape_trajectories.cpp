// Shape-aware trajectories (--interpolation arap, frames/shape_trajectories.h): a limb that
// swings keeps its size where the straight line shrinks it, the frames keep every invariant of
// the other interpolations (exact ends, t alone, thread count), and the morph file stores them
// as version 5, which the older readers refuse by its version.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "evaluation/self_intersections.h"
#include "frames/frame_sequence.h"
#include "frames/morph_file.h"
#include "frames/shape_trajectories.h"
#include "io/mesh_io.h"
#include "io/pairs_file.h"
#include "metamorph/morph.h"
#include "pipeline/morph_preparation.h"
#include "support.h"

namespace metamorph {
namespace {

namespace fs = std::filesystem;

/// A strip of nx by ny squares in the plane z = 0, x in [0, nx / 4], y in [0, ny / 4]; with
/// `folded`, the half beyond the middle stands up at a right angle (turned about the line x =
/// middle), as a limb that swings by 90 degrees.
TriangleMesh strip(int nx, int ny, bool folded) {
  TriangleMesh m;
  const double hinge = nx / 8.0;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      const double x = i / 4.0, y = j / 4.0;
      m.positions.push_back(folded && x > hinge ? Vec3(hinge, y, x - hinge) : Vec3(x, y, 0.0));
    }
  auto id = [&](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      m.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

double area(const TriangleMesh& m) {
  double sum = 0.0;
  for (const Face& f : m.faces)
    sum +=
        0.5 *
        (m.positions[f[1]] - m.positions[f[0]]).cross(m.positions[f[2]] - m.positions[f[0]]).norm();
  return sum;
}

Morph strip_morph(Interpolation interpolation) {
  const int nx = 24, ny = 4;
  const int last = (nx + 1) * (ny + 1) - 1;
  const std::vector<VertexPair> corners{{0, 0}, {nx, nx}, {last, last}, {last - nx, last - nx}};
  return prepare_morph(strip(nx, ny, false), strip(nx, ny, true),
                       {.pairs = corners, .interpolation = interpolation, .threads = 1});
}

TEST(ShapeTrajectories, ASwingingLimbKeepsItsSizeWhereTheStraightLineShrinksIt) {
  // Both ends have area 6 * 1; the straight line cuts the corner of the swing: the far half
  // at t = 0.5 lies on the chord, cos 45 degrees of its length (area 3 + 3 * 0.707).
  const double ends = area(strip(24, 4, false));
  const Morph arap = strip_morph(Interpolation::arap), linear = strip_morph(Interpolation::linear);
  EXPECT_EQ(arap.stats().interpolation, "arap");
  const TriangleMesh a = arap.frame(0.5), l = linear.frame(0.5);
  EXPECT_LT(area(l), 0.9 * ends);
  EXPECT_NEAR(area(a), ends, 0.02 * ends);
  // The limb keeps its length: the tip (vertex 24 of the first row) stays 3 from the hinge
  // (vertex 12); on the straight line it comes within cos 45 degrees * 3. (Every vertex is
  // matched and the frame is in source order: the two strips have one connectivity.)
  ASSERT_EQ(a.positions.size(), 125u);
  ASSERT_EQ(l.positions.size(), 125u);
  EXPECT_NEAR((a.positions[24] - a.positions[12]).norm(), 3.0, 0.03);
  EXPECT_NEAR((l.positions[24] - l.positions[12]).norm(), 3.0 * std::sqrt(0.5), 0.03);
}

TEST(ShapeTrajectories, EndsAreTheInputsAndFramesDoNotDependOnThreads) {
  const Morph one = strip_morph(Interpolation::arap);
  EXPECT_TRUE(one.frame(0.0).positions == strip(24, 4, false).positions);
  EXPECT_TRUE(one.frame(1.0).positions == strip(24, 4, true).positions);
  const int nx = 24, last = (nx + 1) * 5 - 1;
  const Morph two =
      prepare_morph(strip(24, 4, false), strip(24, 4, true),
                    {.pairs = {{0, 0}, {nx, nx}, {last, last}, {last - nx, last - nx}},
                     .interpolation = Interpolation::arap,
                     .threads = 2});
  for (double t : {1e-9, 0.3, 0.77, 1.0 - 1e-9}) {
    const TriangleMesh a = one.frame(t), b = two.frame(t);
    EXPECT_TRUE(a.positions == b.positions) << t;
    EXPECT_TRUE(a.faces == b.faces) << t;
  }
  // Continuous at the ends: just inside, within rounding of the inputs.
  const TriangleMesh near_start = one.frame(1e-12);
  const TriangleMesh source = strip(24, 4, false);
  ASSERT_EQ(near_start.positions.size(), source.positions.size());
  for (std::size_t v = 0; v < source.positions.size(); ++v)
    EXPECT_LT((near_start.positions[v] - source.positions[v]).norm(), 1e-9);
}

TEST(ShapeTrajectories, ClosedFramesKeepEveryInvariant) {
  const testing::ClosedRun run = testing::run_closed_pipeline(
      testing::closed(700, 51, ClosedShape::blobby, "s"),
      testing::closed(500, 52, ClosedShape::spiky, "t"), std::nullopt,
      priority_control_preset("ease"), CheckLevel::none, Interpolation::arap);
  const SurfaceGeomorph glides = compute_geomorphs(run.morph);
  testing::expect_closed_morph_invariants(run, 10, {.geomorph = &glides});
  // Every morph vertex is on the carrier or placed in one of its triangles.
  const ShapeTrajectories trajectories(run.morph);
  EXPECT_EQ(trajectories.carrier().face_count(),
            static_cast<int>(run.pair.source.mesh.faces.size()));
  for (const Vec3& p : trajectories.positions_at(0.5)) EXPECT_TRUE(p.allFinite());
}

// A source triangle laid on the target as a chord across a thin part points against the
// target surface (12 % of the bunny's on the horse); oriented by its own normal it turned over
// mid-morph and crumpled its neighbours. Oriented by the surface (morph files of version 5), the
// frame halfway has far fewer triangles passing through each other (measured: 1015 -> 479 pairs,
// no glides).
TEST(ShapeTrajectories, ChordsOrientedByTheTargetSurfaceCrumpleLessThanByTheirOwnNormals) {
  const fs::path s = testing::shared_model("bunny.off"), t = testing::shared_model("horse.off");
  if (s.empty() || t.empty()) GTEST_SKIP() << "../shared/models not present";
  InputMesh source = load_input_mesh(s), target = load_input_mesh(t);
  const std::vector<VertexPair> pairs =
      read_vertex_pairs(fs::path(METAMORPH_EXAMPLES) / "bunny-horse.pairs",
                        source.mesh.num_vertices(), target.mesh.num_vertices());
  const testing::ClosedRun run = testing::run_closed_pipeline(
      std::move(source), std::move(target), pairs, priority_control_preset("ease"),
      CheckLevel::none, Interpolation::arap);
  const ShapeTrajectories by_surface(run.morph);
  const ShapeTrajectories by_chord(run.morph, {.orient_by_target_surface = false});
  EXPECT_GT(by_surface.carrier().reoriented_face_count(), by_surface.carrier().face_count() / 20);
  EXPECT_EQ(by_chord.carrier().reoriented_face_count(), 0);
  long long pairs_at_half[2];
  for (int k = 0; k < 2; ++k) {
    SurfaceFrameBuilder builder(run.morph, {.trajectories = k == 0 ? &by_surface : &by_chord});
    pairs_at_half[k] = find_self_intersections(builder.frame_at(0.5).mesh, "frame").pairs;
  }
  RecordProperty("pairs_by_surface", std::to_string(pairs_at_half[0]));
  RecordProperty("pairs_by_chord", std::to_string(pairs_at_half[1]));
  EXPECT_LT(pairs_at_half[0], pairs_at_half[1] * 3 / 4)
      << pairs_at_half[0] << " against " << pairs_at_half[1];
}

TEST(ShapeTrajectories, TheMorphFileIsTheCurrentVersionAndExtractsTheSameFrames) {
  const testing::ClosedRun run = testing::run_closed_pipeline(
      testing::closed(500, 53, ClosedShape::blobby, "s"),
      testing::closed(400, 54, ClosedShape::ellipsoid, "t"), std::nullopt,
      priority_control_preset("ease"), CheckLevel::none, Interpolation::arap);
  const SurfaceGeomorph glides = compute_geomorphs(run.morph);
  const fs::path file = fs::temp_directory_path() / "metamorph-arap-test.morph";
  write_morph_file(file, run.morph, {});
  {
    std::ifstream in(file, std::ios::binary);
    char head[12];
    in.read(head, sizeof head);
    std::uint32_t version = 0;
    std::memcpy(&version, head + 8, 4);
    EXPECT_EQ(version, kMorphFileVersion);  // arap needs version 5 or later
  }
  const LoadedMorph loaded = read_morph_file(file);
  EXPECT_EQ(loaded.morph.motion->interpolation, Interpolation::arap);
  SurfaceFrameBuilder direct(run.morph, {.geomorph = &glides});
  for (double t : {0.25, 0.6}) {
    const Frame a = direct.frame_at(t), b = loaded.frame_at(t);
    EXPECT_TRUE(a.mesh.positions == b.mesh.positions) << t;
    EXPECT_TRUE(a.mesh.faces == b.mesh.faces) << t;
  }
  EXPECT_THROW(
      write_morph_file(file, run.morph,
                       {.second_pass_criterion = SecondPassCriterion::aspect_ratio, .version = 2}),
      UsageError);
  fs::remove(file);
}

TEST(ShapeTrajectories, TheOverlayMethodRefusesArap) {
  PreparationOptions options;
  options.interpolation = Interpolation::arap;
  options.method = MorphMethod::overlay;
  EXPECT_THROW(prepare_surface_morph(make_input_mesh(strip(8, 2, false), "s"),
                                     make_input_mesh(strip(8, 2, true), "t"), options),
               UsageError);
}

TEST(ShapeTrajectories, ViewRefusesAnArapFolderWithOneLine) {
  // The player cannot compute arap frames: `view` says so before serving anything.
  const fs::path dir = fs::temp_directory_path() / "metamorph-arap-view";
  fs::remove_all(dir);
  fs::create_directories(dir);
  write_mesh(dir / "a.off", strip(8, 2, false));
  write_mesh(dir / "b.off", strip(8, 2, true));
  std::string out;
  ASSERT_EQ(testing::run_cli("morph " + (dir / "a.off").string() + " " + (dir / "b.off").string() +
                                 " --interpolation arap --frames 4 -o " + (dir / "m").string(),
                             out),
            0)
      << out;
  EXPECT_EQ(testing::run_cli("view --no-serve " + (dir / "m").string(), out), 1);
  EXPECT_NE(out.find("arap trajectories, which the player cannot compute yet"), std::string::npos)
      << out;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace metamorph
