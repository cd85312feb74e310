// Embedding (fold-over free, boundary exactly on the sides), dividing-edge repair, corner
// choice, vertex matching and the reference maps.

#include <gtest/gtest.h>

#include <cmath>

#include "core/errors.h"
#include "embedding/surface_map.h"
#include "mesh/generate.h"
#include "support.h"

namespace metamorph::testing {
namespace {

TEST(Embedding, RandomDisksAreFoldOverFreeWithBoundaryOnTheSides) {
  for (int seed = 0; seed < 20; ++seed) {
    const InputMesh s = make_input_mesh(make_random_disk(100 + 150 * seed, seed), "s");
    const InputMesh t = make_input_mesh(make_random_disk(3000 - 120 * seed, 100 + seed), "t");
    const SurfacePair pair = embed_disk_pair(s, t, std::nullopt);
    for (const auto* side : {&s, &t}) {
      const BoundaryLayout& layout =
          side == &s ? pair.patches[0].source_layout : pair.patches[0].target_layout;
      const Embedding& e =
          side == &s ? pair.patches[0].source_embedding : pair.patches[0].target_embedding;
      const TriangleMesh& mesh = side == &s ? pair.source.mesh : pair.target.mesh;
      EXPECT_EQ(first_folded_face(mesh.faces, e.positions), -1) << "seed " << seed;
      EXPECT_FALSE(find_dividing_edge(mesh, layout).has_value());
      const int k = layout.corner_count();
      for (int v : layout.loop) {
        const int sd = layout.side_of[v];
        EXPECT_EQ(
            orient2d(pair.domain.corner(sd), pair.domain.corner((sd + 1) % k), e.positions[v]), 0);
      }
    }
    EXPECT_EQ(pair.patches[0].source_layout.corner_count(),
              pair.patches[0].target_layout.corner_count());
  }
}

TEST(Embedding, LargePatchesSatisfyTheirMeanValueEquationsToRounding) {
  // 60k+ unknowns take the direct solve (UMFPACK) first: the embedding must be fold-over free
  // and solve the mean-value equations to rounding (the iteration stops at a 1e-10 residual).
  const InputMesh s = make_input_mesh(make_random_disk(64000, 7), "s");
  const InputMesh t = make_input_mesh(make_random_disk(400, 8), "t");
  const SurfacePair pair = embed_disk_pair(s, t, std::nullopt);
  const TriangleMesh& mesh = pair.source.mesh;
  const BoundaryLayout& layout = pair.patches[0].source_layout;
  const Embedding& e = pair.patches[0].source_embedding;
  ASSERT_EQ(e.weights_used, EmbeddingWeights::mean_value);
  EXPECT_EQ(first_folded_face(mesh.faces, e.positions), -1);
  int unknowns = 0;
  for (int v = 0; v < mesh.num_vertices(); ++v) unknowns += !layout.is_boundary(v);
  ASSERT_GE(unknowns, 60000);
  // Residual of each interior vertex's equation, relative to its weights (Floater's
  // tan(angle / 2) / length per face corner), recomputed here from the mesh.
  std::vector<double> rx(mesh.num_vertices(), 0.0), ry(rx), weight(rx);
  for (const Face& f : mesh.faces)
    for (int i = 0; i < 3; ++i) {
      const int a = f[i], b = f[(i + 1) % 3], c = f[(i + 2) % 3];
      const Vec3 eb = mesh.positions[b] - mesh.positions[a];
      const Vec3 ec = mesh.positions[c] - mesh.positions[a];
      const double tan_half = eb.cross(ec).norm() / (eb.norm() * ec.norm() + eb.dot(ec));
      for (const auto& [u, w] :
           {std::pair{b, tan_half / eb.norm()}, std::pair{c, tan_half / ec.norm()}}) {
        rx[a] += w * (e.positions[a].x - e.positions[u].x);
        ry[a] += w * (e.positions[a].y - e.positions[u].y);
        weight[a] += w;
      }
    }
  double worst = 0.0;
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (!layout.is_boundary(v)) worst = std::max(worst, std::hypot(rx[v], ry[v]) / weight[v]);
  EXPECT_LT(worst, 1e-13);
}

TEST(Embedding, DividingEdgesAreSplitBySteinerVertices) {
  // A fan: every interior edge of a triangle strip along the boundary joins boundary vertices.
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}, {3, 1, 0}, {0, 1, 0}};
  m.faces = {{0, 1, 5}, {1, 2, 5}, {2, 3, 4}, {2, 4, 5}};
  const InputMesh s = make_input_mesh(m, "fan");
  const InputMesh t = make_input_mesh(make_random_disk(200, 4), "t");
  const std::vector<int>& sl = s.topology.boundary_loops[0];
  const std::vector<int>& tl = t.topology.boundary_loops[0];
  // Corners 0, 4, 5: interior edge (2, 4) joins vertex 2 and corner 4, both on side 0 -> 4.
  std::vector<VertexPair> pairs;
  for (int c : {0, 4, 5}) {
    const int pos = static_cast<int>(std::find(sl.begin(), sl.end(), c) - sl.begin());
    pairs.push_back({c, tl[pos * tl.size() / sl.size()]});
  }
  const SurfacePair pair = embed_disk_pair(s, t, pairs);
  EXPECT_EQ(pair.layout.features.size(), 3u);  // no corner is added
  EXPECT_GT(pair.layout.source_steiner_vertices, 0);
  EXPECT_EQ(pair.source.mesh.num_vertices(),
            s.mesh.num_vertices() + pair.layout.source_steiner_vertices);
  EXPECT_FALSE(find_dividing_edge(pair.source.mesh, pair.patches[0].source_layout).has_value());
  EXPECT_EQ(first_folded_face(pair.source.mesh.faces, pair.patches[0].source_embedding.positions),
            -1);
}

/// An annulus whose inner ring continues into a closed horn of `rings` rings: a long protrusion.
TriangleMesh disk_with_horn(int rings) {
  const int segments = 32;
  TriangleMesh m;
  auto ring = [&](double radius, double z) {
    std::vector<int> ids;
    for (int k = 0; k < segments; ++k) {
      const double a = 2.0 * M_PI * k / segments;
      ids.push_back(m.num_vertices());
      m.positions.emplace_back(radius * std::cos(a), radius * std::sin(a), z);
    }
    return ids;
  };
  auto strip = [&](const std::vector<int>& a, const std::vector<int>& b, bool flip) {
    for (int k = 0; k < segments; ++k) {
      const int a0 = a[k], a1 = a[(k + 1) % segments], b0 = b[k], b1 = b[(k + 1) % segments];
      if (flip) {
        m.faces.push_back({a0, b1, b0});
        m.faces.push_back({a0, a1, b1});
      } else {
        m.faces.push_back({a0, b0, b1});
        m.faces.push_back({a0, b1, a1});
      }
    }
  };
  std::vector<std::vector<int>> annulus;
  for (int i = 0; i < 12; ++i) annulus.push_back(ring(1.0 + 4.0 * i / 11.0, 0.0));
  for (int i = 0; i + 1 < 12; ++i) strip(annulus[i], annulus[i + 1], false);
  std::vector<int> previous = annulus[0];
  for (int j = 1; j < rings; ++j) {
    std::vector<int> next = ring(std::max(0.05, 1.0 - static_cast<double>(j) / rings), 0.5 * j);
    strip(previous, next, true);
    previous = next;
  }
  const int tip = m.num_vertices();
  m.positions.emplace_back(0.0, 0.0, 0.5 * rings);
  for (int k = 0; k < segments; ++k)
    m.faces.push_back({previous[k], previous[(k + 1) % segments], tip});
  return m;
}

TEST(Embedding, LongProtrusionsEmbedOrFailClearly) {
  const InputMesh other = make_input_mesh(make_random_disk(500, 3), "other.obj");
  // A horn of 100 rings still embeds fold-over free (exactly checked) ...
  const InputMesh moderate = make_input_mesh(disk_with_horn(100), "horn100.off");
  const SurfacePair pair = embed_disk_pair(moderate, other, std::nullopt);
  EXPECT_EQ(first_folded_face(moderate.mesh.faces, pair.patches[0].source_embedding.positions), -1);
  // ... one of 400 rings is squeezed below double precision: a clear error naming the file.
  const InputMesh extreme = make_input_mesh(disk_with_horn(400), "horn400.off");
  try {
    embed_disk_pair(extreme, other, std::nullopt);
    ADD_FAILURE() << "a folded embedding was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("horn400.off: "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("protrusion"), std::string::npos) << e.what();
  }
}

TEST(Embedding, RejectsBadPairs) {
  const InputMesh s = make_input_mesh(make_random_disk(300, 1), "s");
  const InputMesh t = make_input_mesh(make_random_disk(300, 2), "t");
  const auto& sl = s.topology.boundary_loops[0];
  const auto& tl = t.topology.boundary_loops[0];
  const int n = static_cast<int>(std::min(sl.size(), tl.size()));
  EXPECT_THROW(embed_disk_pair(
                   s, t, std::vector<VertexPair>{{sl[0], tl[0]}, {sl[n / 2], tl[n / 2]}}, "p.txt"),
               InputError);
  // Reversed cyclic order on the target.
  EXPECT_THROW(
      embed_disk_pair(s, t,
                      std::vector<VertexPair>{
                          {sl[0], tl[0]}, {sl[n / 3], tl[2 * n / 3]}, {sl[2 * n / 3], tl[n / 3]}},
                      "p.txt"),
      InputError);
  // An interior vertex.
  int interior = 0;
  while (std::find(sl.begin(), sl.end(), interior) != sl.end()) ++interior;
  EXPECT_THROW(embed_disk_pair(
                   s, t,
                   std::vector<VertexPair>{
                       {interior, tl[0]}, {sl[n / 3], tl[n / 3]}, {sl[2 * n / 3], tl[2 * n / 3]}},
                   "p.txt"),
               InputError);
}

TEST(VertexMatching, OneToOneFoldOverFreeAndCornersMatched) {
  const InputMesh s = make_input_mesh(make_random_disk(2000, 21), "s");
  const InputMesh t = make_input_mesh(make_random_disk(1500, 22), "t");
  SurfacePair pair = embed_disk_pair(s, t, std::nullopt);
  match_patches(pair);
  const VertexMatching& m = pair.patches[0].matching;
  EXPECT_EQ(first_folded_face(s.mesh.faces, m.snapped_source), -1);
  int count = 0;
  for (int v = 0; v < s.mesh.num_vertices(); ++v) {
    const int j = m.source_to_target[v];
    if (j < 0) continue;
    ++count;
    EXPECT_EQ(m.target_to_source[j], v);
    EXPECT_EQ(m.snapped_source[v], pair.patches[0].target_embedding.positions[j]);
    const BoundaryLayout &sl = pair.patches[0].source_layout, &tl = pair.patches[0].target_layout;
    EXPECT_EQ(sl.is_boundary(v), tl.is_boundary(j));
    if (sl.is_boundary(v) && sl.corner_index_of[v] < 0) {
      EXPECT_EQ(sl.side_of[v], tl.side_of[j]);
    }
  }
  EXPECT_EQ(count, m.matched);
  EXPECT_GT(m.matched, 100);
  for (const VertexPair& c : pair.layout.features)
    EXPECT_EQ(m.source_to_target[c.source], c.target);
}

TEST(SurfaceMap, ReproducesVerticesAndInterpolatesInside) {
  const InputMesh s = make_input_mesh(make_random_disk(500, 5), "s");
  const SurfacePair pair = embed_disk_pair(s, s, std::nullopt);
  const SurfaceMap map(s.mesh, pair.patches[0].source_embedding.positions);
  for (int v = 0; v < s.mesh.num_vertices(); ++v)
    EXPECT_EQ(map.evaluate(pair.patches[0].source_embedding.positions[v]), s.mesh.positions[v]);
  const Face& f = s.mesh.faces[10];
  const auto& e = pair.patches[0].source_embedding.positions;
  const Point2 c{(e[f[0]].x + e[f[1]].x + e[f[2]].x) / 3, (e[f[0]].y + e[f[1]].y + e[f[2]].y) / 3};
  const Vec3 expected =
      (s.mesh.positions[f[0]] + s.mesh.positions[f[1]] + s.mesh.positions[f[2]]) / 3;
  EXPECT_LT((map.evaluate(c) - expected).norm(), 1e-9);
}

}  // namespace
}  // namespace metamorph::testing
