#include "evaluation/cgal_surface.h"

#include <vector>

#include "core/errors.h"

namespace metamorph {

CgalSurface cgal_surface(const TriangleMesh& mesh, const std::filesystem::path& file) {
  CgalSurface surface;
  std::vector<CgalSurface::Vertex_index> vertices;
  vertices.reserve(mesh.positions.size());
  for (const Vec3& p : mesh.positions)
    vertices.push_back(surface.add_vertex({p.x(), p.y(), p.z()}));
  for (const Face& f : mesh.faces)
    if (surface.add_face(vertices[f[0]], vertices[f[1]], vertices[f[2]]) ==
        CgalSurface::null_face())
      throw InputError(file, "its faces do not form a manifold surface");
  return surface;
}

}  // namespace metamorph
