#include "evaluation/surface_step.h"

// The kernel first: PMP's distance.h does not include the kernel's global functions itself.
#include "evaluation/cgal_surface.h"

// The only file that includes PMP's distance functions (slow to compile).
#include <CGAL/Polygon_mesh_processing/distance.h>

namespace metamorph {

double surface_step(const TriangleMesh& a, const std::filesystem::path& file_a,
                    const TriangleMesh& b, const std::filesystem::path& file_b,
                    double error_bound) {
  const CgalSurface sa = cgal_surface(a, file_a), sb = cgal_surface(b, file_b);
  return CGAL::Polygon_mesh_processing::bounded_error_symmetric_Hausdorff_distance<
      CGAL::Sequential_tag>(sa, sb, error_bound);
}

}  // namespace metamorph
