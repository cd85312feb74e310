#pragma once
// Shape quality of a frame's triangles (section 4 of the paper judges in-between meshes by
// their triangles): the smallest angle and the distribution of the aspect ratio
// 36 / sqrt(3) * area / perimeter^2, which is 1 for an equilateral triangle and 0 for a
// degenerate one (the same measure as ../shared/tools/frame_quality.py).

#include "mesh/triangle_mesh.h"

namespace metamorph {

struct TriangleQuality {
  double min_angle_degrees = 0.0;
  double aspect_min = 0.0;
  double aspect_p1 = 0.0;  ///< 1st percentile (to 1/4096)
  double aspect_p5 = 0.0;
  double aspect_median = 0.0;
};

/// \pre mesh has at least one face
TriangleQuality measure_triangle_quality(const TriangleMesh& mesh);

}  // namespace metamorph
