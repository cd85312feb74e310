// The mirror symmetry of the correspondence stage (correspondence/symmetry_plane.h,
// symmetric_alignment.h) against answers known by construction: a shape made mirror symmetric
// about a plane, turned and moved, must give that plane back; a shape that is not must not
// count as symmetric; a plane-preserving fit of a turned, scaled copy must find the turn.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "correspondence/bilateral_cues.h"
#include "correspondence/correspondence.h"
#include "correspondence/symmetric_alignment.h"
#include "correspondence/symmetry_plane.h"
#include "mesh/generate.h"

namespace metamorph {
namespace {

const Eigen::Matrix3d kTurn =
    Eigen::AngleAxisd(1.1, Vec3(0.3, -0.8, 0.5).normalized()).toRotationMatrix();
const Vec3 kShift(3.0, -1.0, 2.0);

/// An irregular sphere mesh bent into a shape that is mirror symmetric about z = 0 only (x and y
/// are bent unevenly: an egg with a sheared tip), or, not `symmetric`, about no plane (y and z
/// bent unevenly too), then turned by kTurn and moved by kShift.
TriangleMesh mirror_symmetric_shape(bool symmetric) {
  TriangleMesh mesh = make_random_closed(2000, 7, ClosedShape::sphere);
  for (Vec3& p : mesh.positions) {
    const double x = p.x(), y = p.y(), z = p.z();
    Vec3 q(2.0 * x + 0.6 * x * x, y + 0.4 * x, 0.7 * z);
    if (!symmetric) q += Vec3(0.0, 0.5 * y * y, 0.6 * z * z);  // every axis bent unevenly
    p = kTurn * q + kShift;
  }
  return mesh;
}

TEST(SymmetryPlane, MirrorSymmetricShapeGivesItsPlaneBack) {
  const SurfaceSamples s = sample_surface(mirror_symmetric_shape(true), 1500);
  const SymmetryPlane plane = find_symmetry_plane(s);
  EXPECT_TRUE(plane.symmetric);
  EXPECT_LT(plane.residual, 0.01);
  EXPECT_GT(std::abs(plane.normal.dot(kTurn * Vec3::UnitZ())), 0.999);
  // The plane passes through the turned origin (z = 0 there).
  EXPECT_LT(std::abs(plane.normal.dot(plane.point - kShift)), 0.01);
  // Mirroring twice is the identity; a point on the plane stays.
  const Vec3 p(0.3, 0.2, -0.1);
  EXPECT_LT((plane.mirrored(plane.mirrored(p)) - p).norm(), 1e-12);
  EXPECT_LT((plane.mirrored(plane.point) - plane.point).norm(), 1e-12);
}

TEST(SymmetryPlane, ShapeBentUnevenlyAlongEveryAxisIsNotSymmetric) {
  const SymmetryPlane plane =
      find_symmetry_plane(sample_surface(mirror_symmetric_shape(false), 1500));
  EXPECT_FALSE(plane.symmetric) << plane.residual << " normal in the shape frame "
                                << (kTurn.transpose() * plane.normal).transpose();
}

TEST(SymmetryPlane, SamplesAreSpreadByArea) {
  // A sphere mesh stretched 4 : 1: the share of samples in |x| > 2 is the share of the area
  // there (summed over the faces: the reference), within the binomial noise (~1.1 %).
  TriangleMesh mesh = make_random_closed(1000, 3, ClosedShape::sphere);
  for (Vec3& p : mesh.positions) p.x() *= 4.0;
  double outer_area = 0.0, area = 0.0;
  for (const Face& f : mesh.faces) {
    const Vec3& a = mesh.positions[f[0]];
    const double da = 0.5 * (mesh.positions[f[1]] - a).cross(mesh.positions[f[2]] - a).norm();
    area += da;
    if (std::abs((a + mesh.positions[f[1]] + mesh.positions[f[2]]).x() / 3.0) > 2.0)
      outer_area += da;
  }
  const SurfaceSamples s = sample_surface(mesh, 2000);
  ASSERT_EQ(s.points.size(), 2000u);
  int outer = 0;
  for (const Vec3& p : s.points) outer += std::abs(p.x()) > 2.0;
  EXPECT_NEAR(outer / 2000.0, outer_area / area, 0.035);
  EXPECT_LT(s.centroid.norm(), 0.1);
}

TEST(SymmetricAlignment, FindsTheTurnOfAScaledCopyAndNeverReflects) {
  const TriangleMesh source = mirror_symmetric_shape(true);
  TriangleMesh target = source;
  const Eigen::Matrix3d turn =
      Eigen::AngleAxisd(2.4, Vec3(-0.2, 0.9, 0.4).normalized()).toRotationMatrix();
  for (Vec3& p : target.positions) p = 0.5 * turn * p + Vec3(-4.0, 1.0, 0.0);
  const SurfaceSamples ss = sample_surface(source, 1500), ts = sample_surface(target, 1500);
  const std::vector<ExtrinsicFit> fits =
      symmetric_fits(ss, find_symmetry_plane(ss), ts, find_symmetry_plane(ts), 2);
  ASSERT_EQ(fits.size(), 2u);
  for (const ExtrinsicFit& fit : fits)
    EXPECT_GT((fit.target_frame.linear().inverse() * fit.source_frame.linear()).determinant(), 0.0);
  // The best fit sends each source vertex's true image onto it (in the common frame, unit RMS
  // radius): within a few hundredths.
  double worst = 0.0;
  for (const Vec3& p : source.positions) {
    const Vec3 image = 0.5 * turn * p + Vec3(-4.0, 1.0, 0.0);
    worst = std::max(worst, (fits[0].source_frame * p - fits[0].target_frame * image).norm());
  }
  EXPECT_LT(worst, 0.05);
}

TEST(Correspondence, WithSymmetryOnAMirrorSymmetricCopyIsMatchedAndNotReflected) {
  // The symmetric shape against a turned, scaled copy of itself: both have the plane, the
  // plane-preserving starts are among the candidates, and the map is the identity, not its
  // mirror twin (which fits the surface exactly as well).
  const TriangleMesh source = mirror_symmetric_shape(true);
  TriangleMesh target = source;
  const Eigen::Matrix3d turn =
      Eigen::AngleAxisd(-2.0, Vec3(0.6, 0.1, -0.8).normalized()).toRotationMatrix();
  for (Vec3& p : target.positions) p = 3.0 * turn * p;
  CorrespondenceOptions options;
  options.symmetry = true;
  options.report_candidates = true;
  const Correspondence c = find_correspondence(source, target, options);
  EXPECT_TRUE(c.source_symmetric && c.target_symmetric);
  int symmetric_candidates = 0;
  for (const auto& k : c.candidates)
    symmetric_candidates += k.method.rfind("symmetry-plane", 0) == 0;
  EXPECT_EQ(symmetric_candidates, options.symmetric_starts);
  Vec3 lo = target.positions[0], hi = lo;
  for (const Vec3& p : target.positions) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  std::vector<double> e;
  for (std::size_t v = 0; v < source.positions.size(); ++v)
    e.push_back((target.positions[c.dense[v]] - target.positions[v]).norm() / (hi - lo).norm());
  std::nth_element(e.begin(), e.begin() + e.size() / 2, e.end());
  EXPECT_LT(e[e.size() / 2], 0.02);
  EXPECT_FALSE(c.reflected);
}

/// A head-like shape, mirror symmetric about z = 0: a sphere whose front (+x) reaches farther up
/// (+y, the forehead) than down, with two flat cheeks cut at the front sides (the caps beyond
/// the planes dot(p, c) = cos 30 deg around c = (0.6, -0.1, +-0.7)), then turned by kTurn
/// and moved by kShift. `cheek_of` gets per vertex the cheek it lies on (0, 1; -1: none).
TriangleMesh head_like_shape(std::vector<int>* cheek_of = nullptr) {
  TriangleMesh mesh = make_random_closed(2500, 11, ClosedShape::sphere);
  const std::array<Vec3, 2> c = {Vec3(0.6, -0.1, 0.7).normalized(),
                                 Vec3(0.6, -0.1, -0.7).normalized()};
  const double cut = std::cos(30.0 * std::acos(-1.0) / 180.0);
  auto shaped = [](Vec3 q) {
    if (q.x() > 0.0)
      q.y() *= q.y() > 0.0 ? 1.0 + 0.8 * q.x() : 1.0 - 0.5 * q.x();  // forehead, chin
    q.z() *= 0.75;  // narrower than deep and tall: one plane of symmetry, z = 0
    return Vec3(kTurn * q + kShift);
  };
  if (cheek_of) cheek_of->assign(mesh.positions.size(), -1);
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    Vec3 q = mesh.positions[v].normalized();
    for (int i = 0; i < 2; ++i)
      if (q.dot(c[i]) > cut) {
        q -= (q.dot(c[i]) - cut) * c[i];  // onto the cheek's plane
        if (cheek_of) (*cheek_of)[v] = i;
      }
    mesh.positions[v] = shaped(q);
  }
  return mesh;
}

/// Lumped vertex areas (a third of each face's), the proxy's mass in the stage.
Eigen::VectorXd lumped_mass(const TriangleMesh& m) {
  Eigen::VectorXd mass = Eigen::VectorXd::Zero(m.num_vertices());
  for (const Face& f : m.faces) {
    const double a =
        0.5 *
        (m.positions[f[1]] - m.positions[f[0]]).cross(m.positions[f[2]] - m.positions[f[0]]).norm();
    for (int v : f) mass[v] += a / 3.0;
  }
  return mass;
}

BilateralCues cues_of(const TriangleMesh& mesh) {
  const SurfaceSamples s = sample_surface(mesh, 600);
  return bilateral_cues(mesh, lumped_mass(mesh), find_symmetry_plane(s), s);
}

TEST(BilateralCues, FindTheFlatCheeksAndWhichWayIsUp) {
  std::vector<int> cheek_of;
  const TriangleMesh mesh = head_like_shape(&cheek_of);
  const BilateralCues cues = cues_of(mesh);
  ASSERT_TRUE(cues.found);
  // One patch on each flat cheek.
  EXPECT_GE(cheek_of[cues.patches[0]], 0);
  EXPECT_GE(cheek_of[cues.patches[1]], 0);
  EXPECT_NE(cheek_of[cues.patches[0]], cheek_of[cues.patches[1]]);
  // The front points to the cheeks' side (+x, a little down), the frame's third axis down.
  EXPECT_GT(cues.front.dot(kTurn * Vec3::UnitX()), 0.7);
  EXPECT_LT(cues.front.cross(cues.normal).dot(kTurn * Vec3::UnitY()), -0.7);
}

TEST(BilateralCues, FitOfATurnedOrMirroredCopyIsATurnNeverAReflection) {
  const TriangleMesh source = head_like_shape();
  const BilateralCues s = cues_of(source);
  ASSERT_TRUE(s.found);
  const Eigen::Matrix3d turn =
      Eigen::AngleAxisd(2.2, Vec3(0.4, 0.5, -0.7).normalized()).toRotationMatrix();
  for (bool mirrored : {false, true}) {
    // The mirrored copy: x -> -x in the shape's own frame (its plane is z = 0 there, so the
    // mirror image is the shape again, turned), faces flipped to keep the normals outward.
    TriangleMesh target = source;
    for (Vec3& p : target.positions) {
      Vec3 q = kTurn.transpose() * (p - kShift);
      if (mirrored) q.z() = -q.z();
      p = 2.0 * turn * kTurn * q + Vec3(1.0, 2.0, 3.0);
    }
    if (mirrored)
      for (Face& f : target.faces) std::swap(f[1], f[2]);
    const BilateralCues t = cues_of(target);
    ASSERT_TRUE(t.found) << "mirrored " << mirrored;
    const ExtrinsicFit fit = bilateral_fit(s, t);
    const Eigen::Matrix3d rotation =
        fit.target_frame.linear().inverse() * fit.source_frame.linear();
    EXPECT_GT(rotation.determinant(), 0.0) << "mirrored " << mirrored;
    // The copy is the shape turned by `turn` (mirrored: its mirror image is itself): the fit's
    // rotation is that turn within a few degrees.
    const Eigen::Matrix3d unit = rotation / std::cbrt(rotation.determinant());
    const double angle = Eigen::AngleAxisd(Eigen::Matrix3d(unit * turn.transpose())).angle();
    EXPECT_LT(angle, 0.2) << "mirrored " << mirrored;
  }
}

}  // namespace
}  // namespace metamorph
