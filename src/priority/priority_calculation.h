#pragma once
// PriorityCalculation() of the paper (section 3.3.2, equations (1) and (2)) on the 3D meshes,
// and the sort-and-normalize step that turns the measures into priorities in (0, 1].

#include <array>
#include <vector>

#include "mesh/triangle_mesh.h"

namespace metamorph {

/// Equation (1): mean curvature (length of the cotangent Laplacian over the barycentric area)
/// times the area of the 1-ring, per vertex.
std::vector<double> vertex_feature_measure(const TriangleMesh& mesh);

/// Equation (2): |n1 - n2| * (area(f1) + area(f2)) per edge; 0 for boundary edges (one face).
/// \pre edges are edges of the mesh (a < b)
std::vector<double> edge_feature_measure(const TriangleMesh& mesh,
                                         const std::vector<std::array<int, 2>>& edges);

/// Ranks `measure[i]` for the listed ids and maps rank r (0-based) of N to (r + 1) / N, so every
/// priority lies in (0, 1]. Ascending: small measures first (the paper's order for the source,
/// whose features should dissolve last); descending: large first (the target, whose features
/// should arise first). Ties are broken by id, so the result is deterministic.
std::vector<double> normalized_priorities(const std::vector<double>& measure,
                                          const std::vector<int>& ids, bool ascending);

}  // namespace metamorph
