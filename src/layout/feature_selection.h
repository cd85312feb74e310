#pragma once
// The default that needs no picking: corresponding features on two closed genus-0 meshes,
// chosen automatically. Both meshes are put in their principal frames; each of the 24
// axis-to-axis rotations starts a similarity ICP of the target onto the source and the best fit
// wins; an affine ICP then lets legs, heads and tails meet although the proportions differ.
// Features are the extremities of each mesh (geodesic farthest-point samples, which find leg,
// ear, horn and tail tips first); a source extremity is paired with the target extremity that is
// its mutual nearest neighbour in the aligned frame, within a radius. Axis extremes fill up
// when fewer than four pairs agree.

#include <Eigen/Geometry>
#include <vector>

#include "embedding/disk_corners.h"
#include "embedding/principal_frame.h"
#include "mesh/triangle_mesh.h"

namespace metamorph {

struct FeatureSelectionOptions {
  int extremity_samples = 12;    ///< farthest-point samples per mesh
  double match_radius = 0.8;     ///< max aligned distance of a pair (units: RMS extent per axis)
  double min_separation = 0.25;  ///< min distance between two features of one mesh (same units)
  /// Fewer agreeing extremities than this are topped up with the extremes along the aligned
  /// axes and diagonals (at least 4: a layout needs them).
  int min_features = 4;
};

/// The min_features a pair of this size gets: 4, or one per 80,000 vertices of the larger mesh
/// (at most 12), so that the patches of a very large mesh stay small enough to embed quickly
/// and to share out over the cores (measured at 500k: 4 features 34 s, 6 features 25 s, 10
/// features 28 s without frames; more features cost layout paths).
int min_features_for_size(int vertices);

/// Both meshes' vertices in one frame: the source's principal frame with every axis at unit RMS
/// extent, the target turned there by the best of the 24 axis-to-axis rotations (similarity
/// ICP) and then by an affine ICP. The extrinsic fit the automatic features pair by, and the
/// starts of the intrinsic correspondence.
struct ExtrinsicFit {
  /// Each mesh's affine map into the common frame: they apply to any points of the meshes, e.g.
  /// the full meshes of the proxies the fit was made on.
  Eigen::Affine3d source_frame = Eigen::Affine3d::Identity();
  Eigen::Affine3d target_frame = Eigen::Affine3d::Identity();
  std::vector<Vec3> source, target;  ///< per vertex, in the common frame
};
ExtrinsicFit fit_extrinsically(const TriangleMesh& source, const TriangleMesh& target);

/// The fit's frames applied to these meshes' vertices (the meshes it was fitted on, or others
/// in the same place: full meshes of proxies).
ExtrinsicFit fit_applied_to(const ExtrinsicFit& fit, const TriangleMesh& source,
                            const TriangleMesh& target);

/// One of the 24 axis-to-axis starts before its affine ICP: its frames (principal frames, each
/// axis at unit RMS extent, the target's axes turned by `rotation`) and its similarity-ICP
/// residual on 200 samples.
struct RigidStart {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  double residual = 0.0;
  ExtrinsicFit frames;  ///< source_frame and target_frame only (no points)
  /// The meshes' principal frames, found once for all 24 starts and their affine ICPs.
  PrincipalFrame source_axes, target_axes;
};

/// All 24 starts, best residual first (a tie keeps the earlier rotation).
std::vector<RigidStart> rigid_starts(const TriangleMesh& source, const TriangleMesh& target);

/// A start with its affine ICP, on these meshes (the ones rigid_starts saw).
ExtrinsicFit refined_fit(const TriangleMesh& source, const TriangleMesh& target,
                         const RigidStart& start);

/// The `count` best of the 24 starts, best first, each with its affine ICP.
std::vector<ExtrinsicFit> extrinsic_fits(const TriangleMesh& source, const TriangleMesh& target,
                                         int count);

/// At least options.min_features pairs (axis extremes, then diagonal extremes, fill up when too
/// few extremities agree), most prominent first.
/// \pre both meshes closed and valid
std::vector<VertexPair> choose_features(const TriangleMesh& source, const TriangleMesh& target,
                                        const FeatureSelectionOptions& options = {});

/// The same from a fit already made (fit_extrinsically, or the correspondence's, applied to
/// these meshes): the 24-rotation search is the costly part.
/// \pre fit.source / fit.target hold one point per vertex of source / target
std::vector<VertexPair> choose_features(const TriangleMesh& source, const TriangleMesh& target,
                                        const ExtrinsicFit& fit,
                                        const FeatureSelectionOptions& options = {});

}  // namespace metamorph
