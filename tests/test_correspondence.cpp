// The correspondence stage (src/correspondence/): the Laplacian and its spectrum against known
// answers, and dense maps against ground truth made by construction (a rotated and scaled copy,
// a remeshed copy, a mirrored copy that must not be matched reflected), seeds, `match`.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/errors.h"
#include "correspondence/affine_alignment.h"
#include "correspondence/candidate_maps.h"
#include "correspondence/correspondence.h"
#include "correspondence/correspondence_files.h"
#include "correspondence/laplace_beltrami.h"
#include "correspondence/map_orientation.h"
#include "correspondence/mesh_proxy.h"
#include "correspondence/nonrigid_refinement.h"
#include "io/mesh_io.h"
#include "io/pairs_file.h"
#include "mesh/generate.h"
#include "support.h"

namespace metamorph {
namespace {

namespace fs = std::filesystem;

double diagonal(const TriangleMesh& m) {
  Vec3 lo = m.positions[0], hi = lo;
  for (const Vec3& p : m.positions) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  return (hi - lo).norm();
}

/// Median distance of each mapped source vertex to its true image, / target diagonal.
double median_error(const TriangleMesh& target, const std::vector<int>& map,
                    const std::vector<Vec3>& truth) {
  std::vector<double> e;
  for (std::size_t v = 0; v < map.size(); ++v)
    e.push_back((target.positions[map[v]] - truth[v]).norm());
  std::nth_element(e.begin(), e.begin() + e.size() / 2, e.end());
  return e[e.size() / 2] / diagonal(target);
}

TEST(Laplacian, CotangentWeightsAndLumpedMassOfARightTriangle) {
  TriangleMesh m;
  m.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  m.faces = {{0, 1, 2}};
  const CotanLaplacian l = cotan_laplacian(m);
  // The hypotenuse faces the right angle (cot 90 = 0); the legs face 45 degrees (cot 1).
  EXPECT_NEAR(l.stiffness.coeff(1, 2), 0.0, 1e-12);
  EXPECT_NEAR(l.stiffness.coeff(0, 1), -0.5, 1e-12);
  EXPECT_NEAR(l.stiffness.coeff(0, 2), -0.5, 1e-12);
  EXPECT_NEAR(l.stiffness.coeff(0, 0), 1.0, 1e-12);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(l.mass[i], 1.0 / 6.0, 1e-12);
    double row = 0.0;
    for (int j = 0; j < 3; ++j) row += l.stiffness.coeff(i, j);
    EXPECT_NEAR(row, 0.0, 1e-12);
  }
}

TEST(Laplacian, SphereSpectrumHasMultiplicitiesOneThreeFive) {
  const TriangleMesh sphere = make_random_closed(2000, 7, ClosedShape::sphere);
  const CotanLaplacian l = cotan_laplacian(sphere);
  const Spectrum s = laplace_spectrum(l, 9);
  // Unit sphere: l (l + 1) with multiplicity 2l + 1: 0; 2, 2, 2; 6 x 5.
  EXPECT_NEAR(s.values[0], 0.0, 1e-6);
  for (int i = 1; i <= 3; ++i) EXPECT_NEAR(s.values[i], 2.0, 0.05) << i;
  for (int i = 4; i <= 8; ++i) EXPECT_NEAR(s.values[i], 6.0, 0.15) << i;
  // M-orthonormal.
  const Eigen::MatrixXd gram = s.vectors.transpose() * l.mass.asDiagonal() * s.vectors;
  EXPECT_LT((gram - Eigen::MatrixXd::Identity(9, 9)).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(Proxy, MapsEveryFullVertexToANearbyProxyVertex) {
  const TriangleMesh mesh = make_random_closed(8000, 3, ClosedShape::blobby);
  const MeshProxy proxy = make_proxy(mesh, {.vertices = 1000});
  EXPECT_LE(proxy.mesh.num_vertices(), 1100);
  EXPECT_GE(proxy.mesh.num_vertices(), 800);
  ASSERT_EQ(proxy.of_full.size(), mesh.positions.size());
  double worst = 0.0;
  for (int v = 0; v < mesh.num_vertices(); ++v)
    worst = std::max(worst, (proxy.mesh.positions[proxy.of_full[v]] - mesh.positions[v]).norm());
  EXPECT_LT(worst / diagonal(mesh), 0.1);
  for (int p = 0; p < proxy.mesh.num_vertices(); ++p)
    EXPECT_EQ(mesh.positions[proxy.full_of[p]], proxy.mesh.positions[p]);
}

TEST(Correspondence, RotatedScaledCopyIsMatchedAlmostExactly) {
  const TriangleMesh source = make_random_closed(2000, 11, ClosedShape::blobby);
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(0.9, Vec3(1, 2, 3).normalized())).toRotationMatrix();
  TriangleMesh target = source;
  std::vector<Vec3> truth;
  for (Vec3& p : target.positions) p = 3.5 * (r * p) + Vec3(10, -4, 2), truth.push_back(p);
  const Correspondence c = find_correspondence(source, target);
  EXPECT_LT(median_error(target, c.dense, truth), 0.02);
  EXPECT_LT(flipped_fraction(source, target, c.dense), 0.2);
  EXPECT_GE(c.features.size(), 4u);
}

TEST(Correspondence, RemeshedCopyIsMatchedWithoutReflection) {
  const TriangleMesh source = make_random_closed(3000, 5, ClosedShape::blobby);
  // A different connectivity on the same surface: the quadric simplification of the source.
  const TriangleMesh target = make_proxy(source, {.vertices = 1800}).mesh;
  const Correspondence c = find_correspondence(source, target);
  EXPECT_LT(median_error(target, c.dense, source.positions), 0.02);
  EXPECT_LT(flipped_fraction(source, target, c.dense), 0.2);
}

// A sphere with two alike arms (generated `blobby` seed 1, the CTest ground-truth shape) is
// nearly symmetric under a half turn: the right map and its turned twin have the same geodesic
// distortion, and only the small asymmetries tell them apart (the remeshed copy was matched
// turned round, dense median 0.42, before the ranking looked at them).
TEST(Correspondence, RemeshedNearlySymmetricShapeIsNotMatchedToItsTwin) {
  const TriangleMesh source = make_random_closed(1500, 1, ClosedShape::blobby);
  const TriangleMesh target = make_proxy(source, {.vertices = 750}).mesh;
  const Correspondence c = find_correspondence(source, target);
  EXPECT_LT(median_error(target, c.dense, source.positions), 0.03);
}

// A copy bent and stretched by a smooth field (same vertices: the truth is the identity), and a
// map that is right part for part but slid by a smooth field of 5 % of the diagonal, as a
// spectral map of two shapes in different proportions is: the deformation pulls it back
// (nonrigid_refinement.h), and keeps the orientation.
TEST(NonrigidRefinement, PullsASlidMapBackOntoADeformedCopy) {
  const TriangleMesh source = make_random_closed(1500, 3, ClosedShape::blobby);
  const double d = diagonal(source);
  TriangleMesh target = source;
  for (Vec3& p : target.positions)
    p = Vec3(p.x() + 0.8 * p.x() * p.x() / d, 1.3 * p.y() + 0.5 * p.x() * p.x() / d, p.z());
  const double dt = diagonal(target);
  std::vector<Vec3> slid;
  for (const Vec3& p : target.positions)
    slid.push_back(p + 0.05 * dt * Vec3(std::sin(6.0 * p.y() / dt), std::cos(6.0 * p.z() / dt), 0));
  const std::vector<int> map = nearest_points(target.positions, slid);
  const SpectralShape src = make_spectral_shape(source);
  const SpectralShape tgt = make_spectral_shape(target);
  ASSERT_EQ(src.proxy.mesh.num_vertices(), source.num_vertices());  // its own proxy
  const double before = median_error(target, map, target.positions);
  const std::vector<int> refined = refine_nonrigid(src, tgt, map).map;
  const double after = median_error(target, refined, target.positions);
  EXPECT_GT(before, 0.03);
  // (0.042 -> 0.014 measured; a nearest-vertex map cannot do much better than half an edge)
  EXPECT_LT(after, std::min(0.02, before / 2)) << "before " << before;
  EXPECT_LT(flipped_fraction(source, target, refined), 0.2);
}

// A landmark of the refinement (a matched tip) moves the map where the surfaces alone do not:
// the source's farthest vertex along x, on a copy of itself, is pulled onto a target vertex 4 %
// of the diagonal from its true image, and the map follows; a landmark whose source vertex lies
// nearer a rival target vertex than its own partner does not pull (nonrigid_refinement.h).
struct LandmarkCase {
  TriangleMesh mesh;
  SpectralShape shape;
  int tip = 0, partner = 0;
};
LandmarkCase landmark_case() {
  LandmarkCase c{make_random_closed(1500, 3, ClosedShape::blobby), {}, 0, 0};
  c.shape = make_spectral_shape(c.mesh);
  const std::vector<Vec3>& p = c.mesh.positions;
  for (std::size_t v = 0; v < p.size(); ++v)
    if (p[v].x() > p[c.tip].x()) c.tip = static_cast<int>(v);
  // The partner: the vertex nearest to 4 % of the diagonal from the tip, across the surface.
  const double want = 0.04 * diagonal(c.mesh);
  double best = 1e300;
  for (std::size_t v = 0; v < p.size(); ++v)
    if (const double miss = std::abs((p[v] - p[c.tip]).norm() - want); miss < best)
      best = miss, c.partner = static_cast<int>(v);
  return c;
}

TEST(NonrigidRefinement, LandmarkPullsItsSourceVertexOntoItsPartner) {
  const LandmarkCase c = landmark_case();
  std::vector<int> identity(c.mesh.positions.size());
  for (std::size_t v = 0; v < identity.size(); ++v) identity[v] = static_cast<int>(v);
  const double d = diagonal(c.mesh);
  const std::vector<Vec3>& p = c.mesh.positions;
  const RefinedMap free = refine_nonrigid(c.shape, c.shape, identity);
  const RefinedMap pulled = refine_nonrigid(c.shape, c.shape, identity, {{c.tip, c.partner}});
  EXPECT_LT((p[free.map[c.tip]] - p[c.tip]).norm(), 0.01 * d);
  EXPECT_LT((p[pulled.map[c.tip]] - p[c.partner]).norm(), 0.015 * d)
      << "the tip lands " << (p[pulled.map[c.tip]] - p[c.tip]).norm() / d << " from itself";
  // Before the landmark stages the surfaces alone decide: the tip is still on itself.
  EXPECT_LT((p[pulled.unpulled[c.tip]] - p[c.tip]).norm(), 0.01 * d);
}

TEST(NonrigidRefinement, LandmarkNearerARivalDoesNotPull) {
  const LandmarkCase c = landmark_case();
  std::vector<int> identity(c.mesh.positions.size());
  for (std::size_t v = 0; v < identity.size(); ++v) identity[v] = static_cast<int>(v);
  const std::vector<Vec3>& p = c.mesh.positions;
  // The tip itself is the rival: the deformed tip lies on it, nearer than to the partner.
  Landmark l{c.tip, c.partner};
  l.rivals = {c.tip};
  const RefinedMap r = refine_nonrigid(c.shape, c.shape, identity, {l});
  EXPECT_LT((p[r.map[c.tip]] - p[c.tip]).norm(), 0.01 * diagonal(c.mesh));
}

Candidate scored(std::string method, double flipped, double distortion, double descriptors,
                 double rigid) {
  Candidate c;
  c.method = std::move(method);
  c.flipped = flipped;
  c.distortion = distortion;
  c.descriptor_error = descriptors;
  c.rigid_residual = rigid;
  return c;
}

std::vector<std::string> ranked_methods(const std::vector<Candidate>& candidates) {
  std::vector<std::string> out;
  for (const Candidate* c : rank(candidates)) out.push_back(c->method);
  return out;
}

TEST(CandidateRanking, AlikeDistortionsAreDecidedByDescriptorsWhenTheyCompare) {
  // The values of the remeshed blobby copy: the twin has the (insignificantly) lower distortion.
  const std::vector<Candidate> candidates = {
      scored("twin", 0.02, 0.0202, 0.125, 0.010), scored("right", 0.02, 0.0208, 0.117, 0.001),
      scored("far", 0.02, 0.0500, 0.100, 0.001), scored("reflection", 0.6, 0.0100, 0.1, 0.0)};
  EXPECT_EQ(ranked_methods(candidates), (std::vector<std::string>{"right", "twin", "far"}));
}

TEST(CandidateRanking, FarFromIsometricPairsAreDecidedByTheRigidResidual) {
  // Signatures that differ by more than half their size (pig -> triceratops) say little point by
  // point: the shapes' rigid overlap decides.
  const std::vector<Candidate> candidates = {scored("fit 2", 0.1, 0.125, 0.74, 0.071),
                                             scored("fit 1", 0.1, 0.118, 0.76, 0.066)};
  EXPECT_EQ(ranked_methods(candidates), (std::vector<std::string>{"fit 1", "fit 2"}));
}

TEST(CandidateRanking, AStretchedCopyIsDecidedByHowAffineTheMapsAre) {
  // The values of venus against a copy stretched 1.25 x 1 x 0.85 (docs/correspondence.md,
  // "Stretched copies"): the turned map has the lower distortion and descriptor error, the
  // right one is affine to within the snap to the target's vertices (floor 0.021).
  std::vector<Candidate> candidates = {scored("turned", 0.05, 0.033, 0.175, 0.070),
                                       scored("right", 0.03, 0.036, 0.189, 0.072)};
  candidates[0].affine_residual = 0.067;
  candidates[1].affine_residual = 0.015;
  EXPECT_EQ(ranked_methods(candidates), (std::vector<std::string>{"turned", "right"}));
  std::vector<std::string> by_affinity;
  for (const Candidate* c : rank(candidates, 0.021)) by_affinity.push_back(c->method);
  EXPECT_EQ(by_affinity, (std::vector<std::string>{"right", "turned"}));
}

/// x -> rotation (stretch along x) x: an orientation-preserving affine map.
Eigen::Matrix3d stretch_and_turn(double stretch, double angle) {
  return Eigen::AngleAxisd(angle, Vec3(1, 2, 3).normalized()).toRotationMatrix() *
         Vec3(stretch, 1.0, 1.0).asDiagonal();
}

TEST(AffineIcp, BringsAStretchedCopyStartedTurnedOntoItself) {
  const TriangleMesh source = make_random_closed(1500, 3, ClosedShape::blobby);
  TriangleMesh target = source;
  const Eigen::Matrix3d a = stretch_and_turn(1.5, 0.4);
  for (Vec3& p : target.positions) p = a * p;
  // The start: the source put in by the stretch but turned by 20 degrees about the target's z.
  const Eigen::Matrix3d off = Eigen::AngleAxisd(0.35, Vec3::UnitZ()).toRotationMatrix() * a;
  std::vector<Vec3> start;
  for (const Vec3& p : source.positions) start.push_back(off * p);
  std::vector<Vec3> normals(target.positions.size(), Vec3::Zero());
  for (const Face& f : target.faces)
    for (int v : f)
      normals[v] += (target.positions[f[1]] - target.positions[f[0]])
                        .cross(target.positions[f[2]] - target.positions[f[0]]);
  for (Vec3& n : normals) n.normalize();
  const Eigen::Matrix4d fit = affine_icp(start, target.positions, normals);
  EXPECT_GT((fit.topLeftCorner<3, 3>().determinant()), 0.0);
  std::vector<Vec3> moved = start;
  for (Vec3& p : moved) p = fit.topLeftCorner<3, 3>() * p + fit.topRightCorner<3, 1>();
  std::vector<double> before, after;
  for (std::size_t v = 0; v < moved.size(); ++v) {
    before.push_back((start[v] - target.positions[v]).norm() / diagonal(target));
    after.push_back((moved[v] - target.positions[v]).norm() / diagonal(target));
  }
  std::sort(before.begin(), before.end());
  std::sort(after.begin(), after.end());
  EXPECT_GT(before[before.size() / 2], 0.05);
  EXPECT_LT(after[after.size() / 2], 0.005) << "before " << before[before.size() / 2];
}

TEST(Correspondence, StretchedTurnedCopyIsMatchedAlmostExactly) {
  const TriangleMesh source = make_random_closed(2000, 11, ClosedShape::blobby);
  TriangleMesh target = source;
  const Eigen::Matrix3d a = stretch_and_turn(1.5, 0.9);
  std::vector<Vec3> truth;
  for (Vec3& p : target.positions) p = a * p + Vec3(3, 0, -1), truth.push_back(p);
  const Correspondence c = find_correspondence(source, target);
  EXPECT_LT(median_error(target, c.dense, truth), 0.02);
  EXPECT_FALSE(c.unsure) << c.reason;
}

TEST(Correspondence, MirroredCopyIsNeverMatchedReflected) {
  const TriangleMesh source = make_random_closed(2000, 13, ClosedShape::blobby);
  TriangleMesh target = source;
  for (Vec3& p : target.positions) p.x() = -p.x();
  for (Face& f : target.faces) std::swap(f[1], f[2]);  // outward normals again
  const Correspondence c = find_correspondence(source, target);
  // The point-for-point mirror is a reflection: whatever is returned must not be one (or be
  // flagged).
  const double flipped = flipped_fraction(source, target, c.dense);
  EXPECT_TRUE(flipped < 0.5 || c.unsure) << flipped;
  EXPECT_GT(median_error(target, c.dense, target.positions), 0.0);
}

TEST(Correspondence, SeedsThatContradictEachOtherAreRefusedNamingThem) {
  const TriangleMesh source = make_random_closed(1500, 17, ClosedShape::blobby);
  const TriangleMesh target = source;
  // Two source vertices of one face (the same place) sent to opposite ends of the target.
  const int a = source.faces[0][0], b = source.faces[0][1];
  int far = 0;
  for (int v = 0; v < target.num_vertices(); ++v)
    if ((target.positions[v] - target.positions[a]).norm() >
        (target.positions[far] - target.positions[a]).norm())
      far = v;
  CorrespondenceOptions options;
  options.seeds = {{a, a}, {b, far}};
  options.seeds_file = "seeds.pairs";
  try {
    find_correspondence(source, target, options);
    FAIL() << "contradicting seeds were accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("seeds.pairs"), std::string::npos) << what;
    EXPECT_NE(what.find("pair 0"), std::string::npos) << what;  // 0-based, as everywhere
    EXPECT_NE(what.find("pair 1"), std::string::npos) << what;
  }
}

TEST(Correspondence, OneSeedIsKeptAsAFeature) {
  const TriangleMesh source = make_random_closed(2000, 19, ClosedShape::blobby);
  const TriangleMesh target = source;
  CorrespondenceOptions options;
  options.seeds = {{42, 42}};
  const Correspondence c = find_correspondence(source, target, options);
  ASSERT_FALSE(c.features.empty());
  EXPECT_EQ(c.features[0].source, 42);
  EXPECT_EQ(c.features[0].target, 42);
  EXPECT_LT(median_error(target, c.dense, target.positions), 0.02);
}

// A seed the surfaces do not agree with (onto a vertex 4 % of the diagonal from the true image,
// on a copy): the dense map keeps it, because the seeds pull the refinement (round 5; before, the
// dense map followed the surfaces and missed the user's pair by that much).
TEST(Correspondence, OneSeedIsKeptByTheDenseMap) {
  const LandmarkCase c = landmark_case();
  CorrespondenceOptions options;
  options.seeds = {{c.tip, c.partner}};
  const Correspondence result = find_correspondence(c.mesh, c.mesh, options);
  const std::vector<Vec3>& p = c.mesh.positions;
  EXPECT_LT((p[result.dense[c.tip]] - p[c.partner]).norm(), 0.015 * diagonal(c.mesh))
      << "the seed lands " << (p[result.dense[c.tip]] - p[c.tip]).norm() / diagonal(c.mesh)
      << " from its own position";
}

// One seed that no candidate map keeps: pig -> triceratops with only its snout on the nose horn
// (examples/pig-triceratops.pairs' first pair; every candidate sends the snout 0.10-0.84 of the
// diameter away). A single point cannot ask for a reflection, so it is not refused as one (it
// was); the map is flagged unsure, naming the pair, and the refinement pulls the seed onto its
// partner.
TEST(Correspondence, OneSeedNoMapKeepsIsPulledAndFlaggedNotRefused) {
  const auto pig = testing::shared_model("pig.off"),
             horn = testing::shared_model("triceratops.off");
  if (pig.empty() || horn.empty()) GTEST_SKIP() << "../shared/models not present";
  const TriangleMesh source = read_mesh(pig), target = read_mesh(horn);
  CorrespondenceOptions options;
  options.seeds = {{716, 409}};
  options.seeds_file = "snout.pairs";
  Correspondence result;
  ASSERT_NO_THROW(result = find_correspondence(source, target, options));
  EXPECT_TRUE(result.unsure);
  EXPECT_NE(result.reason.find("pair 0 (716 409)"), std::string::npos) << result.reason;
  const std::vector<Vec3>& p = target.positions;
  EXPECT_LT((p[result.dense[716]] - p[409]).norm(), 0.02 * diagonal(target))
      << "the snout lands " << (p[result.dense[716]] - p[409]).norm() / diagonal(target)
      << " of the diagonal from the nose horn";
}

TEST(RunnerUp, PairsAreTheSameSourceFeaturesSentByTheRunnerUpMap) {
  Correspondence c;
  c.features = {
      {0, 5, 1.0, "a"}, {1, 6, 1.0, "b"}, {2, 6, 1.0, "same target as b"}, {3, 7, 1.0, "c"}};
  EXPECT_TRUE(runner_up_pairs(c).empty());  // no runner-up
  c.runner_up = {9, 8, 8, 9, 4};
  // Features 0, 1, 3 (2 shares b's target); 3's runner-up image is 0's: kept once.
  const std::vector<VertexPair> pairs = runner_up_pairs(c);
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0].source, 0);
  EXPECT_EQ(pairs[0].target, 9);
  EXPECT_EQ(pairs[1].source, 1);
  EXPECT_EQ(pairs[1].target, 8);
}

TEST(RunnerUp, MatchWritesItsPairsOnlyWhenThereIsOne) {
  const fs::path dir = fs::temp_directory_path() / "metamorph_test_runner_up";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const TriangleMesh mesh = make_random_closed(200, 3, ClosedShape::ellipsoid);
  Correspondence c;
  c.method = "test";
  c.dense.resize(mesh.num_vertices());
  for (int v = 0; v < mesh.num_vertices(); ++v) c.dense[v] = v;
  c.features = {{0, 0, 1.0, "a"}, {1, 1, 1.0, "b"}};
  write_correspondence_files(dir, mesh, mesh, c);
  EXPECT_FALSE(fs::exists(dir / "runner_up_pairs.txt"));
  c.runner_up_method = "the twin";
  c.runner_up = c.dense;
  std::swap(c.runner_up[0], c.runner_up[1]);
  write_correspondence_files(dir, mesh, mesh, c);
  const std::vector<VertexPair> read =
      read_vertex_pairs(dir / "runner_up_pairs.txt", mesh.num_vertices(), mesh.num_vertices());
  ASSERT_EQ(read.size(), 2u);
  EXPECT_EQ(read[0].target, 1);
  EXPECT_EQ(read[1].target, 0);
  fs::remove_all(dir);
}

TEST(PickCommand, StartsFromTheAutomaticPairsAndOffersTheRunnerUp) {
  const fs::path dir = fs::temp_directory_path() / "metamorph_test_pick_data";
  fs::remove_all(dir);
  fs::create_directories(dir);
  // A blob onto an ellipsoid: two different maps score alike (unsure), so there is a runner-up.
  write_mesh(dir / "s.off", make_random_closed(1500, 3, ClosedShape::blobby));
  write_mesh(dir / "t.off", make_random_closed(2000, 4, ClosedShape::ellipsoid));
  std::string out;
  ASSERT_EQ(testing::run_cli("pick " + (dir / "s.off").string() + " " + (dir / "t.off").string() +
                                 " --no-serve --folder " + (dir / "p").string(),
                             out),
            0)
      << out;
  std::ifstream in(dir / "p" / "pick.json");
  const nlohmann::json data = nlohmann::json::parse(in);
  ASSERT_GE(data.at("pairs").size(), 4u);
  ASSERT_TRUE(data.contains("automatic"));
  EXPECT_FALSE(data["automatic"].at("method").get<std::string>().empty());
  ASSERT_TRUE(data.contains("runner_up")) << data["automatic"].dump();
  const nlohmann::json& runner = data["runner_up"].at("pairs");
  ASSERT_GE(runner.size(), 4u);
  // The same source features, other target points.
  int moved = 0;
  for (const auto& p : runner) {
    const auto same = std::find_if(data["pairs"].begin(), data["pairs"].end(),
                                   [&](const nlohmann::json& q) { return q[0] == p[0]; });
    ASSERT_NE(same, data["pairs"].end()) << p.dump();
    moved += (*same)[1] != p[1];
  }
  EXPECT_GE(moved, 2);
  fs::remove_all(dir);
}

TEST(MatchCommand, WritesPairsDenseMapAndColouredMeshes) {
  const fs::path dir = fs::temp_directory_path() / "metamorph_test_match";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const TriangleMesh source = make_random_closed(1500, 23, ClosedShape::blobby);
  TriangleMesh target = source;
  for (Vec3& p : target.positions) p *= 2.0;
  write_mesh(dir / "s.off", source);
  write_mesh(dir / "t.off", target);
  std::string out;
  ASSERT_EQ(testing::run_cli("match " + (dir / "s.off").string() + " " + (dir / "t.off").string() +
                                 " -o " + (dir / "m").string(),
                             out),
            0)
      << out;
  for (const char* f :
       {"pairs.txt", "source_to_target.txt", "source_colors.ply", "target_colors.ply"})
    EXPECT_TRUE(fs::is_regular_file(dir / "m" / f)) << f;
  std::ifstream map(dir / "m" / "source_to_target.txt");
  std::string line;
  int lines = 0;
  std::vector<Vec3> images;
  while (std::getline(map, line)) {
    std::istringstream in(line);
    Vec3 p;
    ASSERT_TRUE(in >> p.x() >> p.y() >> p.z()) << line;
    images.push_back(p);
    ++lines;
  }
  EXPECT_EQ(lines, source.num_vertices());
  double sum = 0.0;
  for (int v = 0; v < source.num_vertices(); ++v) sum += (images[v] - target.positions[v]).norm();
  EXPECT_LT(sum / source.num_vertices() / diagonal(target), 0.02);
  // A --pairs file from match is accepted by morph's reader (comments per line).
  EXPECT_GE(read_vertex_pairs(dir / "m" / "pairs.txt", source.num_vertices(), target.num_vertices())
                .size(),
            1u);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace metamorph
