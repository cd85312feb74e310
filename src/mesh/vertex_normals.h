#pragma once
// Unit vertex normals: the sum of the (area-weighted) normals of the faces around each vertex,
// normalized. A vertex in no face gets no direction (NaN after normalizing zero, as Eigen does).

#include <vector>

#include "mesh/triangle_mesh.h"

namespace metamorph {

/// Per vertex its unit normal, from counter-clockwise faces.
/// \pre every face's indices are vertices of `positions`
std::vector<Vec3> unit_vertex_normals(const std::vector<Vec3>& positions,
                                      const std::vector<Face>& faces);

}  // namespace metamorph
