// The rigid starts' screen (start_screen.h) at its default samples (150 / 300 since round 3 of
// docs/correspondence.md "Cost", 250 / 500 before): on a turned copy, where the right start is
// known by construction, the screen must find it when the extrinsic fit's own starts are wrong.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "correspondence/candidate_maps.h"
#include "correspondence/mesh_proxy.h"
#include "correspondence/spectral_shape.h"
#include "correspondence/start_screen.h"
#include "mesh/generate.h"

namespace metamorph {
namespace {

/// Median distance of each vertex's image to its true image (the same vertex) / the diagonal.
double identity_error(const std::vector<Vec3>& target, const std::vector<int>& map) {
  Vec3 lo = target[0], hi = lo;
  for (const Vec3& x : target) lo = lo.cwiseMin(x), hi = hi.cwiseMax(x);
  std::vector<double> e;
  for (std::size_t v = 0; v < map.size(); ++v) e.push_back((target[map[v]] - target[v]).norm());
  std::nth_element(e.begin(), e.begin() + e.size() / 2, e.end());
  return e[e.size() / 2] / (hi - lo).norm();
}

/// The nearest-point map of one rigid start on the shapes (their own proxies).
double start_error(const RigidStart& start, const TriangleMesh& source,
                   const TriangleMesh& target) {
  const ExtrinsicFit fit = fit_applied_to(start.frames, source, target);
  return identity_error(target.positions, nearest_points(fit.target, fit.source));
}

// A generated shape and its turned, scaled, moved copy (same vertices: the truth is the
// identity). The references are the two best-fitting *wrong* starts, so the screen has to let
// a right one through, first: with the default samples and with the former 250 / 500 alike.
TEST(StartScreen, FindsTheRightStartBehindWrongReferencesWithItsDefaultSamples) {
  const TriangleMesh source = make_random_closed(1500, 4, ClosedShape::blobby);
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(2.1, Vec3(1, -2, 0.5).normalized()).toRotationMatrix();
  TriangleMesh target = source;
  for (Vec3& p : target.positions) p = 2.0 * (r * p) + Vec3(3, 1, -2);
  SpectralShape src = make_spectral_shape(source);
  SpectralShape tgt = make_spectral_shape(target);
  ASSERT_EQ(src.proxy.mesh.num_vertices(), source.num_vertices());  // its own proxy
  add_wave_kernels(src, tgt);
  const MapContext ctx = map_context(src, tgt, {}, CorrespondenceOptions{});

  const std::vector<RigidStart> all = rigid_starts(source, target);
  std::vector<RigidStart> wrong, right;
  for (const RigidStart& s : all)
    (start_error(s, source, target) < 0.05 ? right : wrong).push_back(s);
  ASSERT_FALSE(right.empty());
  ASSERT_GE(wrong.size(), 2u);
  std::vector<RigidStart> starts = {wrong[0], wrong[1]};  // the references
  starts.insert(starts.end(), wrong.begin() + 2, wrong.end());
  starts.insert(starts.end(), right.begin(), right.end());

  for (const StartScreenOptions& options :
       {StartScreenOptions{}, StartScreenOptions{4, 250, 500}}) {
    const std::vector<int> screened = zoomout_screened_starts(ctx, starts, 2, options);
    ASSERT_FALSE(screened.empty()) << options.source_samples << " samples";
    EXPECT_LT(start_error(starts[screened[0]], source, target), 0.05)
        << options.source_samples << " samples: start " << screened[0] << " of " << starts.size()
        << ", the right ones from " << 2 + (wrong.size() - 2);
  }
}

}  // namespace
}  // namespace metamorph
