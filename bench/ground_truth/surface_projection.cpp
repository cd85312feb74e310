#include "ground_truth/surface_projection.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <limits>
#include <vector>

namespace metamorph::ground_truth {
namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Triangle = Kernel::Triangle_3;
using Iterator = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, Iterator>;
using Traits = CGAL::AABB_traits<Kernel, Primitive>;

Kernel::Point_3 point(const Vec3& p) { return {p.x(), p.y(), p.z()}; }

/// Barycentric weights of p (on or near the triangle abc) by the sub-triangle areas.
Vec3 barycentric(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = (b - a).cross(c - a);
  const double total = n.squaredNorm();
  if (total == 0.0) return Vec3(1.0, 0.0, 0.0);  // degenerate face: its first corner
  const double wa = (c - b).cross(p - b).dot(n) / total;
  const double wb = (a - c).cross(p - c).dot(n) / total;
  return Vec3(wa, wb, 1.0 - wa - wb);
}

}  // namespace

struct SurfaceProjector::Tree {
  std::vector<Triangle> triangles;
  CGAL::AABB_tree<Traits> tree;
};

Vec3 SurfacePoint::on(const TriangleMesh& mesh) const {
  const Face& f = mesh.faces.at(face);
  return barycentric.x() * mesh.positions[f[0]] + barycentric.y() * mesh.positions[f[1]] +
         barycentric.z() * mesh.positions[f[2]];
}

SurfaceProjector::SurfaceProjector(const TriangleMesh& mesh)
    : mesh_(mesh), tree_(std::make_unique<Tree>()) {
  tree_->triangles.reserve(mesh.faces.size());
  for (const Face& f : mesh.faces)
    tree_->triangles.emplace_back(point(mesh.positions[f[0]]), point(mesh.positions[f[1]]),
                                  point(mesh.positions[f[2]]));
  tree_->tree.insert(tree_->triangles.cbegin(), tree_->triangles.cend());
  tree_->tree.accelerate_distance_queries();
}

SurfaceProjector::~SurfaceProjector() = default;

SurfacePoint SurfaceProjector::closest(const Vec3& query) const {
  const auto [p, it] = tree_->tree.closest_point_and_primitive(point(query));
  SurfacePoint out;
  out.face = static_cast<int>(it - tree_->triangles.cbegin());
  out.position = Vec3(p.x(), p.y(), p.z());
  const Face& f = mesh_.faces[out.face];
  out.barycentric = barycentric(out.position, mesh_.positions[f[0]], mesh_.positions[f[1]],
                                mesh_.positions[f[2]]);
  return out;
}

int nearest_vertex(const TriangleMesh& mesh, const Vec3& query) {
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const double d = (mesh.positions[v] - query).squaredNorm();
    if (d < best_d) best = v, best_d = d;
  }
  return best;
}

}  // namespace metamorph::ground_truth
