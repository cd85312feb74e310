// The non-rigid refinement as a score (refinement_score.h, refined_choice.h): a map and its
// turned twin on a nearly symmetric shape, where the true map is known by construction.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "correspondence/nonrigid_refinement.h"
#include "correspondence/refinement_score.h"
#include "correspondence/spectral_shape.h"
#include "mesh/generate.h"
#include "mesh/point_index.h"

namespace metamorph {
namespace {

double diagonal(const std::vector<Vec3>& p) {
  Vec3 lo = p[0], hi = lo;
  for (const Vec3& x : p) lo = lo.cwiseMin(x), hi = hi.cwiseMax(x);
  return (hi - lo).norm();
}

double median_error(const std::vector<Vec3>& target, const std::vector<int>& map) {
  std::vector<double> e;
  for (std::size_t v = 0; v < map.size(); ++v) e.push_back((target[map[v]] - target[v]).norm());
  std::nth_element(e.begin(), e.begin() + e.size() / 2, e.end());
  return e[e.size() / 2] / diagonal(target);
}

/// An egg (a sphere stretched along x, thicker at +x than at -x): a half turn about z maps it
/// onto itself but for the ends, as a quadruped's head-to-tail twin does.
TriangleMesh egg() {
  TriangleMesh m = make_random_closed(1200, 7, ClosedShape::sphere);
  for (Vec3& p : m.positions) {
    const double girth = 1.0 + 0.25 * p.x();
    p = Vec3(1.8 * p.x(), girth * p.y(), girth * p.z());
  }
  return m;
}

// The egg's bent copy (same vertices: the truth is the identity) and two maps that the
// spectral stage rates near alike: the identity and its twin turned head to tail. Both are
// refined; the twin's deformation must squeeze the thick end into the thin one and loses.
TEST(RefinedChoice, TheTurnedTwinOfABentEggLoses) {
  const TriangleMesh source = egg();
  TriangleMesh target = source;
  for (Vec3& p : target.positions) p.y() += 0.25 * p.x() * p.x();  // a bend in the x-y plane
  const SpectralShape src = make_spectral_shape(source);
  const SpectralShape tgt = make_spectral_shape(target);
  ASSERT_EQ(src.proxy.mesh.num_vertices(), source.num_vertices());  // its own proxy
  std::vector<int> right(source.positions.size());
  for (std::size_t v = 0; v < right.size(); ++v) right[v] = static_cast<int>(v);
  std::vector<Vec3> turned;
  for (const Vec3& p : source.positions) turned.push_back(Vec3(-p.x(), -p.y(), p.z()));
  const std::vector<int> twin = PointIndex(source.positions).nearest(turned);
  ASSERT_GT(median_error(target.positions, twin), 0.2);  // it is the other map

  const RefinedMap right_refined = refine_nonrigid(src, tgt, right);
  const RefinedMap twin_refined = refine_nonrigid(src, tgt, twin);
  const RefinementScore a = refinement_score(src, tgt, right_refined);
  const RefinementScore b = refinement_score(src, tgt, twin_refined);
  // The refinement alone does not turn the twin back: a score must tell them apart. Both lie
  // on the target (residual 0.007 / 0.036 spacings measured), the twin by more strain (0.095
  // against 0.121).
  EXPECT_LT(median_error(target.positions, right_refined.map), 0.02);
  EXPECT_GT(median_error(target.positions, twin_refined.map), 0.2);
  EXPECT_TRUE(better_refinement(a, b, {}))
      << "right: residual " << a.residual << " strain " << a.strain << "; twin: residual "
      << b.residual << " strain " << b.strain;
  EXPECT_FALSE(better_refinement(b, a, {}));
}

// The rule itself: a deformation that lays the source on the target beats one that does not,
// whatever it took; two that do are compared by strain, two that do not by residual.
TEST(RefinedChoice, FittedFirstThenStrainElseResidual) {
  const RefinedChoiceOptions options;  // fitted = 0.1 spacing
  const RefinementScore fits{0.05, 0.30, 0.0}, fits_less_strain{0.08, 0.10, 0.0};
  const RefinementScore near{0.20, 0.05, 0.0}, far{0.40, 0.01, 0.0};
  EXPECT_TRUE(better_refinement(fits, near, options));
  EXPECT_TRUE(better_refinement(fits_less_strain, fits, options));
  EXPECT_TRUE(better_refinement(near, far, options));
  EXPECT_FALSE(better_refinement(far, near, options));
}

}  // namespace
}  // namespace metamorph
