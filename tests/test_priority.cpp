// PriorityCalculation (equations 1 and 2) and the priority control functions.

#include <gtest/gtest.h>

#include "core/errors.h"
#include "mesh/generate.h"
#include "mesh/mesh_topology.h"
#include "priority/priority_calculation.h"
#include "priority/priority_control.h"

namespace metamorph {
namespace {

TEST(PriorityCalculation, FlatRegionsScoreZeroAndBumpsScoreHigh) {
  TriangleMesh flat = make_random_disk(400, 3);
  for (Vec3& p : flat.positions) p.z() = 0.0;
  const MeshTopology topo = validate_mesh(flat, "flat");
  std::vector<bool> boundary(flat.num_vertices(), false);
  for (int v : topo.boundary_loops[0]) boundary[v] = true;
  const std::vector<double> vm = vertex_feature_measure(flat);
  for (int v = 0; v < flat.num_vertices(); ++v)
    if (!boundary[v]) {
      EXPECT_NEAR(vm[v], 0.0, 1e-9);
    }
  const auto edges = unique_edges(flat);
  for (double e : edge_feature_measure(flat, edges)) EXPECT_NEAR(e, 0.0, 1e-12);

  TriangleMesh bumpy = make_random_disk(400, 3);
  const std::vector<double> bm = vertex_feature_measure(bumpy);
  double sum = 0;
  for (int v = 0; v < bumpy.num_vertices(); ++v)
    if (!boundary[v]) sum += bm[v];
  EXPECT_GT(sum, 0.0);
}

TEST(PriorityCalculation, NormalizedRanks) {
  const std::vector<double> measure = {5, 1, 3, 3, 9};
  const std::vector<int> ids = {0, 1, 2, 3, 4};
  const auto up = normalized_priorities(measure, ids, true);
  EXPECT_EQ(up, (std::vector<double>{0.8, 0.2, 0.4, 0.6, 1.0}));
  const auto down = normalized_priorities(measure, ids, false);
  EXPECT_EQ(down, (std::vector<double>{0.4, 1.0, 0.6, 0.8, 0.2}));
}

TEST(PriorityControl, CurvesParseEvaluateAndReject) {
  const PriorityCurve c = PriorityCurve::parse("0:0,0.5:0.2,1:1");
  EXPECT_DOUBLE_EQ(c(0.25), 0.1);
  EXPECT_DOUBLE_EQ(c(0.75), 0.6);
  EXPECT_DOUBLE_EQ(c(1.0), 1.0);
  for (const char* bad : {"0:0", "0:0.5,1:0.2", "0:0,1:1.5", "0.1:0,1:1", "0:0,0.9:1",
                          "0:0,0.5:0.5,0.5:0.6,1:1", "a:b", "0-0,1-1", ""})
    EXPECT_THROW(PriorityCurve::parse(bad), UsageError) << bad;
  EXPECT_THROW(priority_control_preset("nope"), UsageError);
}

TEST(PriorityControl, PresetsAreMonotoneAndShaped) {
  for (const std::string& name : priority_control_presets()) {
    const PriorityControl pc = priority_control_preset(name);
    for (const PriorityCurve* curve :
         {&pc.source_vertices, &pc.source_edges, &pc.target_vertices, &pc.target_edges})
      for (int i = 1; i <= 100; ++i) {
        EXPECT_GE((*curve)(i / 100.0), (*curve)((i - 1) / 100.0)) << name;
        EXPECT_GE((*curve)(i / 100.0), 0.0);
        EXPECT_LE((*curve)(i / 100.0), 1.0);
      }
  }
  const PriorityControl split = priority_control_preset("split");
  EXPECT_LE(split.target_vertices(1.0), 0.5);
  EXPECT_GE(split.source_vertices(0.0), 0.5);
  const PriorityControl ease = priority_control_preset("ease");
  EXPECT_LT(ease.source_vertices(0.1), 0.1);  // slow start
  EXPECT_GT(ease.source_vertices(0.9), 0.9);  // slow end
  const PriorityControl sub = priority_control_preset("subdivide");
  EXPECT_EQ(sub.target_vertices(1.0), 0.0);
  EXPECT_EQ(sub.source_vertices(0.0), 1.0);
}

}  // namespace
}  // namespace metamorph
