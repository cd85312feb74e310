#include "mesh/point_index.h"

#include <algorithm>
#include <nanoflann.hpp>

namespace metamorph {

namespace {

/// nanoflann's result-set interface for one nearest point whose distance starts at a bound:
/// a point replaces the best only when strictly nearer, as in KNNResultSet of size 1.
struct BoundedNearest {
  double best;
  unsigned index;
  bool full() const { return true; }
  double worstDist() const { return best; }
  bool addPoint(double distance, unsigned i) {
    if (distance < best) best = distance, index = i;
    return true;
  }
};

}  // namespace

// Cloud and KdTree are members, not file-scope types: a class with a field of an anonymous
// namespace's type draws -Wsubobject-linkage when the file is compiled inside a unity unit.
struct PointIndex::Tree {
  /// nanoflann's dataset interface over the caller's points (no copy).
  struct Cloud {
    const std::vector<Vec3>* points;
    std::size_t kdtree_get_point_count() const { return points->size(); }
    double kdtree_get_pt(std::size_t i, std::size_t dim) const { return (*points)[i][dim]; }
    template <class Box>
    bool kdtree_get_bbox(Box&) const {
      return false;
    }
  };
  using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Cloud>,
                                                     Cloud, 3, unsigned>;
  Cloud cloud;
  KdTree tree;
  // Leaves of 10 points: nanoflann's default, a good balance of build and search time for the
  // few thousand to half a million points searched here.
  explicit Tree(const std::vector<Vec3>& points)
      : cloud{&points}, tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10)) {}
};

PointIndex::PointIndex(const std::vector<Vec3>& points) : tree_(std::make_unique<Tree>(points)) {}

PointIndex::~PointIndex() = default;

std::vector<int> PointIndex::nearest(const std::vector<Vec3>& queries) const {
  return nearest(queries, 1);
}

std::vector<int> PointIndex::nearest(const std::vector<Vec3>& queries,
                                     const std::vector<int>& hints) const {
  std::vector<int> out(queries.size(), 0);
  if (tree_->cloud.points->empty()) return out;
  for (std::size_t i = 0; i < queries.size(); ++i) {
    // The hint's distance by the tree's own metric: the bits the search compares with.
    const unsigned hint = static_cast<unsigned>(hints[i]);
    BoundedNearest result{tree_->tree.distance.evalMetric(queries[i].data(), hint, 3), hint};
    tree_->tree.findNeighbors(result, queries[i].data(), nanoflann::SearchParams());
    out[i] = static_cast<int>(result.index);
  }
  return out;
}

std::vector<int> PointIndex::nearest(const std::vector<Vec3>& queries, int k) const {
  std::vector<int> out(queries.size() * k, 0);
  const std::size_t n = tree_->cloud.points->size();
  if (n == 0) return out;
  std::vector<unsigned> index(k);
  std::vector<double> distance(k);
  for (std::size_t i = 0; i < queries.size(); ++i) {
    nanoflann::KNNResultSet<double, unsigned> result(static_cast<unsigned>(k));
    result.init(index.data(), distance.data());
    tree_->tree.findNeighbors(result, queries[i].data(), nanoflann::SearchParams());
    const std::size_t found = result.size();
    for (int j = 0; j < k; ++j)
      out[i * k + j] = static_cast<int>(index[std::min<std::size_t>(j, found - 1)]);
  }
  return out;
}

}  // namespace metamorph
