// Exact predicates and the exact domain polygon.

#include <gtest/gtest.h>

#include <random>

#include "core/predicates.h"
#include "embedding/disk_domain.h"

namespace metamorph {
namespace {

TEST(Predicates, ExactWhereFloatingPointFails) {
  // Kettner et al.'s classroom example: p near (0.5, 0.5) on a 2^-53 grid, q = (12, 12),
  // r = (24, 24). The naive determinant gets many signs wrong; the exact one is 0 exactly on
  // the diagonal and agrees with the sign of (y - x) elsewhere.
  const Point2 q{12.0, 12.0}, r{24.0, 24.0};
  const double u = std::ldexp(1.0, -53);
  int naive_wrong = 0;
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j) {
      const Point2 p{0.5 + i * u, 0.5 + j * u};
      const int expected =
          j > i ? 1 : (j < i ? -1 : 0);  // p above the line y = x: counter-clockwise
      EXPECT_EQ(orient2d(p, q, r), expected) << i << " " << j;
      const double naive = (q.x - p.x) * (r.y - p.y) - (q.y - p.y) * (r.x - p.x);
      naive_wrong += (naive < 0 ? -1 : (naive > 0 ? 1 : 0)) != expected;
    }
  EXPECT_GT(naive_wrong, 0) << "the test points should defeat naive evaluation";
  EXPECT_EQ(orient2d({0, 0}, {1, 0}, {0, 1}), 1);
  EXPECT_EQ(orient2d({0, 0}, {0, 1}, {1, 0}), -1);
  EXPECT_TRUE(segments_cross_properly({0, 0}, {1, 1}, {0, 1}, {1, 0}));
  EXPECT_FALSE(segments_cross_properly({0, 0}, {1, 1}, {1, 1}, {2, 0}));
}

TEST(DiskDomain, SidePointsAreExactlyCollinear) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k : {3, 4, 5, 7, 12, 40}) {
    const DiskDomain domain(k);
    for (int i = 0; i < k; ++i)
      EXPECT_GT(orient2d(domain.corner(i), domain.corner((i + 1) % k), domain.corner((i + 2) % k)),
                0);
    for (int side = 0; side < k; ++side)
      for (int trial = 0; trial < 200; ++trial) {
        const double s = snap_side_param(u(rng));
        const Point2 p = domain.point_on_side(side, s);
        EXPECT_EQ(orient2d(domain.corner(side), domain.corner((side + 1) % k), p), 0)
            << k << " " << side << " " << s;
        // Any two points of one side are collinear with its corners.
        const Point2 q = domain.point_on_side(side, snap_side_param(u(rng)));
        EXPECT_EQ(orient2d(p, q, domain.corner(side)), 0);
      }
  }
}

}  // namespace
}  // namespace metamorph
