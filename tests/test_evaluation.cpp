// `metamorph eval` on made-up sequences whose answers are known in closed form: a shrinking
// octahedral sphere (volume, area, step), two spheres passing through each other
// (self-intersections exactly in the middle frames), a rigidly moving mesh (zero distortion),
// angles of known triangles; then a real morph folder (rest shapes from morph.morph) and the
// one-line errors.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>

#include "evaluation/angle_statistics.h"
#include "evaluation/conformal_distortion.h"
#include "evaluation/evaluation_report.h"
#include "evaluation/morph_evaluation.h"
#include "io/mesh_io.h"
#include "mesh/generate.h"
#include "support.h"
#include "transform/motion_plan.h"

namespace metamorph::testing {
namespace {
namespace fs = std::filesystem;

/// The octahedron of circumradius r with every face split 4:1 `levels` times, flat: its volume
/// is 4/3 r^3 and its area 4 sqrt(3) r^2 whatever the level, and every angle is 60 degrees.
TriangleMesh octahedron(double r, int levels) {
  TriangleMesh m;
  m.positions = {{r, 0, 0}, {-r, 0, 0}, {0, r, 0}, {0, -r, 0}, {0, 0, r}, {0, 0, -r}};
  m.faces = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
             {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<int, int>, int> midpoint;
    auto mid = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      const auto [it, fresh] = midpoint.emplace(key, m.num_vertices());
      if (fresh) m.positions.push_back(0.5 * (m.positions[a] + m.positions[b]));
      return it->second;
    };
    std::vector<Face> faces;
    for (const Face& f : m.faces) {
      const int ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
      faces.insert(faces.end(), {{f[0], ab, ca}, {ab, f[1], bc}, {ca, bc, f[2]}, {ab, bc, ca}});
    }
    m.faces = std::move(faces);
  }
  return m;
}

TriangleMesh transformed(TriangleMesh m, const Eigen::Matrix3d& linear, const Vec3& shift) {
  for (Vec3& p : m.positions) p = linear * p + shift;
  return m;
}

TriangleMesh joined(const TriangleMesh& a, const TriangleMesh& b) {
  TriangleMesh m = a;
  m.positions.insert(m.positions.end(), b.positions.begin(), b.positions.end());
  for (const Face& f : b.faces)
    m.faces.push_back({f[0] + a.num_vertices(), f[1] + a.num_vertices(), f[2] + a.num_vertices()});
  return m;
}

class Evaluation : public ::testing::Test {
 protected:
  /// A folder as `metamorph morph` writes it (frames and stats.json; no morph.morph).
  fs::path write_sequence(const std::string& name, int intervals,
                          const std::function<TriangleMesh(double)>& frame_at) {
    const fs::path dir = scratch_.path() / name;
    fs::create_directories(dir);
    nlohmann::json stats = {{"method", "overlay"}, {"frames", nlohmann::json::array()}};
    for (int k = 0; k <= intervals; ++k) {
      const double t = k == intervals ? 1.0 : static_cast<double>(k) / intervals;
      char file[32];
      std::snprintf(file, sizeof file, "frame_%04d.ply", k);
      write_mesh(dir / file, frame_at(t));
      stats["frames"].push_back({{"t", t}});
    }
    std::ofstream(dir / "stats.json") << stats.dump();
    return dir;
  }
  ScratchFolder scratch_{"metamorph_eval"};
};

TEST_F(Evaluation, ShrinkingSphereHasItsClosedFormVolumeAreaAndStep) {
  auto radius = [](double t) { return 1.0 - 0.5 * t; };
  const fs::path dir = write_sequence("shrink", 10, [&](double t) {
    return transformed(octahedron(1.0, 3), radius(t) * Eigen::Matrix3d::Identity(), Vec3::Zero());
  });
  const MorphEvaluation e = evaluate_morph_folder(dir);
  ASSERT_EQ(e.frames.size(), 11u);
  EXPECT_EQ(e.rest, RestSource::fixed_connectivity);
  EXPECT_NEAR(e.diagonal, 2.0 * std::sqrt(3.0), 1e-12);
  for (const FrameEvaluation& f : e.frames) {
    const double r = radius(f.t);
    SCOPED_TRACE(f.t);
    EXPECT_TRUE(f.shape.closed);
    EXPECT_NEAR(f.shape.volume, 4.0 / 3.0 * r * r * r, 1e-12);
    EXPECT_NEAR(f.shape.area, 4.0 * std::sqrt(3.0) * r * r, 1e-12);
    ASSERT_TRUE(f.volume_blend);
    EXPECT_NEAR(*f.volume_blend, 4.0 / 3.0 * ((1.0 - f.t) + f.t * 0.125), 1e-12);
    EXPECT_NEAR(f.area_blend, 4.0 * std::sqrt(3.0) * ((1.0 - f.t) + f.t * 0.25), 1e-12);
    EXPECT_EQ(f.intersections.pairs, 0);
    EXPECT_NEAR(f.angles.min_degrees, 60.0, 1e-9);
    EXPECT_NEAR(f.angles.p1_degrees, 60.0, 1e-9);
    ASSERT_TRUE(f.distortion);  // a uniform scaling is conformal
    EXPECT_LT(f.distortion->p99, 1e-12);
    EXPECT_EQ(f.distortion->degenerate, 0);
    // The Hausdorff distance of two concentric octahedra: a corner of the larger is r - r' from
    // the smaller's corner, its nearest point (the face points are only (r - r') / sqrt(3)).
    const double previous = f.t == 0.0 ? r : radius(f.t - 0.1);
    EXPECT_NEAR(f.step * e.diagonal, previous - r, 1e-12);
  }
}

TEST_F(Evaluation, SpheresPassingThroughEachOtherIntersectExactlyInTheMiddleFrames) {
  // Two convex spheres inside the unit ball, moving along x: centres 6 |1 - 2t| apart (and 0.2
  // in y, so that they never coincide). Disjoint beyond 2, crossing below.
  const TriangleMesh sphere = make_random_closed(300, 7, ClosedShape::sphere);
  const fs::path dir = write_sequence("pass", 10, [&](double t) {
    const double c = 3.0 * (1.0 - 2.0 * t);
    const Eigen::Matrix3d id = Eigen::Matrix3d::Identity();
    return joined(transformed(sphere, id, {-c, 0.1, 0}), transformed(sphere, id, {c, -0.1, 0}));
  });
  const MorphEvaluation e = evaluate_morph_folder(dir);
  for (const FrameEvaluation& f : e.frames) {
    const double gap = 6.0 * std::abs(1.0 - 2.0 * f.t);
    SCOPED_TRACE(f.t);
    if (gap > 2.0)
      EXPECT_EQ(f.intersections.pairs, 0);
    else
      EXPECT_GT(f.intersections.pairs, 0);
    EXPECT_LT(f.distortion->p99, 1e-12);  // a translation
  }
  const nlohmann::json summary = evaluation_json(e)["summary"];
  EXPECT_EQ(summary["frames_with_self_intersections"], 3);  // t = 0.4, 0.5, 0.6
}

TEST_F(Evaluation, RigidMotionHasNoDistortionAndKeepsVolume) {
  const TriangleMesh blob = make_random_closed(400, 3, ClosedShape::blobby);
  const fs::path dir = write_sequence("rigid", 8, [&](double t) {
    const Eigen::Matrix3d turn = Eigen::AngleAxisd(2.5 * t, Vec3(1, 2, 3).normalized()).matrix();
    return transformed(blob, turn, {4.0 * t, -t, 2.0 * t});
  });
  const MorphEvaluation e = evaluate_morph_folder(dir);
  for (const FrameEvaluation& f : e.frames) {
    EXPECT_LT(f.distortion->max, 1e-9) << f.t;
    EXPECT_NEAR(f.shape.volume / *f.volume_blend, 1.0, 1e-12) << f.t;
    EXPECT_NEAR(f.shape.area / f.area_blend, 1.0, 1e-12) << f.t;
  }
}

TEST(EvaluationMeasures, AnglesOfKnownTriangles) {
  // A 30-60-90 triangle and 99 equilateral ones: min 30; the 1st percentile (nearest rank 0.99
  // of 100 sorted values, the first) 30 too; with 199 equilateral ones, rank 1.99 -> 60.
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {std::sqrt(3.0), 0, 0}, {0, 1, 0}};
  m.faces = {{0, 1, 2}};
  auto add_equilateral = [&](int count) {
    for (int i = 0; i < count; ++i) {
      const int base = m.num_vertices();
      m.positions.insert(m.positions.end(),
                         {{0, 0, 1.0 + i}, {1, 0, 1.0 + i}, {0.5, std::sqrt(0.75), 1.0 + i}});
      m.faces.push_back({base, base + 1, base + 2});
    }
  };
  add_equilateral(99);
  AngleStatistics a = measure_angles(m);
  EXPECT_NEAR(a.min_degrees, 30.0, 1e-12);
  EXPECT_NEAR(a.p1_degrees, 30.0, 1e-12);
  add_equilateral(100);
  a = measure_angles(m);
  EXPECT_NEAR(a.min_degrees, 30.0, 1e-12);
  EXPECT_NEAR(a.p1_degrees, 60.0, 1e-12);
}

TEST(EvaluationMeasures, ConformalDistortionOfAStretch) {
  // Stretching by 2 along x: singular values 2 and 1, (2 - 1)^2 / 2 = 0.5, in any orientation.
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(0.3, 0.8, 0);
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(1.1, Vec3(0.2, -1, 0.4).normalized()).matrix();
  const Eigen::Vector3d s(2, 1, 1);
  auto map = [&](const Vec3& p) { return Vec3(turn * s.cwiseProduct(p) + Vec3(5, 1, 2)); };
  EXPECT_NEAR(conformal_distortion(a, b, c, map(a), map(b), map(c)), 0.5, 1e-12);
  EXPECT_NEAR(conformal_distortion(a, b, c, 3.0 * a, 3.0 * b, 3.0 * c), 0.0, 1e-12);
  EXPECT_LT(conformal_distortion(a, b, 2.0 * b, a, b, c), 0.0);  // degenerate rest
}

/// The frame of `plan` at t, every vertex from its point on `source` to the same vertex's on
/// `target`.
TriangleMesh frame_of(const MotionPlan& plan, const TriangleMesh& source,
                      const TriangleMesh& target, double t) {
  const MotionFrame motion = plan.frame(t);
  TriangleMesh m = source;
  for (int v = 0; v < m.num_vertices(); ++v)
    m.positions[v] = motion.position(source.positions[v], target.positions[v]);
  return m;
}

// Issue 18 asks for a default whose median distortion is below linear's in every interior
// frame. Against the nearer end in t (the measure docs/evaluation.md defines), that cannot hold
// for a shape blend that is even in t when the ends differ in size: the straight blend
// (1 - t) a + t b of a shape a and a k times smaller b is, up to a similarity, the blend of the
// normalized shapes with weight u = t b / ((1 - t) a + t b) (1/(1 + k) at t = 1/2), so it keeps
// the larger shape until late, measures almost nothing on the larger end's half and much on the
// other. Known answer: a sphere and a 2:1 stretched copy of it 5 times smaller.
TEST(EvaluationMeasures, NearerEndDistortionFavoursTheStraightBlendOnTheLargerEndsHalf) {
  const TriangleMesh big = octahedron(1.0, 2);
  const TriangleMesh small =
      transformed(big, Eigen::Vector3d(0.4, 0.2, 0.2).asDiagonal(), Vec3(3, 0, 0));
  MotionPlan even;  // `rigid` without a turn: normalized shapes blended with weight t
  even.interpolation = Interpolation::rigid;
  even.source_placement = shape_placement(big.positions);
  even.target_placement = shape_placement(small.positions);
  const double a = even.source_placement.size, b = even.target_placement.size;
  const MotionPlan& straight = *linear_motion();
  auto median = [&](const MotionPlan& plan, double t, const TriangleMesh& rest) {
    return measure_distortion(frame_of(plan, big, small, t), rest.positions).median;
  };
  for (const double t : {0.3, 0.5, 0.7}) {
    const double u = t * b / ((1.0 - t) * a + t * b);
    EXPECT_NEAR(median(straight, t, big), median(even, u, big), 1e-9) << t;
  }
  // Source half: the straight blend is the big shape scaled, far below the even blend...
  EXPECT_LT(median(straight, 0.5, big), 0.4 * median(even, 0.5, big));
  // ...target half: far above it. Neither is lower in every frame.
  EXPECT_GT(median(straight, 0.55, small), 2.0 * median(even, 0.55, small));
}

TEST_F(Evaluation, RealMorphFolderUsesTheMorphFileAndWritesJsonAndPlots) {
  write_mesh(scratch_.path() / "a.off", make_random_closed(200, 11, ClosedShape::blobby));
  write_mesh(scratch_.path() / "b.off", make_random_closed(260, 12, ClosedShape::ellipsoid));
  const std::string out = (scratch_.path() / "morph").string();
  std::string log;
  ASSERT_EQ(run_cli("morph " + (scratch_.path() / "a.off").string() + " " +
                        (scratch_.path() / "b.off").string() + " -o " + out + " --frames 8 -q",
                    log),
            0)
      << log;
  ASSERT_EQ(run_cli("eval " + out + " -q", log), 0) << log;
  std::ifstream in(fs::path(out) / "eval.json");
  const nlohmann::json json = nlohmann::json::parse(in);
  EXPECT_EQ(json["rest_shapes"], "morph.morph trajectory end points");
  ASSERT_EQ(json["per_frame"].size(), 9u);
  // The ends are their own rest shapes; the morph deforms in between.
  EXPECT_EQ(json["per_frame"][0]["distortion"]["max"], 0.0);
  EXPECT_EQ(json["per_frame"][8]["distortion"]["max"], 0.0);
  EXPECT_GT(json["per_frame"][4]["distortion"]["median"].get<double>(), 0.0);
  EXPECT_EQ(json["per_frame"][0]["volume_ratio"], 1.0);
  for (const fs::path& plot : plot_files(fs::path(out) / "eval.json")) {
    std::ifstream svg(plot);
    const std::string text((std::istreambuf_iterator<char>(svg)), {});
    EXPECT_NE(text.find("<polyline"), std::string::npos) << plot;
  }
  // Again without --force: refused, the outputs kept; with --force: replaced.
  EXPECT_EQ(run_cli("eval " + out + " -q", log), 1) << log;
  EXPECT_NE(log.find("eval.json"), std::string::npos) << log;
  EXPECT_EQ(run_cli("eval " + out + " -q --force -o " + out + "/other.json", log), 0) << log;
  EXPECT_TRUE(fs::exists(fs::path(out) / "other_step.svg"));
  // A frame that is not the morph file's: its vertex ids would be wrong, so refused.
  write_mesh(fs::path(out) / "frame_0003.ply", read_mesh(fs::path(out) / "frame_0004.ply"));
  EXPECT_EQ(run_cli("eval " + out + " -q --force", log), 1);
  EXPECT_NE(log.find("frame_0003.ply: is not the frame morph.morph makes"), std::string::npos)
      << log;
}

TEST_F(Evaluation, BadFoldersAreOneLineErrors) {
  const fs::path empty = scratch_.path() / "empty";
  fs::create_directories(empty);
  const fs::path glb = write_sequence("glb", 2, [](double) { return octahedron(1, 0); });
  fs::remove(glb / "frame_0001.ply");
  const fs::path broken = write_sequence("broken", 2, [](double) { return octahedron(1, 0); });
  std::ofstream(broken / "stats.json") << "{\"frames\": [";
  struct Case {
    std::string args, fragment;
  } cases[] = {
      {"eval " + (scratch_.path() / "missing").string(), "missing: not a folder"},
      {"eval " + empty.string(), "stats.json: not found"},
      {"eval " + glb.string(), "no frame file for t = 0.5"},
      {"eval " + broken.string(), "stats.json: not valid JSON"},
  };
  for (const Case& c : cases) {
    std::string out;
    EXPECT_EQ(run_cli(c.args, out), 1) << c.args << "\n" << out;
    EXPECT_NE(out.find(c.fragment), std::string::npos) << out;
    EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
    EXPECT_FALSE(fs::exists(fs::path(c.args.substr(5)) / "eval.json"));
  }
}

}  // namespace
}  // namespace metamorph::testing
