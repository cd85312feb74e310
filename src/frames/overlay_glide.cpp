// Over 500 lines: the jump pre-pass that skips groups below the keep
// threshold, clipping the old against the new triangles (the exact overlay) and placing its
// moving points share one GlideBuilder state; the groups are frames/edit_groups.cpp, which
// glides a morph keeps is frames/overlay_glide_limit.cpp.
#include "frames/overlay_glide.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <tuple>

#include "core/predicates.h"
#include "frames/edit_groups.h"
#include "frames/geomorph.h"
#include "frames/second_pass_edge_swap.h"
#include "transform/triangulation.h"

namespace metamorph {
namespace {

/// How far the crossings on one edge move from the domain crossing towards even spacing (0: not
/// at all; 1: evenly spaced), see GlideBuilder::spread_points.
/// Measured (docs/frame-quality.md): 1 raised the worst in-between 1st-percentile angle of
/// cow -> horse from 1.43 to 2.77 degrees.
constexpr double kCrossingSpread = 1.0;
/// How far a vertex's barycentric point moves towards its triangle's centroid.
/// (0.5 raised bunny -> horse's worst in-between smallest angle from 0.028 to 0.060 degrees.)
constexpr double kVertexPull = 0.5;

/// A vertex of the overlay while it is built: a morph vertex, or crossing k (~k).
struct Labelled {
  int label;
  Point2 at;
};

/// Crossings of one group, keyed by (old edge, new edge) with both edges as (min, max).
class Crossings {
 public:
  explicit Crossings(const std::vector<Point2>& domain) : domain_(domain) {}

  /// The label (~k) of the crossing of old edge (a, b) and new edge (c, d), which cross properly.
  Labelled get(int a, int b, int c, int d) {
    if (a > b) std::swap(a, b);
    if (c > d) std::swap(c, d);
    const auto key = std::array<int, 4>{a, b, c, d};
    const int k = find(key);
    if (k >= 0) return {~k, list_[k].at};
    const auto [u, w] = segment_crossing(domain_[a], domain_[b], domain_[c], domain_[d]);
    const Point2& pa = domain_[a];
    const Point2& pb = domain_[b];
    list_.push_back({key, u, w, {pa.x + u * (pb.x - pa.x), pa.y + u * (pb.y - pa.y)}});
    const int added = static_cast<int>(list_.size()) - 1;
    if (list_.size() > kScanned) {
      if (index_.empty())
        for (int i = 0; i < added; ++i) index_.emplace(list_[i].edges, i);
      index_.emplace(key, added);
    }
    return {~added, list_[added].at};
  }
  struct Entry {
    std::array<int, 4> edges;
    double u, w;
    Point2 at;
  };
  const std::vector<Entry>& list() const { return list_; }

 private:
  /// Most groups have a few crossings: a scan of the list beats a map up to about this many.
  static constexpr std::size_t kScanned = 16;
  int find(const std::array<int, 4>& key) const {
    if (list_.size() <= kScanned) {
      for (std::size_t i = 0; i < list_.size(); ++i)
        if (list_[i].edges == key) return static_cast<int>(i);
      return -1;
    }
    const auto it = index_.find(key);
    return it == index_.end() ? -1 : it->second;
  }

  const std::vector<Point2>& domain_;
  std::map<std::array<int, 4>, int> index_;  ///< filled once the list is longer than kScanned
  std::vector<Entry> list_;
};

/// A face's bounding box in the domain.
struct Box {
  double lo[2], hi[2];
};

Box box_of(const std::vector<Point2>& d, const Face& f) {
  Box b{{d[f[0]].x, d[f[0]].y}, {d[f[0]].x, d[f[0]].y}};
  for (int k = 1; k < 3; ++k) {
    const double x[2] = {d[f[k]].x, d[f[k]].y};
    for (int axis = 0; axis < 2; ++axis) {
      b.lo[axis] = std::min(b.lo[axis], x[axis]);
      b.hi[axis] = std::max(b.hi[axis], x[axis]);
    }
  }
  return b;
}

bool boxes_overlap(const Box& a, const Box& b) {
  for (int axis = 0; axis < 2; ++axis)
    if (a.hi[axis] < b.lo[axis] || b.hi[axis] < a.lo[axis]) return false;
  return true;
}

/// The boxes of `faces`, into `out`.
void boxes_of(const std::vector<Point2>& d, std::span<const Face> faces, std::vector<Box>& out) {
  out.clear();
  for (const Face& f : faces) out.push_back(box_of(d, f));
}

/// Edges with a common vertex never cross properly (an orientation through it is exactly 0):
/// most old and new edges of a group share one, and this skips their four orientation tests.
bool share_endpoint(int a, int b, int c, int d) { return a == c || a == d || b == c || b == d; }

/// 1 - cos of the smallest angle of a 2D triangle (ordered like the angle).
double domain_angle_quality(const Point2& a, const Point2& b, const Point2& c) {
  return smallest_angle_quality(Vec3(a.x, a.y, 0.0), Vec3(b.x, b.y, 0.0), Vec3(c.x, c.y, 0.0));
}

/// Sorts the points of a convex polygon counter-clockwise (exact orientation on their
/// coordinates) and splits it into triangles with strictly positive orientation; returns false
/// when the polygon has no area.
bool triangulate_convex(std::vector<Labelled>& poly, std::vector<Face>& out) {
  if (poly.size() < 3) return false;
  const auto pivot = std::min_element(poly.begin(), poly.end(), [](const auto& a, const auto& b) {
    return a.at.y < b.at.y || (a.at.y == b.at.y && a.at.x < b.at.x);
  });
  std::iter_swap(poly.begin(), pivot);
  const Point2 o = poly.front().at;
  std::sort(poly.begin() + 1, poly.end(), [&](const Labelled& a, const Labelled& b) {
    const int s = orient2d(o, a.at, b.at);
    if (s != 0) return s > 0;
    const double da = std::abs(a.at.x - o.x) + std::abs(a.at.y - o.y);
    const double db = std::abs(b.at.x - o.x) + std::abs(b.at.y - o.y);
    return da < db;
  });
  auto has_area = [](const std::vector<Labelled>& p) {
    for (std::size_t k = 2; k < p.size(); ++k)
      if (orient2d(p[0].at, p[1].at, p[k].at) != 0) return true;
    return false;
  };
  if (!has_area(poly)) return false;
  // Ears with positive area whose removal leaves a polygon with area; the best-shaped first
  // (largest smallest domain angle), so the overlay adds as few narrow triangles as it can.
  std::vector<Labelled> rest = poly, trial;
  while (rest.size() > 3) {
    std::size_t best = rest.size();
    double best_quality = -1.0;
    for (std::size_t i = 0; i < rest.size(); ++i) {
      const std::size_t prev = (i + rest.size() - 1) % rest.size(), next = (i + 1) % rest.size();
      if (orient2d(rest[prev].at, rest[i].at, rest[next].at) <= 0) continue;
      trial = rest;
      trial.erase(trial.begin() + static_cast<std::ptrdiff_t>(i));
      if (!has_area(trial)) continue;
      const double q = domain_angle_quality(rest[prev].at, rest[i].at, rest[next].at);
      if (q > best_quality) best_quality = q, best = i;
    }
    if (best == rest.size()) return false;
    const std::size_t prev = (best + rest.size() - 1) % rest.size(),
                      next = (best + 1) % rest.size();
    out.push_back({rest[prev].label, rest[best].label, rest[next].label});
    rest.erase(rest.begin() + static_cast<std::ptrdiff_t>(best));
  }
  if (orient2d(rest[0].at, rest[1].at, rest[2].at) <= 0) return false;
  out.push_back({rest[0].label, rest[1].label, rest[2].label});
  return true;
}

double signed_area(const Point2& a, const Point2& b, const Point2& c) {
  return 0.5 * ((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x));
}

/// Directed edges of `faces` without their reverse: the region's boundary, sorted, into `out`
/// (`edges`: scratch; both reused from group to group).
void boundary_of(std::span<const Face> faces, std::vector<std::array<int, 2>>& edges,
                 std::vector<std::array<int, 2>>& out) {
  edges.clear();
  for (const Face& f : faces)
    for (int k = 0; k < 3; ++k) edges.push_back({f[k], f[(k + 1) % 3]});
  std::sort(edges.begin(), edges.end());
  out.clear();
  for (const auto& e : edges)
    if (!std::binary_search(edges.begin(), edges.end(), std::array<int, 2>{e[1], e[0]}))
      out.push_back(e);
}

/// V - E + F of a set of faces (`edges`: scratch).
std::ptrdiff_t euler_characteristic(std::span<const Face> faces,
                                    std::vector<std::array<int, 2>>& edges) {
  std::vector<int> vertices;
  vertices.reserve(3 * faces.size());
  edges.clear();
  for (const Face& f : faces)
    for (int k = 0; k < 3; ++k) {
      vertices.push_back(f[k]);
      edges.push_back({std::min(f[k], f[(k + 1) % 3]), std::max(f[k], f[(k + 1) % 3])});
    }
  std::sort(vertices.begin(), vertices.end());
  std::sort(edges.begin(), edges.end());
  const auto v = std::unique(vertices.begin(), vertices.end()) - vertices.begin();
  const auto e = std::unique(edges.begin(), edges.end()) - edges.begin();
  return v - e + static_cast<std::ptrdiff_t>(faces.size());
}

/// Whether the overlay `faces` cover the group's region like `old_faces` do, topologically: no
/// directed edge held twice, the edges without their reverse exactly `boundary` (sorted), the
/// same Euler characteristic (a group's region is a disk or, around untouched triangles, has
/// holes). `edges`, `open`: scratch. The overlay's pieces are triangulated on rounded crossing
/// points, and crossings of distinct, nearly parallel edges can round to one double point
/// (crowded patch sides, docs/frame-quality.md): a piece then has no area in floating point and
/// is left out, or its triangles disagree with its neighbours', while the areas still add up.
bool covers_region(std::span<const Face> faces, std::span<const Face> old_faces,
                   const std::vector<std::array<int, 2>>& boundary,
                   std::vector<std::array<int, 2>>& edges, std::vector<std::array<int, 2>>& open) {
  boundary_of(faces, edges, open);  // leaves every directed edge in `edges`, sorted
  if (std::adjacent_find(edges.begin(), edges.end()) != edges.end()) return false;
  if (open != boundary) return false;
  const std::ptrdiff_t overlay = euler_characteristic(faces, edges);
  return overlay == euler_characteristic(old_faces, edges);
}

/// The jump a moving point makes at its glide's stamp without the glide, from its exact terms:
/// just before the stamp a vertex the group removes (`vertex`) has completed its own glide.
double point_jump(MotionAt& motion, int vertex, std::span<const OverlayTerm> old_terms,
                  std::span<const OverlayTerm> new_terms) {
  Vec3 a = Vec3::Zero(), b = Vec3::Zero();
  for (const OverlayTerm& t : old_terms)
    a += t.weight * (t.vertex == vertex ? motion.position_before_removal(t.vertex)
                                        : motion.position(t.vertex));
  for (const OverlayTerm& t : new_terms) b += t.weight * motion.position(t.vertex);
  return (a - b).norm();
}

/// The operations of one group, gathered while the log is replayed.
class GlideBuilder {
 public:
  GlideBuilder(const MorphProblem& problem, const std::vector<Point2>& domain, double window,
               OverlayGlides& out, OverlayGlideStats& stats, const OverlayJumpFilter* filter)
      : domain_(domain), window_(window), out_(out), stats_(stats) {
    if (filter && filter->anchors) {
      least_ = filter->least;
      motion_.emplace(problem, filter->anchors, 0.0);
    }
  }

  /// The group's glide (false: none, the reasons counted in the stats). A step (build_steps)
  /// is built like a group's glide of its swap's two triangles, without the jump filter and
  /// the stats, and shows the region's `untouched` triangles beside its overlay.
  bool build(const EditGroup& g, std::span<const Face> untouched = {}, bool step = false);
  /// After the group's own glide (index `glide`): its swaps as steps, one glide each, or none
  /// if one of them gets no glide.
  void build_steps(const EditGroup& g, std::size_t glide);

 private:
  bool overlay(std::span<const Face> old_faces, std::span<const Face> new_faces,
               Crossings& crossings, std::vector<Face>& faces);
  void find_crossings(std::span<const Face> old_faces, std::span<const Face> new_faces,
                      Crossings& crossings);
  bool jumps_below_floor(const EditGroup& g, const std::vector<int>& old_vertices,
                         const std::vector<int>& new_vertices, Crossings& crossings);
  void add_point(int vertex, std::span<const OverlayTerm> old_terms,
                 std::span<const OverlayTerm> new_terms);
  std::vector<OverlayTerm> barycentric(std::span<const Face> faces, int v) const;
  std::vector<std::array<double, 2>> spread_points(const std::vector<Crossings::Entry>& list,
                                                   const std::vector<Face>& faces,
                                                   std::uint32_t first_point);
  /// The side vertex's point on its side edge (a, b): its projection, exactly on the edge.
  std::vector<OverlayTerm> on_side_edge(const std::array<int, 3>& side) const;
  /// Appends the built overlay (`faces` over the group's region, with `crossings`) to out_ as
  /// one glide over [begin, g.time]: its moving points (vertices the group removes, then those
  /// it inserts, then the crossings), faces, and bookkeeping.
  void append_glide(const EditGroup& g, double begin, const std::vector<int>& old_vertices,
                    const std::vector<int>& new_vertices, const std::array<int, 3>& side,
                    const Crossings& crossings, const std::vector<Face>& faces,
                    std::span<const Face> untouched, bool step);

  const std::vector<Point2>& domain_;
  double window_;
  OverlayGlides& out_;
  OverlayGlideStats& stats_;
  std::optional<MotionAt> motion_;  ///< with a filter: the anchors' motion
  double least_ = 0.0;
  // Scratch reused from group to group.
  std::vector<Box> new_boxes_;
  std::vector<std::array<int, 2>> edges_, old_boundary_, new_boundary_, overlay_open_;
  struct FaceEdge {
    int a, b;     ///< a < b
    int face, i;  ///< the first face holding it, edge (face[i], face[i + 1])
  };
  std::vector<FaceEdge> old_edges_, new_edges_, old_only_, new_only_;
};

/// Every proper crossing of an old and a new edge, in the order overlay() meets them (so the
/// crossings' numbering is the same whether or not this ran first). An edge of both
/// triangulations crosses none of either, so only old-only edges meet new-only ones; overlay()
/// meets a crossing first at the first old face holding its old edge, then the first new face
/// holding its new edge (their boxes overlap: both hold the crossing), edge positions i, j.
void GlideBuilder::find_crossings(std::span<const Face> old_faces, std::span<const Face> new_faces,
                                  Crossings& crossings) {
  auto edges_of = [](std::span<const Face> faces, std::vector<FaceEdge>& out) {
    out.clear();
    for (int f = 0; f < static_cast<int>(faces.size()); ++f)
      for (int i = 0; i < 3; ++i) {
        const int a = faces[f][i], b = faces[f][(i + 1) % 3];
        out.push_back({std::min(a, b), std::max(a, b), f, i});
      }
    // One entry per edge, its first face (and position) kept.
    std::sort(out.begin(), out.end(), [](const FaceEdge& x, const FaceEdge& y) {
      return std::tie(x.a, x.b, x.face, x.i) < std::tie(y.a, y.b, y.face, y.i);
    });
    out.erase(
        std::unique(out.begin(), out.end(),
                    [](const FaceEdge& x, const FaceEdge& y) { return x.a == y.a && x.b == y.b; }),
        out.end());
  };
  edges_of(old_faces, old_edges_);
  edges_of(new_faces, new_edges_);
  auto by_ends = [](const FaceEdge& x, const FaceEdge& y) {
    return std::tie(x.a, x.b) < std::tie(y.a, y.b);
  };
  struct Found {
    int old_face, new_face, i, j, a, b, c, d;
  };
  // The edges of only one of the two (both lists sorted, so a merge finds the common ones).
  old_only_.clear();
  new_only_.clear();
  std::set_difference(old_edges_.begin(), old_edges_.end(), new_edges_.begin(), new_edges_.end(),
                      std::back_inserter(old_only_), by_ends);
  std::set_difference(new_edges_.begin(), new_edges_.end(), old_edges_.begin(), old_edges_.end(),
                      std::back_inserter(new_only_), by_ends);
  std::vector<Found> found;
  for (const FaceEdge& o : old_only_)
    for (const FaceEdge& n : new_only_) {
      if (share_endpoint(o.a, o.b, n.a, n.b)) continue;
      if (segments_cross_properly(domain_[o.a], domain_[o.b], domain_[n.a], domain_[n.b]))
        found.push_back({o.face, n.face, o.i, n.i, o.a, o.b, n.a, n.b});
    }
  std::sort(found.begin(), found.end(), [](const Found& x, const Found& y) {
    return std::tie(x.old_face, x.new_face, x.i, x.j) < std::tie(y.old_face, y.new_face, y.i, y.j);
  });
  for (const Found& f : found) crossings.get(f.a, f.b, f.c, f.d);
}

/// Whether the group's glide would remove a jump below the filter's floor: its points' exact
/// terms, queried in the order measure_overlay_jumps queries them (the same values).
bool GlideBuilder::jumps_below_floor(const EditGroup& g, const std::vector<int>& old_vertices,
                                     const std::vector<int>& new_vertices, Crossings& crossings) {
  MotionAt& motion = *motion_;
  motion.reset(g.time);
  double jump = 0.0;
  for (int v : old_vertices)
    if (!std::binary_search(new_vertices.begin(), new_vertices.end(), v)) {
      const OverlayTerm self{v, 1.0};
      jump = std::max(jump, point_jump(motion, v, {&self, 1}, barycentric(g.new_faces, v)));
    }
  for (int v : new_vertices)
    if (!std::binary_search(old_vertices.begin(), old_vertices.end(), v)) {
      const OverlayTerm self{v, 1.0};
      jump = std::max(jump, point_jump(motion, v, barycentric(g.old_faces, v), {&self, 1}));
    }
  find_crossings(g.old_faces, g.new_faces, crossings);
  for (const Crossings::Entry& c : crossings.list()) {
    const OverlayTerm old_terms[2] = {{c.edges[0], 1.0 - c.u}, {c.edges[1], c.u}};
    const OverlayTerm new_terms[2] = {{c.edges[2], 1.0 - c.w}, {c.edges[3], c.w}};
    jump = std::max(jump, point_jump(motion, -1, old_terms, new_terms));
  }
  return !(jump >= least_);  // as limit_overlay_glides keeps them
}

std::vector<OverlayTerm> GlideBuilder::barycentric(std::span<const Face> faces, int v) const {
  std::vector<OverlayTerm> terms;
  if (const auto f = face_holding(domain_, faces, domain_[v])) {
    const auto w =
        barycentric_weights(domain_[(*f)[0]], domain_[(*f)[1]], domain_[(*f)[2]], domain_[v]);
    for (int k = 0; k < 3; ++k)
      if (w[k] != 0.0) terms.push_back({(*f)[k], w[k]});
  }
  return terms;
}

void GlideBuilder::add_point(int vertex, std::span<const OverlayTerm> old_terms,
                             std::span<const OverlayTerm> new_terms) {
  out_.points.push_back({vertex, static_cast<std::uint32_t>(out_.terms.size()),
                         static_cast<std::uint32_t>(old_terms.size()),
                         static_cast<std::uint32_t>(new_terms.size())});
  out_.terms.insert(out_.terms.end(), old_terms.begin(), old_terms.end());
  out_.terms.insert(out_.terms.end(), new_terms.begin(), new_terms.end());
  out_.exact_terms.insert(out_.exact_terms.end(), old_terms.begin(), old_terms.end());
  out_.exact_terms.insert(out_.exact_terms.end(), new_terms.begin(), new_terms.end());
}

bool GlideBuilder::overlay(std::span<const Face> old_faces, std::span<const Face> new_faces,
                           Crossings& crossings, std::vector<Face>& faces) {
  std::vector<Labelled> poly;
  double old_area = 0.0, overlay_area = 0.0;
  for (const Face& o : old_faces)
    old_area += signed_area(domain_[o[0]], domain_[o[1]], domain_[o[2]]);
  boxes_of(domain_, new_faces, new_boxes_);
  for (const Face& o : old_faces) {
    const Box old_box = box_of(domain_, o);
    for (std::size_t ni = 0; ni < new_faces.size(); ++ni) {
      const Face& n = new_faces[ni];
      if (!boxes_overlap(old_box, new_boxes_[ni])) continue;
      poly.clear();
      auto add = [&](const Labelled& l) {
        for (const Labelled& p : poly)
          if (p.label == l.label) return;
        poly.push_back(l);
      };
      auto inside = [&](const Face& f, int v) {
        return in_closed_triangle(domain_[f[0]], domain_[f[1]], domain_[f[2]], domain_[v]);
      };
      for (int v : o)
        if (inside(n, v)) add({v, domain_[v]});
      for (int v : n)
        if (inside(o, v)) add({v, domain_[v]});
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
          const int a = o[i], b = o[(i + 1) % 3], c = n[j], d = n[(j + 1) % 3];
          if (!share_endpoint(a, b, c, d) &&
              segments_cross_properly(domain_[a], domain_[b], domain_[c], domain_[d]))
            add(crossings.get(a, b, c, d));
        }
      const std::size_t before = faces.size();
      if (!triangulate_convex(poly, faces)) continue;
      for (std::size_t k = before; k < faces.size(); ++k) {
        auto at = [&](int label) {
          return label >= 0 ? domain_[label] : crossings.list()[~label].at;
        };
        overlay_area += signed_area(at(faces[k][0]), at(faces[k][1]), at(faces[k][2]));
      }
    }
  }
  // Every overlay face lies in one old triangle: their areas add up to the region's.
  return std::abs(overlay_area - old_area) <= 1e-9 * std::abs(old_area);
}

/// Where the glide's moving points lie at its two ends, away from the edges where it can: the
/// crossings on one edge spread towards even spacing, in their order (a crossing close to an
/// edge's end makes narrow overlay triangles; the overlay's 3D points need not be the domain
/// crossing, only on its two edges, in order), and a vertex the group inserts or removes, where
/// its barycentric point is strictly inside a triangle, pulled halfway towards that triangle's
/// centroid (it still lies in that triangle, so the overlay at that end is still the surface).
/// Kept only when every face keeps a positive area at both ends (in the domain); else the
/// crossings alone spread; else the exact domain points. Returns each crossing's parameters
/// along its old and its new edge; pulled weights are written into out_.terms.
std::vector<std::array<double, 2>> GlideBuilder::spread_points(
    const std::vector<Crossings::Entry>& list, const std::vector<Face>& faces,
    std::uint32_t first_point) {
  std::vector<std::array<double, 2>> exact(list.size()), spread(list.size());
  for (std::size_t k = 0; k < list.size(); ++k) exact[k] = spread[k] = {list[k].u, list[k].w};
  for (int side = 0; side < 2; ++side) {
    std::map<std::array<int, 2>, std::vector<int>> on_edge;
    for (std::size_t k = 0; k < list.size(); ++k)
      on_edge[{list[k].edges[2 * side], list[k].edges[2 * side + 1]}].push_back(
          static_cast<int>(k));
    for (auto& [edge, ks] : on_edge) {
      std::sort(ks.begin(), ks.end(),
                [&](int a, int b) { return exact[a][side] < exact[b][side]; });
      for (std::size_t r = 0; r < ks.size(); ++r) {
        const double even = static_cast<double>(r + 1) / static_cast<double>(ks.size() + 1);
        spread[ks[r]][side] = (1.0 - kCrossingSpread) * exact[ks[r]][side] + kCrossingSpread * even;
      }
    }
  }
  const std::uint32_t first_term = first_point < out_.points.size()
                                       ? out_.points[first_point].first_term
                                       : static_cast<std::uint32_t>(out_.terms.size());
  const std::vector<OverlayTerm> original(out_.terms.begin() + first_term, out_.terms.end());
  std::vector<OverlayTerm> pulled = original;
  for (std::uint32_t i = first_point; i < out_.points.size(); ++i) {
    const OverlayPoint& p = out_.points[i];
    for (const auto [first, count] : {std::array<std::uint32_t, 2>{p.first_term, p.old_terms},
                                      {p.first_term + p.old_terms, p.new_terms}})
      if (count == 3)
        for (std::uint32_t j = first; j < first + 3; ++j) {
          OverlayTerm& t = pulled[j - first_term];
          t.weight = (1.0 - kVertexPull) * t.weight + kVertexPull / 3.0;
        }
  }
  auto valid = [&](const std::vector<OverlayTerm>& terms,
                   const std::vector<std::array<double, 2>>& params) {
    auto point = [&](int label, int side) -> Point2 {
      if (label >= 0) {
        // A morph vertex: itself, or the barycentric point the glide gives it at that end.
        for (std::uint32_t i = first_point; i < out_.points.size(); ++i) {
          const OverlayPoint& p = out_.points[i];
          if (p.vertex != label) continue;
          Point2 at{0.0, 0.0};
          const std::uint32_t first = p.first_term + (side == 0 ? 0 : p.old_terms) - first_term;
          for (std::uint32_t j = 0; j < (side == 0 ? p.old_terms : p.new_terms); ++j) {
            const OverlayTerm& t = terms[first + j];
            at.x += t.weight * domain_[t.vertex].x;
            at.y += t.weight * domain_[t.vertex].y;
          }
          return at;
        }
        return domain_[label];
      }
      const Crossings::Entry& c = list[~label];
      const Point2& a = domain_[c.edges[2 * side]];
      const Point2& b = domain_[c.edges[2 * side + 1]];
      const double u = params[~label][side];
      return {a.x + u * (b.x - a.x), a.y + u * (b.y - a.y)};
    };
    for (const Face& f : faces)
      for (int side = 0; side < 2; ++side)
        if (!(signed_area(point(f[0], side), point(f[1], side), point(f[2], side)) > 0.0))
          return false;
    return true;
  };
  if (valid(pulled, spread)) {
    std::copy(pulled.begin(), pulled.end(), out_.terms.begin() + first_term);
    return spread;
  }
  return valid(original, spread) ? spread : exact;
}

/// A group that changes a patch side splits one side edge (a, b) at the vertex v it inserts, or
/// joins (a, v) and (v, b) at the vertex v it removes: {v, a, b}; else {-1, -1, -1} (the
/// boundaries differ otherwise, or v is not on the side in the domain).
std::array<int, 3> side_split(const std::vector<std::array<int, 2>>& old_boundary,
                              const std::vector<std::array<int, 2>>& new_boundary,
                              const std::vector<Point2>& domain) {
  std::vector<std::array<int, 2>> old_only, new_only;
  std::set_difference(old_boundary.begin(), old_boundary.end(), new_boundary.begin(),
                      new_boundary.end(), std::back_inserter(old_only));
  std::set_difference(new_boundary.begin(), new_boundary.end(), old_boundary.begin(),
                      old_boundary.end(), std::back_inserter(new_only));
  const bool inserts = old_only.size() == 1 && new_only.size() == 2;
  const bool removes = old_only.size() == 2 && new_only.size() == 1;
  if (!inserts && !removes) return {-1, -1, -1};
  const auto& whole = inserts ? old_only.front() : new_only.front();
  const auto& halves = inserts ? new_only : old_only;
  const auto& first = halves[0][0] == whole[0] ? halves[0] : halves[1];
  const auto& second = halves[0][0] == whole[0] ? halves[1] : halves[0];
  const int v = first[1];
  if (first[0] != whole[0] || second[0] != v || second[1] != whole[1]) return {-1, -1, -1};
  // On the side: the domain point between a and b (a side is straight in its patch's domain).
  const Point2 &a = domain[whole[0]], &b = domain[whole[1]], &p = domain[v];
  const double along = (p.x - a.x) * (b.x - a.x) + (p.y - a.y) * (b.y - a.y);
  const double length2 = (b.x - a.x) * (b.x - a.x) + (b.y - a.y) * (b.y - a.y);
  if (!(along > 0.0 && along < length2)) return {-1, -1, -1};
  return {v, whole[0], whole[1]};
}

bool GlideBuilder::build(const EditGroup& g, std::span<const Face> untouched, bool step) {
  if (!step) ++stats_.groups;
  const std::vector<Face>& new_faces = g.new_faces;
  boundary_of(g.old_faces, edges_, old_boundary_);
  boundary_of(new_faces, edges_, new_boundary_);
  const std::vector<std::array<int, 2>>& old_boundary = old_boundary_;
  const std::vector<std::array<int, 2>>& new_boundary = new_boundary_;
  std::array<int, 3> side{-1, -1, -1};
  if (old_boundary != new_boundary) {
    side = side_split(old_boundary, new_boundary, domain_);
    if (side[0] < 0) {
      if (!step) ++stats_.side_groups;
      return false;
    }
  }
  const double begin = std::max({0.0, g.time - window_, g.created});
  if (!(begin < g.time)) {
    if (!step) ++stats_.empty_window;
    return false;
  }
  std::vector<int> old_vertices, new_vertices;
  for (const Face& f : g.old_faces) old_vertices.insert(old_vertices.end(), f.begin(), f.end());
  for (const Face& f : new_faces) new_vertices.insert(new_vertices.end(), f.begin(), f.end());
  for (auto* list : {&old_vertices, &new_vertices}) {
    std::sort(list->begin(), list->end());
    list->erase(std::unique(list->begin(), list->end()), list->end());
  }
  Crossings crossings(domain_);
  // (A side glide takes its twin's jump, limit_overlay_glides: it is always built.)
  if (motion_ && side[0] < 0 && !step &&
      jumps_below_floor(g, old_vertices, new_vertices, crossings))
    return false;
  std::vector<Face> faces;
  // The overlay's boundary: the region's, with a side vertex the group inserts or removes.
  const auto& region = new_boundary.size() > old_boundary.size() ? new_boundary : old_boundary;
  if (!overlay(g.old_faces, new_faces, crossings, faces) ||
      !covers_region(faces, g.old_faces, region, edges_, overlay_open_)) {
    if (!step) ++stats_.failed;
    return false;
  }
  append_glide(g, begin, old_vertices, new_vertices, side, crossings, faces, untouched, step);
  if (!step) ++stats_.glides;
  return true;
}

std::vector<OverlayTerm> GlideBuilder::on_side_edge(const std::array<int, 3>& side) const {
  if (side[0] < 0) return {};
  const Point2 &a = domain_[side[1]], &b = domain_[side[2]], &p = domain_[side[0]];
  const double s = ((p.x - a.x) * (b.x - a.x) + (p.y - a.y) * (b.y - a.y)) /
                   ((b.x - a.x) * (b.x - a.x) + (b.y - a.y) * (b.y - a.y));
  return {{side[1], 1.0 - s}, {side[2], s}};
}

void GlideBuilder::append_glide(const EditGroup& g, double begin,
                                const std::vector<int>& old_vertices,
                                const std::vector<int>& new_vertices,
                                const std::array<int, 3>& side, const Crossings& crossings,
                                const std::vector<Face>& faces, std::span<const Face> untouched,
                                bool step) {
  const std::vector<Face>& new_faces = g.new_faces;
  const std::vector<OverlayTerm> on_side = on_side_edge(side);
  OverlayGlide glide;
  glide.begin = begin;
  glide.end = g.time;
  glide.first_old = static_cast<std::uint32_t>(out_.old_triangles.size());
  glide.old_count = static_cast<std::uint32_t>(g.old_ids.size());
  out_.old_triangles.insert(out_.old_triangles.end(), g.old_ids.begin(), g.old_ids.end());
  glide.first_point = static_cast<std::uint32_t>(out_.points.size());
  int extra = 0;
  for (int v : old_vertices)
    if (!std::binary_search(new_vertices.begin(), new_vertices.end(), v)) {
      const OverlayTerm self{v, 1.0};
      add_point(v, {&self, 1}, v == side[0] ? on_side : barycentric(new_faces, v));
    }
  for (int v : new_vertices)
    if (!std::binary_search(old_vertices.begin(), old_vertices.end(), v)) {
      const OverlayTerm self{v, 1.0};
      add_point(v, v == side[0] ? on_side : barycentric(g.old_faces, v), {&self, 1});
      ++extra;
    }
  // Crossings after the vertices: crossing k is point (vertex points + k) of the glide.
  const auto vertex_points = static_cast<std::uint32_t>(out_.points.size()) - glide.first_point;
  const std::vector<std::array<double, 2>> params =
      spread_points(crossings.list(), faces, glide.first_point);
  for (std::size_t k = 0; k < params.size(); ++k) {
    const Crossings::Entry& c = crossings.list()[k];
    const auto [u, w] = params[k];
    const OverlayTerm old_terms[2] = {{c.edges[0], 1.0 - u}, {c.edges[1], u}};
    const OverlayTerm new_terms[2] = {{c.edges[2], 1.0 - w}, {c.edges[3], w}};
    add_point(-1, old_terms, new_terms);
    // The surface jumps at the stamp where the two edges cross in the domain.
    const std::size_t at = out_.exact_terms.size() - 4;
    out_.exact_terms[at].weight = 1.0 - c.u, out_.exact_terms[at + 1].weight = c.u;
    out_.exact_terms[at + 2].weight = 1.0 - c.w, out_.exact_terms[at + 3].weight = c.w;
    ++extra;
  }
  glide.point_count = static_cast<std::uint32_t>(out_.points.size()) - glide.first_point;
  glide.first_face = static_cast<std::uint32_t>(out_.faces.size());
  for (Face f : faces) {
    for (int& label : f)
      if (label < 0) label = ~static_cast<int>(vertex_points + static_cast<std::uint32_t>(~label));
    out_.faces.push_back(f);
  }
  out_.faces.insert(out_.faces.end(), untouched.begin(), untouched.end());
  glide.face_count = static_cast<std::uint32_t>(faces.size() + untouched.size());
  out_.glides.push_back(glide);
  out_.jumps.push_back(0.0);
  out_.extra_vertices.push_back(extra);
  out_.side_vertex.push_back(side[0]);
  out_.steps.push_back(step ? -1 : 0);
}

void GlideBuilder::build_steps(const EditGroup& g, std::size_t glide) {
  if (g.swaps.size() < 2) return;
  const std::array<std::size_t, 7> sizes{
      out_.glides.size(),      out_.old_triangles.size(), out_.points.size(), out_.terms.size(),
      out_.exact_terms.size(), out_.faces.size(),         out_.steps.size()};
  // The region's triangles between two swaps: the log's own intermediate triangulations.
  std::vector<Face> current = g.old_faces, untouched;
  auto same = [](const Face& a, const Face& b) {
    return std::is_permutation(a.begin(), a.end(), b.begin());
  };
  EditGroup step;
  step.time = g.time;
  step.old_ids = g.old_ids;  // a step, too, replaces the replay's triangles before the stamp
  step.created = g.created;
  for (const auto& [removed, added] : g.swaps) {
    untouched.clear();
    for (const Face& f : current)
      if (std::none_of(removed.begin(), removed.end(), [&](const Face& r) { return same(f, r); }))
        untouched.push_back(f);
    step.old_faces = removed;
    step.new_faces = added;
    if (untouched.size() + removed.size() != current.size() || !build(step, untouched, true)) {
      out_.glides.resize(sizes[0]), out_.old_triangles.resize(sizes[1]);
      out_.points.resize(sizes[2]), out_.terms.resize(sizes[3]);
      out_.exact_terms.resize(sizes[4]), out_.faces.resize(sizes[5]);
      out_.steps.resize(sizes[6]), out_.jumps.resize(sizes[0]);
      out_.extra_vertices.resize(sizes[0]), out_.side_vertex.resize(sizes[0]);
      return;
    }
    current = untouched;
    current.insert(current.end(), added.begin(), added.end());
  }
  out_.steps[glide] = static_cast<int>(g.swaps.size());
}

}  // namespace

void measure_overlay_jumps(const MorphProblem& problem, const Geomorph& anchors,
                           OverlayGlides& glides) {
  MotionAt motion(problem, &anchors, 0.0);
  glides.jumps.assign(glides.glides.size(), 0.0);
  for (std::size_t i = 0; i < glides.glides.size(); ++i) {
    const OverlayGlide& g = glides.glides[i];
    motion.reset(g.end);
    double jump = 0.0;
    for (const OverlayPoint& p : glides.points_of(g)) {
      const bool have_exact = glides.exact_terms.size() == glides.terms.size();
      const OverlayTerm* exact =
          (have_exact ? glides.exact_terms : glides.terms).data() + p.first_term;
      jump = std::max(jump, point_jump(motion, p.vertex, {exact, p.old_terms},
                                       {exact + p.old_terms, p.new_terms}));
    }
    glides.jumps[i] = jump;
  }
}

double overlay_weight(const OverlayGlide& glide, double t) {
  double x = (t - glide.begin) / (glide.end - glide.begin);
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

OverlayGlides compute_overlay_glides(const MorphProblem& problem, const OperationLog& log,
                                     double window, OverlayGlideStats* stats_out,
                                     const OverlayJumpFilter* filter) {
  OverlayGlides out;
  OverlayGlideStats stats;
  std::vector<Point2> domain;
  domain.reserve(problem.vertices.size());
  for (const MorphVertex& v : problem.vertices) domain.push_back(v.domain);
  GlideBuilder builder(problem, domain, std::max(0.0, window), out, stats, filter);
  EditGrouper grouper(problem, domain);
  auto glide_stamp = [&] {
    for (const EditGroup& g : grouper.close())
      if (builder.build(g)) builder.build_steps(g, out.glides.size() - 1);
  };
  for (std::size_t i = 0, block = 0; i < log.size(); ++i) {
    if (i > block && log.entry(i).time != log.entry(block).time) {
      glide_stamp();
      block = i;
    }
    grouper.add(log, i);
  }
  glide_stamp();  // the last stamp (nothing when the log is empty)
  if (stats_out) *stats_out = stats;
  return out;
}

void OverlayGlides::retain(const std::vector<char>& keep) {
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < glides.size(); ++i)
    if (keep[i]) order.push_back(i);
  reorder(order);
}

void OverlayGlides::reorder(const std::vector<std::size_t>& order) {
  OverlayGlides out;
  for (const std::size_t i : order) {
    OverlayGlide g = glides[i];
    const std::span<const int> old = old_of(g);
    const std::span<const OverlayPoint> pts = points_of(g);
    const std::span<const Face> fs = faces_of(g);
    g.first_old = static_cast<std::uint32_t>(out.old_triangles.size());
    out.old_triangles.insert(out.old_triangles.end(), old.begin(), old.end());
    g.first_point = static_cast<std::uint32_t>(out.points.size());
    for (const OverlayPoint& p : pts) {
      OverlayPoint q = p;
      q.first_term = static_cast<std::uint32_t>(out.terms.size());
      const auto a = old_terms(p), b = new_terms(p);
      out.terms.insert(out.terms.end(), a.begin(), a.end());
      out.terms.insert(out.terms.end(), b.begin(), b.end());
      out.points.push_back(q);
    }
    g.first_face = static_cast<std::uint32_t>(out.faces.size());
    out.faces.insert(out.faces.end(), fs.begin(), fs.end());
    out.glides.push_back(g);
    if (i < jumps.size()) out.jumps.push_back(jumps[i]);
    if (i < extra_vertices.size()) out.extra_vertices.push_back(extra_vertices[i]);
    if (i < side_vertex.size()) out.side_vertex.push_back(side_vertex[i]);
    if (i < steps.size()) out.steps.push_back(steps[i]);
  }
  *this = std::move(out);
}

std::array<double, 2> step_window(double begin, double end, int k, int count) {
  auto at = [&](int j) {
    return j == count ? end : begin + (end - begin) * static_cast<double>(j) / count;
  };
  const double b = k == 0 ? begin : std::nextafter(at(k), -1.0);
  return {b, at(k + 1)};
}

}  // namespace metamorph
