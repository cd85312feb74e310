#pragma once
// The default that needs no picking: corresponding features on two closed genus-0 meshes,
// chosen automatically. Both meshes are normalized and aligned by their principal axes; of the
// four right-handed sign choices the one with the smallest two-sided nearest-point distance
// between the meshes wins (more robust than any moment sign rule for animals whose front and
// back weigh alike). Features are the extremities of each mesh (geodesic farthest-point samples,
// which find leg, ear, horn and tail tips first) and the extremes along the aligned axes; a
// source extremity is paired with the target extremity that is its mutual nearest neighbour in
// the aligned frame.

#include <vector>

#include "embedding/disk_corners.h"
#include "mesh/triangle_mesh.h"

namespace metamorph {

struct FeatureSelectionOptions {
  int extremity_samples = 12;    ///< farthest-point samples per mesh
  double match_radius = 0.8;     ///< max aligned distance of a pair (units: RMS extent per axis)
  double min_separation = 0.25;  ///< min distance between two features of one mesh (same units)
};

/// At least 4 pairs (axis extremes fill up when too few extremities agree), most prominent
/// first.
/// \pre both meshes closed and valid
std::vector<VertexPair> choose_features(const TriangleMesh& source, const TriangleMesh& target,
                                        const FeatureSelectionOptions& options = {});

}  // namespace metamorph
