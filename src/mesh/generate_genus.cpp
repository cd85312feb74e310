#include "mesh/generate_genus.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <unordered_map>

namespace metamorph {
namespace {

using GenusKernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, GenusKernel>;
using Fb = CGAL::Constrained_triangulation_face_base_2<GenusKernel>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Cdt =
    CGAL::Constrained_Delaunay_triangulation_2<GenusKernel, Tds, CGAL::Exact_predicates_tag>;
using Point = Eigen::Vector2d;
using Loop = std::vector<Point>;

/// The domain's boundary loops: the outer one counter-clockwise, then the holes clockwise.
std::vector<Loop> domain_loops(int genus, double spacing_ratio, std::mt19937_64& rng,
                               double h_guess) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto circle = [&](Point c, double rx, double ry, double exponent, bool ccw) {
    const double perimeter = 2.0 * std::numbers::pi * std::max(rx, ry) * 1.1;
    const int n = std::max(10, static_cast<int>(perimeter / h_guess));
    Loop loop;
    for (int i = 0; i < n; ++i) {
      const double a = 2.0 * std::numbers::pi * (ccw ? i : n - i) / n;
      const double c0 = std::cos(a), s0 = std::sin(a);
      // Superellipse |x|^e + |y|^e = 1 (e = 2: an ellipse).
      const double x = std::copysign(std::pow(std::abs(c0), 2.0 / exponent), c0);
      const double y = std::copysign(std::pow(std::abs(s0), 2.0 / exponent), s0);
      loop.push_back(c + Point(rx * x, ry * y));
    }
    return loop;
  };
  std::vector<Loop> loops;
  if (genus == 1) {
    const double rh = 0.35 + 0.15 * unit(rng);
    const double ex = 1.0 + 0.15 * unit(rng), ey = 1.0 - 0.1 * unit(rng);
    loops.push_back(circle(Point(0, 0), ex, ey, 2.0, true));
    loops.push_back(
        circle(Point(0.05 * (unit(rng) - 0.5), 0.05 * (unit(rng) - 0.5)), rh, rh, 2.0, false));
    return loops;
  }
  const double r = 0.3;
  const double spacing = r * (spacing_ratio > 0 ? spacing_ratio : 3.0 + 1.0 * unit(rng));
  const double margin = 0.4 + 0.15 * unit(rng);
  const double half = 0.5 * (genus - 1) * spacing;
  loops.push_back(circle(Point(0, 0), half + r + margin, r + margin + 0.1 * unit(rng), 4.0, true));
  for (int i = 0; i < genus; ++i) {
    const double x = -half + i * spacing + 0.08 * spacing * (unit(rng) - 0.5);
    const double y = 0.16 * (unit(rng) - 0.5);
    const double ri = r * (0.9 + 0.2 * unit(rng));
    loops.push_back(circle(Point(x, y), ri, ri, 2.0, false));
  }
  return loops;
}

double loop_area(const Loop& l) {
  double a = 0.0;
  for (std::size_t i = 0; i < l.size(); ++i) {
    const Point& p = l[i];
    const Point& q = l[(i + 1) % l.size()];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return 0.5 * a;
}

/// Even-odd rule over all loops: inside the outer loop and outside every hole.
bool inside(const std::vector<Loop>& loops, const Point& p) {
  bool in = false;
  for (const Loop& l : loops)
    for (std::size_t i = 0, j = l.size() - 1; i < l.size(); j = i++)
      if ((l[i].y() > p.y()) != (l[j].y() > p.y()) &&
          p.x() < (l[j].x() - l[i].x()) * (p.y() - l[i].y()) / (l[j].y() - l[i].y()) + l[i].x())
        in = !in;
  return in;
}

double boundary_distance(const std::vector<Loop>& loops, const Point& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Loop& l : loops)
    for (std::size_t i = 0; i < l.size(); ++i) {
      const Point a = l[i], b = l[(i + 1) % l.size()];
      const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
      best = std::min(best, (a + t * (b - a) - p).norm());
    }
  return best;
}

/// Interior points by dart throwing: at least `spacing` apart and from the boundary samples.
std::vector<Point> interior_points(const std::vector<Loop>& loops, int count, double spacing,
                                   std::mt19937_64& rng) {
  Eigen::AlignedBox2d box;
  for (const Point& p : loops[0]) box.extend(p);
  std::uniform_real_distribution<double> ux(box.min().x(), box.max().x()),
      uy(box.min().y(), box.max().y());
  std::unordered_map<std::int64_t, std::vector<Point>> grid;
  auto key = [&](const Point& p, int dx, int dy) {
    const auto cx = static_cast<std::int64_t>(std::floor(p.x() / spacing)) + dx;
    const auto cy = static_cast<std::int64_t>(std::floor(p.y() / spacing)) + dy;
    return cx * 1000003 + cy;
  };
  auto free = [&](const Point& p, double d) {
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        if (auto it = grid.find(key(p, dx, dy)); it != grid.end())
          for (const Point& q : it->second)
            if ((q - p).squaredNorm() < d * d) return false;
    return true;
  };
  for (const Loop& l : loops)
    for (const Point& p : l) grid[key(p, 0, 0)].push_back(p);
  std::vector<Point> points;
  double d = spacing;
  for (int misses = 0; static_cast<int>(points.size()) < count;) {
    const Point p(ux(rng), uy(rng));
    if (inside(loops, p) && free(p, d)) {
      points.push_back(p);
      grid[key(p, 0, 0)].push_back(p);
      misses = 0;
    } else if (++misses > 2000) {
      d *= 0.9;  // the domain is full at this spacing: pack a little tighter
      misses = 0;
    }
  }
  return points;
}

struct SlabShape {
  double thickness_ratio, bend_x, bend_y, turn;
};

// The domain's constrained Delaunay triangulation: the loops as constraints, random interior
// points, refined until no face or interior edge joins rim vertices only (see below).
struct DomainTriangulation {
  Cdt cdt;
  std::vector<Point> point_of;  // CDT vertex info -> 2D point
  std::vector<char> on_boundary;
};

bool face_in_domain(const DomainTriangulation& dt, const std::vector<Loop>& loops,
                    Cdt::Face_handle f) {
  Point c = Point::Zero();
  for (int i = 0; i < 3; ++i) c += dt.point_of[f->vertex(i)->info()];
  return inside(loops, c / 3.0);
}

DomainTriangulation triangulate_domain(const std::vector<Loop>& loops, int interior_count, double h,
                                       std::mt19937_64& rng) {
  DomainTriangulation dt;
  Cdt& cdt = dt.cdt;
  std::vector<Point>& point_of = dt.point_of;
  std::vector<char>& on_boundary = dt.on_boundary;
  auto insert = [&](const Point& p, bool rim) {
    const Cdt::Vertex_handle v = cdt.insert(GenusKernel::Point_2(p.x(), p.y()));
    v->info() = static_cast<int>(point_of.size());
    point_of.push_back(p);
    on_boundary.push_back(rim);
    return v;
  };
  for (const Loop& l : loops) {
    std::vector<Cdt::Vertex_handle> handles;
    for (const Point& p : l) handles.push_back(insert(p, true));
    for (std::size_t i = 0; i < handles.size(); ++i)
      cdt.insert_constraint(handles[i], handles[(i + 1) % handles.size()]);
  }
  for (const Point& p : interior_points(loops, interior_count, 0.8 * h, rng)) insert(p, false);

  auto in_domain = [&](Cdt::Face_handle f) { return face_in_domain(dt, loops, f); };
  // Doubling needs every rim vertex pair joined by a boundary edge only: a face with three
  // rim vertices, or an interior edge between two rim vertices, would be shared by the top and
  // bottom sheets (a duplicated face or a non-manifold edge). Refine them away.
  for (int round = 0; round < 50; ++round) {
    std::vector<Point> extra;
    for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
      if (!in_domain(f)) continue;
      const int a = f->vertex(0)->info(), b = f->vertex(1)->info(), c = f->vertex(2)->info();
      if (on_boundary[a] && on_boundary[b] && on_boundary[c])
        extra.push_back((point_of[a] + point_of[b] + point_of[c]) / 3.0);
      for (int i = 0; i < 3; ++i) {
        const int p = f->vertex(Cdt::cw(i))->info(), q = f->vertex(Cdt::ccw(i))->info();
        if (on_boundary[p] && on_boundary[q] && !cdt.is_constrained({f, i}) && p < q)
          extra.push_back(0.5 * (point_of[p] + point_of[q]));
      }
    }
    if (extra.empty()) break;
    for (const Point& p : extra) insert(p, false);
  }
  return dt;
}

// The slab: the triangulation lifted to a top and a bottom sheet that meet at the rims, with
// the shape's thickness, bends and turn.
TriangleMesh lift_to_slab(const DomainTriangulation& dt, const std::vector<Loop>& loops,
                          const SlabShape& shape) {
  const std::vector<Point>& point_of = dt.point_of;
  const std::vector<char>& on_boundary = dt.on_boundary;
  // The rim profile: a quarter ellipse from the boundary to half the narrowest band, flat beyond.
  double gap = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < loops.size(); ++i)
    for (std::size_t j = i + 1; j < loops.size(); ++j)
      for (const Point& p : loops[i])
        for (const Point& q : loops[j]) gap = std::min(gap, (p - q).norm());
  const double w = 0.5 * gap;
  const double thickness = w * shape.thickness_ratio;
  auto lift = [&](const Point& p, double sign) {
    const double d = std::min(boundary_distance(loops, p), w) / w;
    const double z = sign * thickness * std::sqrt(std::max(0.0, 1.0 - (1.0 - d) * (1.0 - d)));
    const Point r(std::cos(shape.turn) * p.x() - std::sin(shape.turn) * p.y(),
                  std::sin(shape.turn) * p.x() + std::cos(shape.turn) * p.y());
    return Vec3(r.x(), r.y(), z + shape.bend_x * p.x() * p.x() + shape.bend_y * p.y() * p.y());
  };
  TriangleMesh mesh;
  std::vector<int> top(point_of.size()), bottom(point_of.size());
  for (std::size_t i = 0; i < point_of.size(); ++i) {
    top[i] = mesh.num_vertices();
    mesh.positions.push_back(on_boundary[i] ? lift(point_of[i], 0.0) : lift(point_of[i], 1.0));
  }
  for (std::size_t i = 0; i < point_of.size(); ++i) {
    bottom[i] = on_boundary[i] ? top[i] : mesh.num_vertices();
    if (!on_boundary[i]) mesh.positions.push_back(lift(point_of[i], -1.0));
  }
  for (auto f = dt.cdt.finite_faces_begin(); f != dt.cdt.finite_faces_end(); ++f) {
    if (!face_in_domain(dt, loops, f)) continue;
    const int a = f->vertex(0)->info(), b = f->vertex(1)->info(), c = f->vertex(2)->info();
    mesh.faces.push_back({top[a], top[b], top[c]});           // counter-clockwise seen from +z
    mesh.faces.push_back({bottom[a], bottom[c], bottom[b]});  // seen from -z
  }
  return mesh;
}

}  // namespace

TriangleMesh make_random_genus(const GenusShapeOptions& options, std::uint64_t seed) {
  if (options.genus < 1) throw std::invalid_argument("make_random_genus: genus < 1");
  const int genus = options.genus;
  const int vertices = std::max(options.vertices, 40 * genus);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);

  // The loops first at a guessed spacing to know the area, then at the spacing that gives the
  // vertex count: doubling makes V = 2 (interior) + boundary ~ 2 area / (0.866 h^2).
  std::mt19937_64 probe = rng;
  double area = 0.0;
  for (const Loop& l : domain_loops(genus, options.hole_spacing, probe, 0.05)) area += loop_area(l);
  const double h = std::sqrt(2.0 * area / (0.866 * vertices));
  const std::vector<Loop> loops = domain_loops(genus, options.hole_spacing, rng, h);
  int boundary = 0;
  for (const Loop& l : loops) boundary += static_cast<int>(l.size());

  // The shape's draws come before the sampling's, so one seed at two vertex counts is one shape
  // meshed twice.
  SlabShape shape;
  shape.thickness_ratio = 0.8 + 0.6 * unit(rng);
  shape.bend_x = 0.3 * (unit(rng) - 0.5);
  shape.bend_y = 0.3 * (unit(rng) - 0.5);
  shape.turn = 2.0 * std::numbers::pi * unit(rng);

  const DomainTriangulation dt =
      triangulate_domain(loops, std::max(1, (vertices - boundary) / 2), h, rng);
  return lift_to_slab(dt, loops, shape);
}

}  // namespace metamorph
