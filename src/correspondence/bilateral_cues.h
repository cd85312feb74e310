#pragma once
// Paired parts of a mirror-symmetric shape (symmetry_plane.h), found on its proxy: the flattest
// pair of mirror-image patches a third of the RMS radius across, and which way is up: on the
// patches' side the surface reaches farther one way along the plane. Meant as part information
// for two heads (cheeks on cheeks); measured, the flattest patches are not the same part on two
// heads (the temples of the Max Planck bust, the back of the Venus' skull), so the option that
// uses them is off (CorrespondenceOptions::bilateral; docs/correspondence.md, "Bilateral cues").
// They give
//   - a rigid start: the planes on each other, the patches' direction from the centroid (the
//     front) on the other's, up on up;
//   - a measure of any map: how far it sends the source's patches from the target's.

#include <Eigen/Core>
#include <array>
#include <vector>

#include "correspondence/symmetry_plane.h"
#include "layout/feature_selection.h"
#include "mesh/triangle_mesh.h"

namespace metamorph {

struct BilateralCueOptions {
  /// Radius of the patches whose flatness is compared, in RMS radii of the shape: a cheek is
  /// about a third of a head's radius across.
  double patch_radius = 0.3;
  /// A patch must fill its disk (its second principal variance at least this fraction of a
  /// full disk's r^2 / 4): a rim or a thin part is no patch.
  double patch_fill = 0.6;
  /// Patches at least this far from the plane (RMS radii): the pair lies on either side.
  double patch_offset = 0.2;
  /// The patches must be distinct: their flatness at most this fraction of the flattest pair's
  /// away from them (two patch radii). Measured: the shared heads 0.66-0.69, the cow 0.71, the
  /// triceratops 0.64; a generated blob 0.89-0.97 and the pig 0.97, whose flattest spots are
  /// anywhere and no part.
  double distinct = 0.8;
  /// Least reach (RMS radii) that counts: of the patches' midpoint from the centroid along the
  /// plane (the front), and of the difference between how far the surface in front of the
  /// patches reaches up and down (which way is up); below it the cues are not found.
  double reach_margin = 0.05;
};

struct BilateralCues {
  bool found = false;
  std::array<int, 2> patches{-1, -1};  ///< proxy vertices, on the normal's side first
  Vec3 normal = Vec3::UnitX();         ///< the plane's, turned so that front x up points along it
  Vec3 front = Vec3::UnitY();          ///< unit, in the plane: centroid to the patches' midpoint
  Vec3 centroid = Vec3::Zero();
  double radius = 1.0;         ///< RMS radius
  double flatness = 1.0;       ///< RMS off-plane spread of the patches over their radius
  double next_flatness = 1.0;  ///< of the flattest pair away from them (1: none)
};

/// The cues of a shape whose plane is `plane` (not found when the shape is not symmetric or no
/// pair qualifies).
/// \pre proxy valid, mass per proxy vertex, surface from sample_surface of the same shape
BilateralCues bilateral_cues(const TriangleMesh& proxy, const Eigen::VectorXd& mass,
                             const SymmetryPlane& plane, const SurfaceSamples& surface,
                             const BilateralCueOptions& options = {});

/// The rigid start that puts the source's cues on the target's: the frames (front, normal,
/// front x normal) at the centroids, scaled by the RMS radii. A rotation, never a reflection.
/// \pre both found
ExtrinsicFit bilateral_fit(const BilateralCues& source, const BilateralCues& target);

/// How far `map` (source proxy vertex -> target proxy vertex) sends each source patch from the
/// target's patch on the same side (up kept up: a map turned upside down about the front swaps
/// them), the mean over the two in target RMS radii.
/// \pre both found, map over the source proxy
double bilateral_cue_error(const std::vector<int>& map, const TriangleMesh& target_proxy,
                           const BilateralCues& source, const BilateralCues& target);

}  // namespace metamorph
