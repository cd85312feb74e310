// The layout module on its own (src/layout/): the one-rings and edge-path distances of
// mesh_paths against a brute-force reference, the shared search (mesh/edge_path_search.h) as
// A* towards a goal (the distance Dijkstra finds, its path a chain of mesh edges), blocked
// vertices and its reset, and build_patch_layout's result checked as the
// cell complex it must be (paper section 3.1): 2k - 4 patches and 3k - 6 edges, every path a
// chain of mesh edges, paths disjoint except at their features, every patch region a disk whose
// corners are its three features, and the same patches around every feature, in the same
// cyclic order, on both meshes.

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <map>
#include <set>

#include "core/errors.h"
#include "layout/mesh_paths.h"
#include "layout/patch_layout.h"
#include "mesh/edge_path_search.h"
#include "mesh/generate.h"
#include "mesh/mesh_topology.h"

namespace metamorph {
namespace {

/// Bellman-Ford over every directed mesh edge: the reference the Dijkstra must equal.
std::vector<double> brute_force_distances(const TriangleMesh& mesh, int source) {
  std::vector<double> d(mesh.num_vertices(), std::numeric_limits<double>::infinity());
  d[source] = 0.0;
  for (bool changed = true; changed;) {
    changed = false;
    for (const Face& f : mesh.faces)
      for (int i = 0; i < 3; ++i) {
        const int a = f[i], b = f[(i + 1) % 3];
        const double w = (mesh.positions[a] - mesh.positions[b]).norm();
        for (auto [p, q] : {std::pair(a, b), std::pair(b, a)})
          if (d[p] + w < d[q]) d[q] = d[p] + w, changed = true;
      }
  }
  return d;
}

TEST(MeshPaths, RingsListTheFacesAroundEachVertexCounterClockwise) {
  const TriangleMesh mesh = make_random_closed(300, 5, ClosedShape::blobby);
  const VertexRings rings(mesh);
  std::set<std::array<int, 3>> faces;  // rotated to start at their smallest vertex
  auto canonical = [](std::array<int, 3> f) {
    std::rotate(f.begin(), std::min_element(f.begin(), f.end()), f.end());
    return f;
  };
  for (const Face& f : mesh.faces) faces.insert(canonical({f[0], f[1], f[2]}));
  std::size_t corners = 0;
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const auto ring = rings.ring(v);
    ASSERT_EQ(rings.degree(v), static_cast<int>(ring.size()));
    for (std::size_t i = 0; i < ring.size(); ++i) {
      EXPECT_TRUE(faces.contains(canonical({v, ring[i], ring[(i + 1) % ring.size()]})))
          << "vertex " << v << " ring entry " << i;
      EXPECT_EQ(rings.position_in_ring(v, ring[i]), static_cast<int>(i));
    }
    corners += ring.size();
  }
  EXPECT_EQ(corners, 3 * mesh.faces.size());  // every face once at each of its corners
  EXPECT_EQ(rings.position_in_ring(0, 0), -1);
}

TEST(MeshPaths, EdgePathDistancesEqualABruteForceReference) {
  const TriangleMesh mesh = make_random_closed(250, 9, ClosedShape::spiky);
  const VertexRings rings(mesh);
  const int sources[1] = {17};
  const std::vector<double> d = edge_path_distances(mesh, rings, sources);
  const std::vector<double> reference = brute_force_distances(mesh, 17);
  for (int v = 0; v < mesh.num_vertices(); ++v)
    EXPECT_NEAR(d[v], reference[v], 1e-12 * (1.0 + reference[v])) << "vertex " << v;
  // Lowering by a second source gives the minimum of the two fields.
  std::vector<double> lowered = d;
  lower_edge_path_distances(mesh, rings, 140, lowered);
  const std::vector<double> second = brute_force_distances(mesh, 140);
  for (int v = 0; v < mesh.num_vertices(); ++v)
    EXPECT_NEAR(lowered[v], std::min(reference[v], second[v]), 1e-12 * (1.0 + reference[v]));
}

TEST(EdgePathSearch, AStarTowardsAGoalFindsTheDijkstraDistanceAlongMeshEdges) {
  const TriangleMesh mesh = make_random_closed(250, 9, ClosedShape::spiky);
  const VertexRings rings(mesh);
  const int from = 17, goal = 140;
  const std::vector<double> reference = brute_force_distances(mesh, from);
  auto length = [&](int v, int u) { return (mesh.positions[u] - mesh.positions[v]).norm(); };
  auto neighbours = [&](int v) { return rings.ring(v); };
  auto through = [&](int v, int u, double d) { return d + length(v, u); };
  EdgePathSearch search(mesh.num_vertices());
  for (int round = 0; round < 2; ++round) {  // the second after a reset: the same answer
    search.reset();
    auto bound = [&](int v) { return (mesh.positions[v] - mesh.positions[goal]).norm(); };
    search.start(from, 0.0, bound(from));
    const int reached =
        search.run(neighbours, through, bound, [&](double, int v) { return v == goal; });
    ASSERT_EQ(reached, goal);
    EXPECT_NEAR(search.distance(goal), reference[goal], 1e-12 * reference[goal]);
    const std::vector<int> path = search.path_to(goal);
    ASSERT_GE(path.size(), 2u);
    EXPECT_EQ(path.front(), from);
    EXPECT_EQ(path.back(), goal);
    double sum = 0.0;
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
      EXPECT_GE(rings.position_in_ring(path[i], path[i + 1]), 0) << "not a mesh edge at " << i;
      sum += length(path[i], path[i + 1]);
    }
    EXPECT_NEAR(sum, reference[goal], 1e-12 * reference[goal]);
  }
  // Blocking every neighbour of the goal leaves it unreached, and the stop is never asked for it.
  std::vector<char> blocked(mesh.num_vertices(), 0);
  for (int u : rings.ring(goal)) blocked[u] = 1;
  search.reset();
  search.start(from);
  const int reached = search.run(
      neighbours,
      [&](int v, int u, double d) {
        return blocked[u] ? EdgePathSearch::kUnreached : through(v, u, d);
      },
      kNoBound, [&](double, int v) { return v == goal; });
  EXPECT_EQ(reached, -1);
  EXPECT_EQ(search.distance(goal), EdgePathSearch::kUnreached);
  EXPECT_EQ(search.previous(goal), -1);
}

/// The vertex of `mesh` nearest to `direction` scaled far out: a feature at the same place on
/// two different meshes of one shape.
int extreme_vertex(const TriangleMesh& mesh, const Vec3& direction) {
  int best = 0;
  for (int v = 1; v < mesh.num_vertices(); ++v)
    if (mesh.positions[v].dot(direction) > mesh.positions[best].dot(direction)) best = v;
  return best;
}

struct LaidOut {
  TriangleMesh source, target;
  std::vector<VertexPair> features;
  PatchLayout layout;
};

LaidOut lay_out(int source_vertices, int target_vertices, int k) {
  LaidOut out{make_random_closed(source_vertices, 3, ClosedShape::sphere),
              make_random_closed(target_vertices, 4, ClosedShape::sphere),
              {},
              {}};
  const std::vector<Vec3> directions = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0},
                                        {0, 0, 1}, {0, 0, -1}, {1, 1, 1}, {-1, -1, 1}};
  for (int i = 0; i < k; ++i)
    out.features.push_back(
        {extreme_vertex(out.source, directions[i]), extreme_vertex(out.target, directions[i])});
  out.layout = build_patch_layout({&out.source, "s"}, {&out.target, "t"}, out.features);
  return out;
}

/// The patches around feature f, in the cyclic order of the mesh faces around its vertex.
std::vector<int> patches_around(const TriangleMesh& mesh, const std::vector<int>& face_patch,
                                int vertex) {
  const VertexRings rings(mesh);
  const VertexFaces around = vertex_faces(mesh);
  const auto ring = rings.ring(vertex);
  std::vector<int> order;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const int a = ring[i], b = ring[(i + 1) % ring.size()];
    for (int j = around.offsets[vertex]; j < around.offsets[vertex + 1]; ++j) {
      const Face& f = mesh.faces[around.faces[j]];
      if (std::count(f.begin(), f.end(), a) && std::count(f.begin(), f.end(), b)) {
        const int p = face_patch[around.faces[j]];
        if (order.empty() || (order.back() != p && order.front() != p)) order.push_back(p);
      }
    }
  }
  std::rotate(order.begin(), std::min_element(order.begin(), order.end()), order.end());
  return order;
}

void expect_cell_complex(const TriangleMesh& mesh, const std::vector<std::vector<int>>& paths,
                         const std::vector<int>& face_patch, const PatchLayout& layout,
                         bool source) {
  const std::set<std::uint64_t> edges = [&] {
    std::set<std::uint64_t> e;
    for (const auto& [a, b] : unique_edges(mesh)) e.insert(undirected_edge_key(a, b));
    return e;
  }();
  std::map<int, int> uses;  // vertex -> paths through its interior
  for (std::size_t e = 0; e < paths.size(); ++e) {
    const std::vector<int>& path = paths[e];
    ASSERT_GE(path.size(), 2u);
    const VertexPair& a = layout.features[layout.edges[e][0]];
    const VertexPair& b = layout.features[layout.edges[e][1]];
    EXPECT_EQ(path.front(), source ? a.source : a.target);
    EXPECT_EQ(path.back(), source ? b.source : b.target);
    for (std::size_t i = 0; i + 1 < path.size(); ++i)
      EXPECT_TRUE(edges.contains(undirected_edge_key(path[i], path[i + 1])))
          << "path " << e << " step " << i << " is not a mesh edge";
    for (std::size_t i = 1; i + 1 < path.size(); ++i) ++uses[path[i]];
  }
  for (const auto& [v, n] : uses) EXPECT_EQ(n, 1) << "vertex " << v << " is on " << n << " paths";
  for (const VertexPair& f : layout.features)
    EXPECT_FALSE(uses.contains(source ? f.source : f.target));
  ASSERT_EQ(face_patch.size(), mesh.faces.size());
  for (int p = 0; p < static_cast<int>(layout.patches.size()); ++p) {
    TriangleMesh patch;
    std::map<int, int> local;
    for (int f = 0; f < mesh.num_faces(); ++f) {
      if (face_patch[f] != p) continue;
      Face lf{};
      for (int i = 0; i < 3; ++i) {
        const auto [it, fresh] = local.try_emplace(mesh.faces[f][i], patch.num_vertices());
        if (fresh) patch.positions.push_back(mesh.positions[mesh.faces[f][i]]);
        lf[i] = it->second;
      }
      patch.faces.push_back(lf);
    }
    ASSERT_FALSE(patch.faces.empty()) << "patch " << p << " has no face";
    const MeshTopology t = analyze_topology(patch);
    EXPECT_EQ(t.boundary_loops.size(), 1u) << "patch " << p;
    EXPECT_EQ(t.genus, 0) << "patch " << p;
    for (int f : layout.patches[p]) {
      const int v = source ? layout.features[f].source : layout.features[f].target;
      EXPECT_TRUE(local.contains(v)) << "patch " << p << " lacks its corner " << f;
    }
  }
}

TEST(PatchLayout, IsTheSameCellComplexOnBothMeshes) {
  for (int k : {4, 6, 8}) {
    SCOPED_TRACE("k = " + std::to_string(k));
    const LaidOut run = lay_out(500, 700, k);
    const PatchLayout& layout = run.layout;
    ASSERT_EQ(layout.patches.size(), static_cast<std::size_t>(2 * k - 4));
    ASSERT_EQ(layout.edges.size(), static_cast<std::size_t>(3 * k - 6));
    EXPECT_EQ(layout.source_paths.size(), layout.edges.size());
    EXPECT_EQ(run.source.num_vertices(), 500 + layout.source_steiner_vertices);
    expect_cell_complex(run.source, layout.source_paths, layout.source_face_patch, layout, true);
    expect_cell_complex(run.target, layout.target_paths, layout.target_face_patch, layout, false);
    // Every layout edge borders exactly two patches, and the patches agree with the edges.
    std::map<std::pair<int, int>, int> borders;
    for (const auto& t : layout.patches)
      for (int i = 0; i < 3; ++i) ++borders[std::minmax(t[i], t[(i + 1) % 3])];
    for (const auto& [a, b] : layout.edges) EXPECT_EQ((borders[std::minmax(a, b)]), 2);
    for (int f = 0; f < k; ++f)
      EXPECT_EQ(patches_around(run.source, layout.source_face_patch, layout.features[f].source),
                patches_around(run.target, layout.target_face_patch, layout.features[f].target))
          << "feature " << f << ": the patches around it differ";
  }
}

TEST(PatchLayout, FewerThanFourFeaturesAreRefusedNamingThePairsFile) {
  TriangleMesh s = make_random_closed(200, 1, ClosedShape::sphere);
  TriangleMesh t = make_random_closed(200, 2, ClosedShape::sphere);
  PatchLayoutOptions options;
  options.pairs_file = "three.pairs";
  // A caller that can retry gets the failure as a value; build_patch_layout raises it.
  const Outcome<PatchLayout> tried =
      try_patch_layout({&s, "s"}, {&t, "t"}, {{0, 0}, {5, 5}, {9, 9}}, options);
  ASSERT_FALSE(tried.ok());
  EXPECT_EQ(tried.failure().file, "three.pairs");
  EXPECT_EQ(tried.failure().message(), "three.pairs: " + tried.failure().problem);
  try {
    build_patch_layout({&s, "s"}, {&t, "t"}, {{0, 0}, {5, 5}, {9, 9}}, options);
    FAIL() << "three features were accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "three.pairs");
    EXPECT_NE(e.problem().find("at least 4"), std::string::npos) << e.problem();
    EXPECT_EQ(e.problem(), tried.failure().problem);
  }
}

TEST(PatchLayout, AvoidedVerticesAreOnNoPath) {
  TriangleMesh s = make_random_closed(600, 3, ClosedShape::sphere);
  TriangleMesh t = make_random_closed(650, 4, ClosedShape::sphere);
  std::vector<VertexPair> features;
  for (const Vec3& d : {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0), Vec3(0, 0, 1),
                        Vec3(0, 0, -1)})
    features.push_back({extreme_vertex(s, d), extreme_vertex(t, d)});
  // Vertices halfway between two features, where the shortest paths would run.
  const Vec3 between = Vec3(1, 1, 0).normalized();
  PatchLayoutOptions options;
  options.avoid_source = {extreme_vertex(s, between)};
  options.avoid_target = {extreme_vertex(t, between)};
  const PatchLayout layout = build_patch_layout({&s, "s"}, {&t, "t"}, features, options);
  for (const auto& path : layout.source_paths)
    EXPECT_EQ(std::count(path.begin(), path.end(), options.avoid_source[0]), 0);
  for (const auto& path : layout.target_paths)
    EXPECT_EQ(std::count(path.begin(), path.end(), options.avoid_target[0]), 0);
}

TEST(PatchLayout, TracingBothMeshesAtOnceGivesTheSameLayout) {
  // The large-mesh path (two threads per candidate) forced on a small pair: every path,
  // patch and Steiner split must be those of tracing one mesh after the other.
  for (int k : {6, 8}) {
    SCOPED_TRACE("k = " + std::to_string(k));
    LaidOut serial = lay_out(500, 700, k);
    TriangleMesh s = make_random_closed(500, 3, ClosedShape::sphere);
    TriangleMesh t = make_random_closed(700, 4, ClosedShape::sphere);
    PatchLayoutOptions options;
    options.threads = 2;
    options.parallel_trace_from = 0;
    const PatchLayout parallel = build_patch_layout({&s, "s"}, {&t, "t"}, serial.features, options);
    EXPECT_EQ(parallel.edges, serial.layout.edges);
    EXPECT_EQ(parallel.patches, serial.layout.patches);
    EXPECT_EQ(parallel.source_paths, serial.layout.source_paths);
    EXPECT_EQ(parallel.target_paths, serial.layout.target_paths);
    EXPECT_EQ(parallel.source_face_patch, serial.layout.source_face_patch);
    EXPECT_EQ(parallel.target_face_patch, serial.layout.target_face_patch);
    EXPECT_EQ(s.faces, serial.source.faces);
    EXPECT_EQ(t.faces, serial.target.faces);
  }
}

}  // namespace
}  // namespace metamorph
