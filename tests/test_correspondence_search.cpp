// The correspondence stage's search primitives against brute force: the spectral nearest-
// neighbour kernel (both of its compiled versions give the argmin of the exact distances), the
// kd-tree (point_index.h) and the early-exit Dijkstra (map_distortion.h); and the work shared
// between calls (ZoomOut's plan, the orientation operators made together), bit for bit what
// made per call gave.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <random>

#include "correspondence/geodesic_extremities.h"
#include "correspondence/laplace_beltrami.h"
#include "correspondence/map_distortion.h"
#include "correspondence/orientation_operator.h"
#include "correspondence/spectral_nearest.h"
#include "correspondence/zoomout.h"
#include "mesh/generate.h"
#include "mesh/point_index.h"

namespace metamorph {
namespace {

/// Sizes that are not multiples of the kernel's blocks (4 source rows, 16 target rows).
TEST(SpectralNearest, AgreesWithBruteForceOnOddSizes) {
  std::mt19937 random(5);
  std::normal_distribution<float> normal;
  for (const auto [ns, nt, k] : {std::array<int, 3>{1, 1, 3}, {7, 17, 20}, {250, 499, 37}}) {
    Eigen::MatrixXf source(ns, k), target(nt, k);
    for (int i = 0; i < ns; ++i)
      for (int c = 0; c < k; ++c) source(i, c) = normal(random);
    for (int j = 0; j < nt; ++j)
      for (int c = 0; c < k; ++c) target(j, c) = normal(random);
    const std::vector<int> found = nearest_rows(source, target);
    ASSERT_EQ(found.size(), static_cast<std::size_t>(ns));
    for (int i = 0; i < ns; ++i) {
      // Exact in double; the kernel's float argmin may differ only on a near-tie.
      int best = 0;
      for (int j = 1; j < nt; ++j)
        if ((target.row(j) - source.row(i)).cast<double>().squaredNorm() <
            (target.row(best) - source.row(i)).cast<double>().squaredNorm())
          best = j;
      const double d_found = (target.row(found[i]) - source.row(i)).cast<double>().squaredNorm();
      const double d_best = (target.row(best) - source.row(i)).cast<double>().squaredNorm();
      EXPECT_LE(d_found, d_best * (1.0 + 1e-4) + 1e-6) << "row " << i << " of " << ns;
    }
  }
}

/// The kernel's argmin, taken lane by lane in vectors and reduced per row, is the argmin of one
/// scan in row order: the same float distance |t|^2 - 2 s.t (the dot summed over the columns
/// in order, one rounding per product and sum), the first row of the least one. Exact ties are
/// planted (duplicated target rows, source rows on target rows) across different lanes.
TEST(SpectralNearest, VectorArgminIsTheScanInRowOrder) {
  std::mt19937 random(11);
  std::normal_distribution<float> normal;
  for (const auto [ns, nt, k] : {std::array<int, 3>{9, 40, 5}, {61, 300, 24}, {130, 777, 60}}) {
    Eigen::MatrixXf source(ns, k), target(nt, k);
    for (int j = 0; j < nt; ++j)
      for (int c = 0; c < k; ++c) target(j, c) = normal(random);
    for (int j = 0; j < nt / 3; ++j) target.row(nt - 1 - j) = target.row(j);
    for (int i = 0; i < ns; ++i)
      for (int c = 0; c < k; ++c) source(i, c) = normal(random);
    for (int i = 0; i < ns / 2; ++i) source.row(i) = target.row((7 * i + 3) % nt);
    const Eigen::VectorXf norms = target.rowwise().squaredNorm();
    const std::vector<int> found = nearest_rows(source, target);
    for (int i = 0; i < ns; ++i) {
      float best = 3e38f;
      int arg = 0;
      for (int j = 0; j < nt; ++j) {
        float dot = 0.0f;
        for (int c = 0; c < k; ++c) dot += source(i, c) * target(j, c);
        const float d = norms[j] - 2.0f * dot;
        if (d < best) best = d, arg = j;
      }
      EXPECT_EQ(found[i], arg) << "row " << i << " of " << ns << " x " << nt << " x " << k;
    }
  }
}

TEST(SpectralNearest, ExactTiesGoToTheLowerIndex) {
  Eigen::MatrixXf source = Eigen::MatrixXf::Zero(3, 2), target(20, 2);
  for (int j = 0; j < 20; ++j) target.row(j) << (j % 2 ? 1.0f : -1.0f), 0.0f;  // all at 1
  EXPECT_EQ(nearest_rows(source, target), (std::vector<int>{0, 0, 0}));
}

TEST(PointIndex, NearestAndKNearestAgreeWithBruteForce) {
  std::mt19937 random(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Vec3> points(500), queries(60);
  for (Vec3& p : points) p = Vec3(u(random), u(random), u(random));
  for (Vec3& q : queries) q = Vec3(u(random), u(random), u(random));
  const PointIndex index(points);
  const std::vector<int> nearest = index.nearest(queries);
  const std::vector<int> k_nearest = index.nearest(queries, 5);
  for (std::size_t q = 0; q < queries.size(); ++q) {
    std::vector<std::pair<double, int>> all;
    for (std::size_t p = 0; p < points.size(); ++p)
      all.push_back({(points[p] - queries[q]).squaredNorm(), static_cast<int>(p)});
    std::sort(all.begin(), all.end());
    EXPECT_EQ(nearest[q], all[0].second);
    for (int j = 0; j < 5; ++j) EXPECT_EQ(k_nearest[q * 5 + j], all[j].second);
  }
  // Fewer points than k: the missing entries repeat the last found.
  const std::vector<Vec3> two{Vec3(0, 0, 0), Vec3(1, 0, 0)};
  EXPECT_EQ(PointIndex(two).nearest({Vec3(0.1, 0, 0)}, 4), (std::vector<int>{0, 1, 1, 1}));
}

TEST(PointIndex, HintedNearestIsTheUnhintedOneWhateverTheHint) {
  std::mt19937 random(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Vec3> points(800), queries(200);
  for (Vec3& p : points) p = Vec3(u(random), u(random), u(random));
  for (Vec3& q : queries) q = 1.5 * Vec3(u(random), u(random), u(random));  // some outside
  const PointIndex index(points);
  const std::vector<int> plain = index.nearest(queries);
  // Hints: the answer itself, a neighbour of it, a point far away, always point 0.
  std::vector<int> itself = plain, near(queries.size()), far(queries.size()), zero(queries.size());
  for (std::size_t q = 0; q < queries.size(); ++q) {
    near[q] = index.nearest({queries[q]}, 3)[2];
    far[q] = index.nearest({-queries[q]})[0];
  }
  for (const std::vector<int>* hints : {&itself, &near, &far, &zero})
    EXPECT_EQ(index.nearest(queries, *hints), plain);
}

TEST(GeodesicDistancesTo, StopsEarlyWithTheWholeFieldsValues) {
  const TriangleMesh mesh = make_random_closed(1500, 4, ClosedShape::blobby);
  const EdgeGraph graph = edge_graph(mesh);
  const std::vector<double> field = geodesic_distances(graph, 17);
  const std::vector<int> to{17, 3, 1499, 800, 3};
  const std::vector<double> some = geodesic_distances_to(graph, 17, to);
  ASSERT_EQ(some.size(), to.size());
  for (std::size_t i = 0; i < to.size(); ++i) EXPECT_NEAR(some[i], field[to[i]], 1e-12);
}

/// ZoomOut as it was before the plan (2026-12-17): the samples drawn and every step's
/// least-squares system made and factorized per call.
Eigen::MatrixXd zoomout_per_step(const Eigen::MatrixXd& initial, const Eigen::MatrixXd& source,
                                 const Eigen::MatrixXd& target, const ZoomOutOptions& options) {
  const std::vector<int> source_rows = sample_rows(source.rows(), options.source_samples);
  const std::vector<int> target_rows = sample_rows(target.rows(), options.target_samples);
  Eigen::MatrixXd c = initial;
  for (int k = static_cast<int>(c.rows()) + options.step;; k += options.step) {
    k = std::min(k, options.final_size);
    const std::vector<int> map = pointwise_map(source, source_rows, target, target_rows, c);
    Eigen::MatrixXd phi_s(source_rows.size(), k), phi_t(source_rows.size(), k);
    for (std::size_t i = 0; i < source_rows.size(); ++i) {
      phi_s.row(i) = source.row(source_rows[i]).head(k);
      phi_t.row(i) = target.row(map[i]).head(k);
    }
    c = (phi_s.transpose() * phi_s).ldlt().solve(phi_s.transpose() * phi_t);
    if (k >= options.final_size) break;
  }
  return c;
}

Spectrum spectrum_of(const TriangleMesh& mesh, int k) {
  return laplace_spectrum(cotan_laplacian(mesh), k);
}

/// Two blobs' spectra and a ZoomOut plan from 10 to 24 functions in steps of 3
/// (10 -> 13 -> 16 -> 19 -> 22 -> 24: the last step is shorter).
struct SmallZoomOutCase {
  Spectrum sa, sb;
  ZoomOutOptions options;
  ZoomOutPlan plan;
};

SmallZoomOutCase small_zoomout_case() {
  SmallZoomOutCase c;
  c.sa = spectrum_of(make_random_closed(700, 3, ClosedShape::blobby), 24);
  c.sb = spectrum_of(make_random_closed(800, 9, ClosedShape::blobby), 24);
  c.options.final_size = 24;
  c.options.step = 3;
  c.options.source_samples = 300;
  c.options.target_samples = 500;
  c.plan = zoomout_plan(c.sa.vectors, c.sb.vectors.rows(), 10, c.options);
  return c;
}

TEST(ZoomOutPlan, OnePlanForManyStartsGivesThePerStepResultBitForBit) {
  const auto [sa, sb, options, plan] = small_zoomout_case();
  for (int start = 0; start < 3; ++start) {  // three starts through the same plan
    Eigen::MatrixXd initial = Eigen::MatrixXd::Identity(10, 10);
    if (start > 0) initial(start, start) = -1.0;
    const Eigen::MatrixXd expected = zoomout_per_step(initial, sa.vectors, sb.vectors, options);
    const Eigen::MatrixXd planned = zoomout(initial, sa.vectors, sb.vectors, plan);
    ASSERT_EQ(planned.rows(), 24);
    EXPECT_TRUE((planned.array() == expected.array()).all()) << "start " << start;
  }
}

/// The staged ZoomOut (ZoomOutStaging) stops a candidate after the steps to the stage size and
/// continues the near-tied ones from there: that must be the run in one go, bit for bit, or the
/// candidates it continues would no longer be those the unstaged stage scores.
TEST(ZoomOutPlan, ARunStoppedAtAStageSizeAndContinuedIsTheRunInOneGo) {
  const auto [sa, sb, options, plan] = small_zoomout_case();
  ASSERT_EQ(plan.phi_s.size(), 5u);
  EXPECT_EQ(steps_to_size(plan, 16), 2u);  // on a step's size
  EXPECT_EQ(steps_to_size(plan, 17), 3u);  // between two: the next one
  EXPECT_EQ(steps_to_size(plan, 99), 5u);
  Eigen::MatrixXd initial = Eigen::MatrixXd::Identity(10, 10);
  initial(1, 1) = -1.0;
  const Eigen::MatrixXd whole = zoomout(initial, sa.vectors, sb.vectors, plan);
  const Eigen::MatrixXd stage = zoomout_steps(initial, sa.vectors, sb.vectors, plan, 0, 2);
  ASSERT_EQ(stage.rows(), 16);
  const Eigen::MatrixXd rest = zoomout_steps(stage, sa.vectors, sb.vectors, plan, 2, 5);
  ASSERT_EQ(rest.rows(), 24);
  EXPECT_TRUE((rest.array() == whole.array()).all());
}

TEST(OrientationOperators, MadeTogetherAreEachOperatorBitForBit) {
  const TriangleMesh mesh = make_random_closed(600, 5, ClosedShape::blobby);
  const Eigen::MatrixXd basis = spectrum_of(mesh, 8).vectors;
  Eigen::MatrixXd functions(mesh.num_vertices(), 3);
  for (int v = 0; v < mesh.num_vertices(); ++v)
    functions.row(v) << mesh.positions[v].x(), std::sin(3.0 * mesh.positions[v].y()),
        mesh.positions[v].squaredNorm();
  const std::vector<Eigen::MatrixXd> together = orientation_operators(mesh, basis, functions);
  ASSERT_EQ(together.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    const Eigen::MatrixXd alone =
        orientation_operator(mesh, basis, Eigen::VectorXd(functions.col(i)));
    EXPECT_GT(alone.cwiseAbs().maxCoeff(), 0.0) << i;
    EXPECT_TRUE((together[i].array() == alone.array()).all()) << "function " << i;
  }
}

}  // namespace
}  // namespace metamorph
