#include "mesh/generate.h"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/convex_hull_3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <random>

namespace metamorph {

TriangleMesh make_random_disk(int vertices, std::uint64_t seed) {
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, Kernel>;
  using Tds = CGAL::Triangulation_data_structure_2<Vb>;
  using Delaunay = CGAL::Delaunay_triangulation_2<Kernel, Tds>;

  vertices = std::max(vertices, 16);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int ring =
      std::max(8, static_cast<int>(std::round(2.5 * std::sqrt(static_cast<double>(vertices)))));
  const int interior = vertices - ring;
  std::vector<std::pair<Kernel::Point_2, int>> points;
  const double phase = unit(rng) * 2.0 * std::numbers::pi;
  for (int i = 0; i < ring; ++i) {
    const double a = phase + 2.0 * std::numbers::pi * (i + 0.3 * (unit(rng) - 0.5)) / ring;
    points.push_back({Kernel::Point_2(std::cos(a), std::sin(a)), i});
  }
  const double inner = 1.0 - 1.5 / ring;  // keep interior points off the rim
  while (static_cast<int>(points.size()) < ring + interior) {
    const double x = 2.0 * unit(rng) - 1.0, y = 2.0 * unit(rng) - 1.0;
    if (x * x + y * y < inner * inner)
      points.push_back({Kernel::Point_2(x, y), static_cast<int>(points.size())});
  }
  Delaunay dt(points.begin(), points.end());

  // A smooth random height field: a few random waves and bumps.
  struct Wave {
    double fx, fy, phase, amplitude;
  };
  std::vector<Wave> waves;
  for (int k = 0; k < 4; ++k)
    waves.push_back({4.0 * unit(rng) - 2.0, 4.0 * unit(rng) - 2.0,
                     2.0 * std::numbers::pi * unit(rng), 0.15 * unit(rng)});
  auto height = [&](double x, double y) {
    double z = 0.0;
    for (const Wave& w : waves) z += w.amplitude * std::sin(w.fx * x + w.fy * y + w.phase);
    return z + 0.2 * std::exp(-4.0 * ((x - 0.2) * (x - 0.2) + y * y));
  };

  TriangleMesh mesh;
  mesh.positions.resize(points.size());
  for (const auto& [p, id] : points) mesh.positions[id] = Vec3(p.x(), p.y(), height(p.x(), p.y()));
  for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f)
    mesh.faces.push_back({f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()});
  return mesh;
}

namespace {

using HullKernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using HullPoint = HullKernel::Point_3;
using Hull = CGAL::Surface_mesh<HullPoint>;

// The order of function arguments' evaluation is unspecified (GCC goes right to left, clang
// left to right): draws are sequenced explicitly, z first, so every compiler makes the same
// mesh as the GCC builds always did.
template <class Distribution>
Vec3 random_vector(Distribution& distribution, std::mt19937_64& rng, double scale, double offset) {
  const double z = offset + scale * distribution(rng);
  const double y = offset + scale * distribution(rng);
  const double x = offset + scale * distribution(rng);
  return Vec3(x, y, z);
}

std::vector<HullPoint> random_unit_sphere_points(int count, std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<HullPoint> points;
  while (static_cast<int>(points.size()) < count) {
    const Vec3 d = random_vector(normal, rng, 1.0, 0.0);
    if (d.norm() < 1e-6) continue;
    const Vec3 p = d.normalized();
    points.emplace_back(p.x(), p.y(), p.z());
  }
  return points;
}

// Star-shaped deformations of the unit sphere keep every face facing outwards.
struct StarShape {
  struct Bump {
    Vec3 direction;
    double height, sharpness;
  };
  Vec3 axes;  // of the ellipsoid
  std::vector<Bump> bumps;

  Vec3 place(const Vec3& d, ClosedShape shape) const {
    if (shape == ClosedShape::ellipsoid) return d.cwiseProduct(axes);
    if (shape != ClosedShape::blobby && shape != ClosedShape::spiky) return d;
    double r = 1.0;
    for (const Bump& b : bumps) r += b.height * std::exp(-b.sharpness * (1.0 - d.dot(b.direction)));
    return r * d;
  }
};

StarShape draw_star_shape(ClosedShape shape, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  StarShape star;
  star.axes = random_vector(unit, rng, 1.2, 0.4);
  for (int k = 0; k < 5; ++k) {
    const Vec3 d = random_vector(normal, rng, 1.0, 0.0).normalized();
    star.bumps.push_back({d, k < 2 ? 0.6 + 0.6 * unit(rng) : 0.2 * unit(rng), k < 2 ? 12.0 : 3.0});
  }
  // Long thin spikes (drawn after everything the other shapes draw, which stay as they were).
  if (shape == ClosedShape::spiky)
    for (int k = 0; k < 6; ++k) {
      const Vec3 d = random_vector(normal, rng, 1.0, 0.0).normalized();
      star.bumps.push_back({d, 1.5 + 2.0 * unit(rng), 300.0});
    }
  return star;
}

// The hull's own vertex and face order depends on CGAL's internals; number the vertices in
// input order and sort the faces, so the mesh depends on the seed alone.
TriangleMesh hull_in_input_order(const std::vector<HullPoint>& points, const Hull& hull,
                                 const StarShape& star, ClosedShape shape) {
  std::map<std::array<double, 3>, int> input_index;
  for (int i = 0; i < static_cast<int>(points.size()); ++i)
    input_index.emplace(std::array<double, 3>{points[i].x(), points[i].y(), points[i].z()}, i);
  std::vector<int> used_inputs;
  std::vector<int> input_of(hull.number_of_vertices(), -1);
  for (Hull::Vertex_index v : hull.vertices()) {
    const HullPoint& p = hull.point(v);
    input_of[v.idx()] = input_index.at({p.x(), p.y(), p.z()});
    used_inputs.push_back(input_of[v.idx()]);
  }
  std::sort(used_inputs.begin(), used_inputs.end());
  std::vector<int> index_of_input(points.size(), -1);
  TriangleMesh mesh;
  for (int i : used_inputs) {
    index_of_input[i] = mesh.num_vertices();
    mesh.positions.push_back(star.place(Vec3(points[i].x(), points[i].y(), points[i].z()), shape));
  }
  for (Hull::Face_index f : hull.faces()) {
    Face face{};
    int i = 0;
    for (Hull::Vertex_index v : CGAL::vertices_around_face(hull.halfedge(f), hull))
      face[i++] = index_of_input[input_of[v.idx()]];
    std::rotate(face.begin(), std::min_element(face.begin(), face.end()), face.end());
    mesh.faces.push_back(face);
  }
  std::sort(mesh.faces.begin(), mesh.faces.end());
  return mesh;
}

}  // namespace

TriangleMesh make_random_closed(int vertices, std::uint64_t seed, ClosedShape shape) {
  std::mt19937_64 rng(seed);
  // The sphere's points, then the shape's draws: the order the generator has always drawn in
  // (another order would change every generated mesh, the tests' and the users' seeds).
  const std::vector<HullPoint> points = random_unit_sphere_points(std::max(vertices, 8), rng);
  Hull hull;
  CGAL::convex_hull_3(points.begin(), points.end(), hull);
  const StarShape star = draw_star_shape(shape, rng);
  return hull_in_input_order(points, hull, star, shape);
}

}  // namespace metamorph
