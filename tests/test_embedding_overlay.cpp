// The embedding-merging baseline (--method overlay): one common mesh per patch pair from the
// overlay of the two embeddings. Its frames must be clean manifolds of the inputs' topology,
// and at t = 0 / t = 1 it must be the source / target surface refined (same area, every vertex
// on the surface), with m + n - k + crossings vertices.

#include <gtest/gtest.h>

#include "mesh/generate.h"
#include "mesh/mesh_topology.h"
#include "overlay/embedding_overlay.h"
#include "support.h"

namespace metamorph {
namespace {

double surface_area(const TriangleMesh& m) {
  double sum = 0.0;
  for (const Face& f : m.faces)
    sum +=
        0.5 *
        (m.positions[f[1]] - m.positions[f[0]]).cross(m.positions[f[2]] - m.positions[f[0]]).norm();
  return sum;
}

/// Distance from p to segment ab.
double segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const double s = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (a + s * d - p).norm();
}

void expect_overlay_of(const SurfaceMorph& morph, const TriangleMesh& source,
                       const TriangleMesh& target, std::size_t loops) {
  const OverlayMorph overlay = build_embedding_overlay(morph);
  const int m = morph.source_vertex_count, n = morph.target_vertex_count;
  EXPECT_EQ(overlay.vertex_count(), m + n - morph.matched_vertices + overlay.crossings);
  EXPECT_GT(overlay.crossings, 0);
  for (double t : {0.0, 0.3, 1.0}) {
    const TriangleMesh mesh = overlay.mesh_at(t);
    MeshTopology topo;
    ASSERT_NO_THROW(topo = validate_mesh(mesh, "overlay")) << "t=" << t;
    EXPECT_EQ(topo.boundary_loops.size(), loops);
    EXPECT_EQ(topo.genus, 0);
    EXPECT_EQ(topo.vertices, overlay.vertex_count()) << "every vertex is used";
  }
  // The overlay at the ends is the input surface, refined: the same area (each part of the
  // surface covered exactly once) ...
  EXPECT_NEAR(surface_area(overlay.mesh_at(0.0)), surface_area(source),
              1e-9 * surface_area(source));
  EXPECT_NEAR(surface_area(overlay.mesh_at(1.0)), surface_area(target),
              1e-9 * surface_area(target));
  // ... and the input vertices where they were.
  const TriangleMesh start = overlay.mesh_at(0.0), end = overlay.mesh_at(1.0);
  for (int v = 0; v < static_cast<int>(morph.vertices.size()); ++v) {
    const MorphVertex& mv = morph.vertices[v];
    if (mv.source_index >= 0) {
      EXPECT_EQ(start.positions[v], source.positions[mv.source_index]);
    }
    if (mv.target_index >= 0) {
      EXPECT_EQ(end.positions[v], target.positions[mv.target_index]);
    }
  }
  // A crossing vertex lies on some source edge at t = 0 (checked for its incident edges).
  std::vector<std::vector<int>> neighbours(overlay.vertex_count());
  for (const Face& f : overlay.faces)
    for (int k = 0; k < 3; ++k) neighbours[f[k]].push_back(f[(k + 1) % 3]);
  const int first_crossing = static_cast<int>(morph.vertices.size());
  int off_edge = 0;
  for (int v = first_crossing; v < overlay.vertex_count(); v += 37) {
    double best = INFINITY;
    for (const Face& f : source.faces)
      for (int k = 0; k < 3; ++k)
        best = std::min(best, segment_distance(start.positions[v], source.positions[f[k]],
                                               source.positions[f[(k + 1) % 3]]));
    if (best > 1e-9) ++off_edge;
  }
  EXPECT_EQ(off_edge, 0);
}

TEST(EmbeddingOverlay, OfTwoDisksIsBothSurfacesRefined) {
  testing::PipelineRun run =
      testing::run_pipeline(make_input_mesh(make_random_disk(400, 41), "s"),
                            make_input_mesh(make_random_disk(300, 42), "t"), std::nullopt,
                            priority_control_preset("ease"), CheckLevel::none);
  const SurfaceMorph& morph = run.morph;
  expect_overlay_of(morph, run.pair.source.mesh, run.pair.target.mesh, 1);
}

TEST(EmbeddingOverlay, OfClosedMeshesGluesThePatches) {
  const testing::ClosedRun run =
      testing::run_closed_pipeline(testing::closed(600, 43, ClosedShape::blobby, "s"),
                                   testing::closed(500, 44, ClosedShape::ellipsoid, "t"),
                                   std::nullopt, priority_control_preset("ease"), CheckLevel::none);
  // (The overlay works on the refined meshes: Steiner vertices are part of both.)
  expect_overlay_of(run.morph, run.pair.source.mesh, run.pair.target.mesh, 0);
}

TEST(EmbeddingOverlay, IsManyTimesLargerThanTheProgressiveMeshesOnRealModels) {
  const auto cow = testing::shared_model("cow.off"), horse = testing::shared_model("horse.off");
  if (cow.empty()) GTEST_SKIP() << "../shared/models not present";
  const testing::ClosedRun run =
      testing::run_closed_pipeline(load_input_mesh(cow), load_input_mesh(horse), std::nullopt,
                                   priority_control_preset("ease"), CheckLevel::none);
  const OverlayMorph overlay = build_embedding_overlay(run.morph);
  const int bound =
      run.morph.source_vertex_count + run.morph.target_vertex_count - run.morph.matched_vertices;
  EXPECT_GT(overlay.vertex_count(), 2 * bound);
  const TriangleMesh mid = overlay.mesh_at(0.5);
  EXPECT_NO_THROW(validate_mesh(mid, "overlay"));
}

}  // namespace
}  // namespace metamorph
