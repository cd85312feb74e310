#include "overlay/embedding_overlay.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "core/errors.h"
#include "core/parallel.h"
#include "frames/geomorph.h"
#include "transform/triangulation.h"

namespace metamorph {
namespace {

/// A crossing of source edge (a, b) with target edge (c, d), a < b and c < d (local ids), at
/// u along a -> b and w along c -> d.
struct Crossing {
  int a, b, c, d;
  double u, w;
  Point2 point;
};

struct EdgePairHash {
  std::size_t operator()(const std::pair<std::uint64_t, std::uint64_t>& k) const {
    return std::hash<std::uint64_t>()(k.first * 0x9E3779B97F4A7C15ull ^ k.second);
  }
};

/// A corner of an arrangement face: a morph vertex (id >= 0) or crossing -1 - id.
struct OverlayCorner {
  int id;
  Point2 p;
};

struct PatchOverlay {
  std::vector<Crossing> crossings;
  std::vector<Face> faces;  ///< morph-local ids, or local count + crossing index
};

class PatchOverlayBuilder {
 public:
  explicit PatchOverlayBuilder(const MorphProblem& problem) : problem_(problem) {
    domain_.reserve(problem.vertices.size());
    for (const MorphVertex& v : problem.vertices) domain_.push_back(v.domain);
    source_ = Triangulation(domain_, problem.source_faces);
  }

  PatchOverlay build() {
    std::vector<int> visited(source_.triangle_capacity(), -1);
    int hint = -1;
    for (int v = 0; v < source_.vertex_capacity() && hint < 0; ++v)
      if (source_.has_vertex(v)) hint = v;
    std::vector<int> stack;
    for (std::size_t ti = 0; ti < problem_.target_faces.size(); ++ti) {
      const Face& target = problem_.target_faces[ti];
      const Point2 &p0 = domain_[target[0]], &p1 = domain_[target[1]], &p2 = domain_[target[2]];
      const Point2 centroid{(p0.x + p1.x + p2.x) / 3.0, (p0.y + p1.y + p2.y) / 3.0};
      const Triangulation::Location at = source_.locate(centroid, hint);
      int seed = at.kind == Triangulation::Location::Kind::on_vertex
                     ? source_.vertex_triangle(at.vertex)
                     : at.tri;
      hint = source_.triangle(seed).v[0];
      stack.assign(1, seed);
      visited[seed] = static_cast<int>(ti);
      int overlapping = 0;
      while (!stack.empty()) {
        const int tri = stack.back();
        stack.pop_back();
        if (!add_intersection(source_.triangle(tri).v, target)) continue;
        ++overlapping;
        for (int n : source_.triangle(tri).n)
          if (n >= 0 && visited[n] != static_cast<int>(ti)) {
            visited[n] = static_cast<int>(ti);
            stack.push_back(n);
          }
      }
      if (overlapping == 0)
        throw InternalError("embedding overlay: a target triangle overlaps no source triangle");
    }
    return std::move(out_);
  }

 private:
  int crossing_id(int a, int b, int c, int d) {
    if (a > b) std::swap(a, b);
    if (c > d) std::swap(c, d);
    const auto key = std::make_pair(undirected_edge_key(a, b), undirected_edge_key(c, d));
    const auto [it, inserted] =
        crossing_index_.try_emplace(key, static_cast<int>(out_.crossings.size()));
    if (inserted) {
      const auto [u, w] = segment_crossing(domain_[a], domain_[b], domain_[c], domain_[d]);
      const Point2 p{domain_[a].x + u * (domain_[b].x - domain_[a].x),
                     domain_[a].y + u * (domain_[b].y - domain_[a].y)};
      out_.crossings.push_back({a, b, c, d, u, w, p});
    }
    return it->second;
  }

  /// Appends the triangulated intersection of a source and a target triangle; false when they
  /// do not overlap with positive area.
  bool add_intersection(const Face& source, const Face& target) {
    corners_.clear();
    auto add = [&](int id, const Point2& p) {
      for (const OverlayCorner& c : corners_)
        if (c.id == id) return;
      corners_.push_back({id, p});
    };
    const Point2 s[3] = {domain_[source[0]], domain_[source[1]], domain_[source[2]]};
    const Point2 t[3] = {domain_[target[0]], domain_[target[1]], domain_[target[2]]};
    for (int k = 0; k < 3; ++k)
      if (in_closed_triangle(t[0], t[1], t[2], s[k])) add(source[k], s[k]);
    for (int k = 0; k < 3; ++k)
      if (in_closed_triangle(s[0], s[1], s[2], t[k])) add(target[k], t[k]);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        const int a = source[(i + 1) % 3], b = source[(i + 2) % 3];
        const int c = target[(j + 1) % 3], d = target[(j + 2) % 3];
        if (!segments_cross_properly(domain_[a], domain_[b], domain_[c], domain_[d])) continue;
        const int k = crossing_id(a, b, c, d);
        add(-1 - k, out_.crossings[k].point);
      }
    if (corners_.size() < 3) return false;
    // The intersection of two triangles is convex: its corners in angular order around their
    // mean are its boundary, counter-clockwise.
    Point2 mean{0.0, 0.0};
    for (const OverlayCorner& c : corners_) mean.x += c.p.x, mean.y += c.p.y;
    mean.x /= static_cast<double>(corners_.size());
    mean.y /= static_cast<double>(corners_.size());
    std::sort(corners_.begin(), corners_.end(),
              [&](const OverlayCorner& l, const OverlayCorner& r) {
                return std::atan2(l.p.y - mean.y, l.p.x - mean.x) <
                       std::atan2(r.p.y - mean.y, r.p.x - mean.x);
              });
    if (!has_area(corners_)) return false;  // touching along an edge or at a point
    triangulate_convex(corners_);
    return true;
  }

  static bool has_area(const std::vector<OverlayCorner>& polygon) {
    for (std::size_t i = 1; i + 1 < polygon.size(); ++i)
      if (orient2d(polygon[0].p, polygon[i].p, polygon[i + 1].p) != 0) return true;
    return false;
  }

  int output_id(const OverlayCorner& c) const {
    return c.id >= 0 ? c.id : problem_.morph_vertex_count() + (-1 - c.id);
  }

  /// Ear clipping of a convex polygon that may have collinear corners: an ear must be strictly
  /// counter-clockwise and leave a polygon with area; of those, the one with the largest
  /// smallest angle goes first.
  void triangulate_convex(std::vector<OverlayCorner> polygon) {
    while (polygon.size() > 3) {
      int best = -1;
      double best_angle = -1.0;
      const std::size_t n = polygon.size();
      for (std::size_t i = 0; i < n; ++i) {
        const Point2 &a = polygon[(i + n - 1) % n].p, &b = polygon[i].p,
                     &c = polygon[(i + 1) % n].p;
        if (orient2d(a, b, c) <= 0) continue;
        std::vector<OverlayCorner> rest = polygon;
        rest.erase(rest.begin() + static_cast<std::ptrdiff_t>(i));
        if (!has_area(rest)) continue;
        const double angle = smallest_angle(a, b, c);
        if (angle > best_angle) best_angle = angle, best = static_cast<int>(i);
      }
      if (best < 0) throw InternalError("embedding overlay: an arrangement face has no ear");
      const std::size_t i = static_cast<std::size_t>(best);
      out_.faces.push_back({output_id(polygon[(i + n - 1) % n]), output_id(polygon[i]),
                            output_id(polygon[(i + 1) % n])});
      polygon.erase(polygon.begin() + static_cast<std::ptrdiff_t>(i));
    }
    if (orient2d(polygon[0].p, polygon[1].p, polygon[2].p) <= 0)
      throw InternalError("embedding overlay: a degenerate arrangement triangle");
    out_.faces.push_back({output_id(polygon[0]), output_id(polygon[1]), output_id(polygon[2])});
  }

  static double smallest_angle(const Point2& a, const Point2& b, const Point2& c) {
    auto angle = [](const Point2& p, const Point2& q, const Point2& r) {
      const double ux = q.x - p.x, uy = q.y - p.y, vx = r.x - p.x, vy = r.y - p.y;
      return std::atan2(std::abs(ux * vy - uy * vx), ux * vx + uy * vy);
    };
    return std::min({angle(a, b, c), angle(b, c, a), angle(c, a, b)});
  }

  const MorphProblem& problem_;
  std::vector<Point2> domain_;
  Triangulation source_;
  PatchOverlay out_;
  std::unordered_map<std::pair<std::uint64_t, std::uint64_t>, int, EdgePairHash> crossing_index_;
  std::vector<OverlayCorner> corners_;
};

}  // namespace

TriangleMesh OverlayMorph::mesh_at(double t) const {
  TriangleMesh mesh;
  mesh.positions.reserve(motion.vertices.size());
  const MotionFrame frame = motion.motion_frame(t);
  for (int v = 0; v < vertex_count(); ++v) mesh.positions.push_back(motion.position_at(v, frame));
  mesh.faces = faces;
  return mesh;
}

OverlayMorph build_embedding_overlay(const SurfaceMorph& morph, int threads) {
  std::vector<PatchOverlay> patches(morph.patches.size());
  parallel_for_largest_first(patch_sizes(morph), threads, [&](std::size_t i) {
    patches[i] = PatchOverlayBuilder(morph.patches[i].problem).build();
  });

  OverlayMorph out;
  std::vector<MorphVertex>& vertices = out.motion.vertices;
  vertices = morph.vertices;
  for (std::size_t i = 0; i < patches.size(); ++i) {
    const PatchMorph& patch = morph.patches[i];
    const MorphProblem& problem = patch.problem;
    const int local_count = problem.morph_vertex_count();
    const int first_crossing = static_cast<int>(vertices.size());
    for (const Crossing& c : patches[i].crossings) {
      MorphVertex v;
      v.domain = c.point;  // (meaningful in this patch only)
      v.source = (1.0 - c.u) * problem.vertices[c.a].source + c.u * problem.vertices[c.b].source;
      v.target = (1.0 - c.w) * problem.vertices[c.c].target + c.w * problem.vertices[c.d].target;
      vertices.push_back(v);
    }
    out.crossings += static_cast<int>(patches[i].crossings.size());
    for (const Face& f : patches[i].faces) {
      Face g;
      for (int k = 0; k < 3; ++k)
        g[k] = f[k] < local_count ? patch.global_ids[f[k]] : first_crossing + (f[k] - local_count);
      out.faces.push_back(g);
    }
  }
  out.motion.motion = morph.motion;
  return out;
}

}  // namespace metamorph
