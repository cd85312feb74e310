#pragma once
// Nearest-neighbour searches among 3-D points: a kd-tree built once and queried many times
// (nanoflann's KDTreeSingleIndexAdaptor). The correspondence stage searches the same target
// proxy in every ICP round of every candidate; building the tree once per point set, and a
// tree that builds and searches faster than CGAL's Orthogonal_k_neighbor_search, is what keeps
// those searches a small part of the stage (docs/correspondence.md, "Cost"). In mesh/ so that
// the extrinsic fit's ICP (layout/feature_selection.h) searches with it too.

#include <memory>
#include <vector>

#include "mesh/triangle_mesh.h"

namespace metamorph {

class PointIndex {
 public:
  /// \pre points outlives the index and is not changed while it exists
  explicit PointIndex(const std::vector<Vec3>& points);
  ~PointIndex();
  PointIndex(const PointIndex&) = delete;
  PointIndex& operator=(const PointIndex&) = delete;

  /// The nearest point to each query (ties: whichever the tree meets first).
  std::vector<int> nearest(const std::vector<Vec3>& queries) const;

  /// The nearest point to each query, the search bounded from its start by the distance to
  /// `hints[i]` (a point known to be near: the previous ICP round's nearest). The same points
  /// as nearest(queries) except on an exact tie of distances with the hint (then the hint);
  /// fewer tree nodes are visited when the hint is close.
  /// \pre hints.size() == queries.size(), every hint a point index
  std::vector<int> nearest(const std::vector<Vec3>& queries, const std::vector<int>& hints) const;

  /// The `k` nearest points to each query, nearest first, flattened (k entries per query;
  /// with fewer points than k the missing entries repeat the last found).
  /// \pre k >= 1
  std::vector<int> nearest(const std::vector<Vec3>& queries, int k) const;

 private:
  struct Tree;
  std::unique_ptr<Tree> tree_;
};

}  // namespace metamorph
