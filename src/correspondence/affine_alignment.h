#pragma once
// Affine alignment of two surfaces: the least-squares affine map of a correspondence, and
// affine ICP that brings a source surface onto a target by point-to-plane distances. A shape
// stretched along some axes (a taller head, a longer-legged animal) is an affine image of the
// other, which no similarity fits and the Laplace-Beltrami basis does not keep (its
// eigenfunctions mix and swap order under a stretch): an affine fit is then the map.

#include <Eigen/Core>
#include <vector>

#include "mesh/triangle_mesh.h"

namespace metamorph {

/// The map x -> A x + b (homogeneous 4x4) that best takes `from` onto `to` (columns) in the
/// least-squares sense, when its determinant is positive; else, and when the points are too
/// flat to fix an affine map, the orientation-preserving similarity (Umeyama). Never a
/// reflection.
/// \pre from and to have the same number of columns, at least 3
Eigen::Matrix4d affine_fit(const Eigen::Matrix3Xd& from, const Eigen::Matrix3Xd& to);

struct AffineIcpOptions {
  int rounds = 12;
  /// Weight of the point-to-point distances next to the point-to-plane ones: a little keeps
  /// the fit from sliding along flat parts; much slows it down to point-to-point ICP's pace
  /// (20 degrees off on a head: 0.001 of the diagonal after 6 rounds with 0.01, 0.025 with 0.1).
  double point_weight = 0.01;
};

/// Affine ICP of `source` onto the surface of `target` (vertices with unit outward
/// `target_normals`): each round every moved source point is paired with its nearest target
/// vertex and the affine map minimizing the squared point-to-plane distances (plus
/// options.point_weight times the point-to-point ones) is applied; a round whose map would
/// turn the surface over (determinant <= 0) ends it. Returns the map applied (homogeneous 4x4,
/// determinant > 0), to be applied to other points of the same surface too.
/// \pre target_normals.size() == target.size(); neither is empty
Eigen::Matrix4d affine_icp(const std::vector<Vec3>& source, const std::vector<Vec3>& target,
                           const std::vector<Vec3>& target_normals,
                           const AffineIcpOptions& options = {});

}  // namespace metamorph
