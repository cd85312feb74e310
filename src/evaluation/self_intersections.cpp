#include "evaluation/self_intersections.h"

// The only file that includes PMP's self-intersection test (slow to compile).
#include <CGAL/Polygon_mesh_processing/self_intersections.h>

#include <iterator>
#include <vector>

#include "evaluation/cgal_surface.h"

namespace metamorph {

SelfIntersections find_self_intersections(const TriangleMesh& mesh,
                                          const std::filesystem::path& file) {
  const CgalSurface surface = cgal_surface(mesh, file);
  std::vector<std::pair<CgalSurface::Face_index, CgalSurface::Face_index>> pairs;
  CGAL::Polygon_mesh_processing::self_intersections(surface, std::back_inserter(pairs));
  SelfIntersections out;
  // cgal_surface adds the faces in the mesh's order, so a face index is the mesh's.
  for (const auto& [a, b] : pairs)
    if (a == b)
      ++out.degenerate_faces;
    else
      out.face_pairs.push_back({static_cast<int>(a.idx()), static_cast<int>(b.idx())});
  out.pairs = static_cast<long long>(out.face_pairs.size());
  return out;
}

}  // namespace metamorph
