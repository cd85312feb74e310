// The per-frame second pass by the smallest angle (frames/second_pass_edge_swap.h): its two
// geometric tests on hand-made triangles, and on the real cow -> horse (with its example pairs)
// that its in-between frames have a better 1st-percentile angle than with the paper's
// aspect-ratio pass, the same vertices, and the same end frames. The angles are measured here with
// acos, not with the pass's own cosine-based quality.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "frames/frame_builder.h"
#include "frames/morph_file.h"
#include "frames/overlay_swap.h"
#include "pipeline/morph_job.h"
#include "support.h"

namespace metamorph {
namespace {
namespace fs = std::filesystem;

/// The smallest angle of each face, in degrees, sorted.
std::vector<double> smallest_angles(const TriangleMesh& mesh) {
  std::vector<double> out;
  for (const Face& f : mesh.faces) {
    double smallest = 180.0;
    for (int i = 0; i < 3; ++i) {
      const Vec3 u = mesh.positions[f[(i + 1) % 3]] - mesh.positions[f[i]];
      const Vec3 v = mesh.positions[f[(i + 2) % 3]] - mesh.positions[f[i]];
      const double c = std::clamp(u.dot(v) / (u.norm() * v.norm()), -1.0, 1.0);
      smallest = std::min(smallest, std::acos(c) * 180.0 / std::numbers::pi);
    }
    out.push_back(smallest);
  }
  std::sort(out.begin(), out.end());
  return out;
}

double percentile(const std::vector<double>& sorted, double fraction) {
  return sorted[static_cast<std::size_t>(fraction * static_cast<double>(sorted.size() - 1))];
}

TEST(SecondPass, TheAngleQualityOrdersTrianglesByTheirSmallestAngle) {
  const Vec3 a(0, 0, 0), b(1, 0, 0);
  EXPECT_NEAR(smallest_angle_quality(a, b, Vec3(0.5, std::sqrt(3.0) / 2, 0)), 0.5, 1e-15);
  EXPECT_EQ(smallest_angle_quality(a, b, Vec3(2, 0, 0)), 0.0);  // degenerate
  EXPECT_EQ(smallest_angle_quality(a, a, b), 0.0);
  // A right isosceles triangle (45 degrees) beats a 30-60-90 one, which beats a sliver.
  const double right = smallest_angle_quality(a, b, Vec3(0, 1, 0));
  const double thirty = smallest_angle_quality(a, b, Vec3(0, 1 / std::sqrt(3.0), 0));
  const double sliver = smallest_angle_quality(a, b, Vec3(0.5, 0.01, 0));
  EXPECT_NEAR(right, 1 - std::cos(std::numbers::pi / 4), 1e-15);
  EXPECT_GT(right, thirty);
  EXPECT_GT(thirty, sliver);
}

TEST(SecondPass, OnlyAFlatQuadrilateralCountsAsAFlatSwap) {
  // Diagonal p-q along x, new diagonal x-y along y; the new diagonal is lifted by h.
  const Vec3 p(-1, 0, 0), q(1, 0, 0);
  auto flat = [&](double h, double flatness) {
    return is_flat_swap(Vec3(0, -1, h), p, Vec3(0, 1, h), q, flatness);
  };
  EXPECT_TRUE(flat(0.0, 0.1));    // planar: the swap does not move the surface
  EXPECT_TRUE(flat(0.19, 0.1));   // 0.19 = 0.095 of |x - y| = 2
  EXPECT_FALSE(flat(0.21, 0.1));  // a ridge: swapping would cut it off
  EXPECT_FALSE(flat(-0.21, 0.1));
}

TEST(SecondPass, RaisesTheAnglesOfTheRealCowToHorseAndKeepsTheEnds) {
  const fs::path cow = testing::shared_model("cow.off"), horse = testing::shared_model("horse.off");
  if (cow.empty()) GTEST_SKIP() << "../shared/models not present";
  testing::ScratchFolder scratch("metamorph_second_pass");
  MorphJob job;
  job.source = cow;
  job.target = horse;
  job.pairs = fs::path(METAMORPH_EXAMPLES) / "cow-horse.pairs";
  job.output = scratch.path() / "out";
  job.frames = 1;
  run_morph_job(job);
  const LoadedMorph loaded = read_morph_file(job.output / "morph.morph");
  ASSERT_EQ(loaded.options.second_pass_criterion, SecondPassCriterion::smallest_angle);
  const FrameOptions glides{.geomorph = &loaded.glides};
  FrameOptions by_aspect = glides, by_angle = glides;
  by_aspect.second_pass_criterion = SecondPassCriterion::aspect_ratio;
  SurfaceFrameBuilder aspect_frames(loaded.morph, by_aspect), angle_frames(loaded.morph, by_angle);
  for (const double t : {0.0, 1.0}) {
    EXPECT_TRUE(testing::identical(angle_frames.frame_at(t).mesh, aspect_frames.frame_at(t).mesh));
  }
  for (const double t : {0.25, 0.5, 0.75}) {
    SCOPED_TRACE(::testing::Message() << "t=" << t);
    const Frame angle = angle_frames.frame_at(t), aspect = aspect_frames.frame_at(t);
    EXPECT_EQ(angle.mesh.positions, aspect.mesh.positions) << "the pass moves no vertex";
    EXPECT_TRUE(testing::identical(angle.mesh, loaded.frame_at(t).mesh));
    const std::vector<double> a = smallest_angles(angle.mesh), b = smallest_angles(aspect.mesh);
    // Measured (1st percentile, degrees): 5.57 against 3.19, 4.48 against 2.65, 3.44 against
    // 2.32. (The smallest angle is not better in every frame: 1.67 against 0.49, 0.91 against
    // 0.53, but 0.27 against 0.41 at t = 0.75; docs/frame-quality.md.)
    EXPECT_GT(percentile(a, 0.01), 1.3 * percentile(b, 0.01));
  }
}

TEST(OverlaySwap, SwapsAFlatSliverPairOnlyWhereTheSurfaceStaysAndTheEdgeIsNew) {
  // The quadrilateral a (0,0), y (1,-0.05), b (2,0), x (1,0.05) split by its long diagonal
  // a-b into two slivers; the short one x-y is far better. Lifting x and y off the plane by
  // 0.02 (twice the bound, 0.1 |x - y|) makes a-b a valley that the swap would fill.
  auto run = [](double lift, bool elsewhere, std::vector<Face>& faces) {
    const std::vector<Vec3> points = {{0, 0, 0}, {2, 0, 0}, {1, 0.05, lift}, {1, -0.05, lift}};
    faces = {{0, 1, 2}, {1, 0, 3}};  // (a, b, x), (b, a, y)
    return swap_flat_overlay_edges(
        faces, [&](int label) { return points[label]; }, [&](int, int) { return elsewhere; });
  };
  std::vector<Face> faces;
  EXPECT_EQ(run(0.0, false, faces), 1);
  EXPECT_EQ(faces, (std::vector<Face>{{2, 0, 3}, {2, 3, 1}}));  // (x, a, y), (x, y, b)
  EXPECT_EQ(run(0.0, true, faces), 0) << "the new edge is already in the frame";
  EXPECT_EQ(run(0.02, false, faces), 0) << "a ridge: the swap would move the surface";
  // Crossing labels (< 0) work the same; a boundary edge (one face) is never swapped.
  const std::vector<Vec3> points = {{0, 0, 0}, {2, 0, 0}, {1, 0.05, 0}};
  std::vector<Face> one = {{0, 1, ~0}};
  EXPECT_EQ(swap_flat_overlay_edges(
                one, [&](int label) { return label >= 0 ? points[label] : points[2]; },
                [](int, int) { return false; }),
            0);
}

TEST(OverlaySwap, ConsistentSwapsKeepTheNormals) {
  const Vec3 x(1, 1, 0), p(0, 0, 0), y(1, -1, 0), q(2, 0, 0);  // a convex square
  EXPECT_TRUE(is_consistent_swap(x, p, y, q));
  // Non-convex at p (p moved past the new diagonal): one new triangle turns over.
  EXPECT_FALSE(is_consistent_swap(x, Vec3(1.5, 0, 0), y, q));
}

}  // namespace
}  // namespace metamorph
