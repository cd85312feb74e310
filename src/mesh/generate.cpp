#include "mesh/generate.h"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>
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

}  // namespace metamorph
