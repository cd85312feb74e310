#include "ground_truth/remesh.h"

#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>

#include <cmath>
#include <string>
#include <unordered_map>

#include "core/errors.h"

namespace metamorph::ground_truth {
namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;
namespace PMP = CGAL::Polygon_mesh_processing;

SurfaceMesh to_surface_mesh(const TriangleMesh& mesh) {
  SurfaceMesh out;
  std::vector<SurfaceMesh::Vertex_index> handle;
  handle.reserve(mesh.positions.size());
  for (const Vec3& p : mesh.positions) handle.push_back(out.add_vertex({p.x(), p.y(), p.z()}));
  for (const Face& f : mesh.faces)
    if (out.add_face(handle[f[0]], handle[f[1]], handle[f[2]]) == SurfaceMesh::null_face())
      throw InputError("remesh: the mesh is not an oriented 2-manifold (CGAL refused a face)");
  return out;
}

TriangleMesh to_triangle_mesh(const SurfaceMesh& mesh) {
  TriangleMesh out;
  std::unordered_map<std::uint32_t, int> index;
  for (SurfaceMesh::Vertex_index v : mesh.vertices()) {
    index[static_cast<std::uint32_t>(v)] = out.num_vertices();
    const Kernel::Point_3& p = mesh.point(v);
    out.positions.emplace_back(p.x(), p.y(), p.z());
  }
  for (SurfaceMesh::Face_index f : mesh.faces()) {
    Face face{};
    int k = 0;
    for (SurfaceMesh::Vertex_index v : CGAL::vertices_around_face(mesh.halfedge(f), mesh))
      face[k++] = index.at(static_cast<std::uint32_t>(v));
    out.faces.push_back(face);
  }
  return out;
}

int euler_characteristic(const TriangleMesh& mesh) {
  // Closed triangle mesh: E = 3F/2.
  return mesh.num_vertices() - 3 * mesh.num_faces() / 2 + mesh.num_faces();
}

TriangleMesh remesh_once(const TriangleMesh& mesh, double edge_length, int iterations) {
  SurfaceMesh surface = to_surface_mesh(mesh);
  if (!CGAL::is_closed(surface)) throw InputError("remesh: the mesh is not closed");
  PMP::isotropic_remeshing(faces(surface), edge_length, surface,
                           PMP::parameters::number_of_iterations(iterations));
  surface.collect_garbage();
  return to_triangle_mesh(surface);
}

}  // namespace

TriangleMesh remesh_to_vertex_count(const TriangleMesh& mesh, const RemeshOptions& options) {
  if (options.target_vertices < 16) throw UsageError("remesh: target_vertices must be >= 16");
  double area = 0.0;
  for (const Face& f : mesh.faces)
    area += 0.5 * (mesh.positions[f[1]] - mesh.positions[f[0]])
                      .cross(mesh.positions[f[2]] - mesh.positions[f[0]])
                      .norm();
  // A closed mesh of V vertices has about 2V faces; equilateral ones of edge L have area
  // sqrt(3)/4 L^2 each.
  double edge_length = std::sqrt(2.0 * area / (std::sqrt(3.0) * options.target_vertices));
  TriangleMesh result;
  for (int attempt = 0; attempt < options.attempts; ++attempt) {
    result = remesh_once(mesh, edge_length, options.iterations);
    const double ratio = static_cast<double>(result.num_vertices()) / options.target_vertices;
    if (std::abs(ratio - 1.0) < 0.05) break;
    edge_length *= std::sqrt(ratio);
  }
  if (euler_characteristic(result) != euler_characteristic(mesh))
    throw InputError("remesh: the remeshed surface changed its Euler characteristic (" +
                     std::to_string(euler_characteristic(mesh)) + " -> " +
                     std::to_string(euler_characteristic(result)) + ")");
  return result;
}

}  // namespace metamorph::ground_truth
