// The matching module on its own (src/matching/): PointGrid's nearest point against a brute
// force, and the matching along shared patch sides (matching/side_matching.h) checked on a
// closed pair: both patches of a side hold the same matches, every match is a mutual nearest
// pair by side parameter of the same side, and every patch's moved source embedding stays
// fold-over free.

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <set>

#include "embedding/embedding.h"
#include "matching/point_grid.h"
#include "matching/side_matching.h"
#include "pipeline/closed_layout.h"
#include "support.h"

namespace metamorph::testing {
namespace {

TEST(PointGrid, NearestEqualsABruteForceSearchWithTiesToTheSmallerIndex) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Point2> points;
  for (int i = 0; i < 500; ++i) points.push_back({u(random), u(random)});
  points.push_back(points[10]);  // a duplicate: the smaller index wins
  const PointGrid grid(points, [](int i) { return i % 3 != 0; });
  for (int q = 0; q < 300; ++q) {
    const Point2 p{1.2 * u(random), 1.2 * u(random)};
    int best = -1;
    double best_d = 0.0;
    for (int i = 0; i < static_cast<int>(points.size()); ++i) {
      if (i % 3 == 0) continue;
      const double d = std::hypot(points[i].x - p.x, points[i].y - p.y);
      if (best < 0 || d < best_d) best = i, best_d = d;
    }
    const int found = grid.nearest(p);
    ASSERT_GE(found, 0);
    EXPECT_EQ(std::hypot(points[found].x - p.x, points[found].y - p.y), best_d) << "query " << q;
  }
  EXPECT_EQ(grid.nearest(points[10]), 10);
  EXPECT_EQ(PointGrid(points, [](int) { return false; }).nearest({0, 0}), -1);
}

/// Index of the interior path entry whose parameter is nearest to x (brute force).
int nearest_interior(const std::vector<double>& params, double x) {
  int best = -1;
  for (int i = 1; i + 1 < static_cast<int>(params.size()); ++i)
    if (best < 0 || std::abs(params[i] - x) < std::abs(params[best] - x)) best = i;
  return best;
}

TEST(SideMatching, BothPatchesOfASideAgreeOnMutualNearestFoldOverFreeMatches) {
  const InputMesh s = closed(900, 11, ClosedShape::blobby, "s");
  const InputMesh t = closed(700, 12, ClosedShape::blobby, "t");
  SurfacePair pair = layout_closed_pair(s, t, {}).take();
  const Status failed = embed_patches(pair);
  ASSERT_FALSE(failed) << failed->message();
  match_patches(pair);
  const PatchLayout& layout = pair.layout;
  int side_matches = 0;
  for (std::size_t e = 0; e < layout.edges.size(); ++e) {
    const auto& sp = layout.source_paths[e];
    const auto& tp = layout.target_paths[e];
    const auto& ss = pair.source_side_params[e];
    const auto& ts = pair.target_side_params[e];
    const std::set<int> target_on_side(tp.begin() + 1, tp.end() - 1);
    std::vector<std::set<std::pair<int, int>>> seen;  // per holding patch: (source, target)
    for (const PatchPair& patch : pair.patches) {
      const auto& f = patch.features;
      if (!std::count(f.begin(), f.end(), layout.edges[e][0]) ||
          !std::count(f.begin(), f.end(), layout.edges[e][1]))
        continue;
      std::map<int, int> local_of;
      for (int l = 0; l < static_cast<int>(patch.source_vertex.size()); ++l)
        local_of[patch.source_vertex[l]] = l;
      std::set<std::pair<int, int>> matches;
      for (std::size_t i = 1; i + 1 < sp.size(); ++i) {
        const int j = patch.matching.source_to_target[local_of.at(sp[i])];
        if (j >= 0) matches.insert({sp[i], patch.target_vertex[j]});
      }
      seen.push_back(std::move(matches));
    }
    ASSERT_EQ(seen.size(), 2u) << "layout edge " << e;
    EXPECT_EQ(seen[0], seen[1]) << "the two patches of side " << e << " disagree";
    for (const auto& [sv, tv] : seen[0]) {
      ASSERT_TRUE(target_on_side.contains(tv)) << "a side vertex matched off its side";
      const int i = static_cast<int>(std::find(sp.begin(), sp.end(), sv) - sp.begin());
      const int j = static_cast<int>(std::find(tp.begin(), tp.end(), tv) - tp.begin());
      EXPECT_EQ(nearest_interior(ts, ss[i]), j);
      EXPECT_EQ(nearest_interior(ss, ts[j]), i);
      ++side_matches;
    }
  }
  EXPECT_GT(side_matches, 0) << "no side vertex was matched: the test checks nothing";
  for (const PatchPair& patch : pair.patches)
    EXPECT_EQ(first_folded_face(patch.source_mesh.faces, patch.matching.snapped_source), -1);
}

TEST(SideMatching, ADiskMatchesItsOwnSidesWithoutSharedSides) {
  // A lone disk has no layout edges: match_patches matches its side vertices inside the patch
  // (match_vertices with match_sides on), the same as matching the one patch directly.
  const InputMesh s = make_input_mesh(make_random_disk(600, 3), "s");
  const InputMesh t = make_input_mesh(make_random_disk(500, 4), "t");
  SurfacePair pair = embed_disk_pair(s, t, std::nullopt);
  ASSERT_TRUE(pair.layout.edges.empty());
  match_patches(pair);
  const PatchPair& patch = pair.patches[0];
  const VertexMatching direct =
      match_vertices({&patch.source_mesh, &patch.source_layout, patch.source_embedding.positions},
                     {&patch.target_mesh, &patch.target_layout, patch.target_embedding.positions});
  EXPECT_EQ(patch.matching.source_to_target, direct.source_to_target);
  int boundary_matches = 0;
  for (int v = 0; v < patch.source_mesh.num_vertices(); ++v)
    boundary_matches +=
        patch.source_layout.is_boundary(v) && patch.matching.source_to_target[v] >= 0;
  EXPECT_GT(boundary_matches, static_cast<int>(pair.layout.features.size()))
      << "only the corners were matched on the boundary";
}

}  // namespace
}  // namespace metamorph::testing
