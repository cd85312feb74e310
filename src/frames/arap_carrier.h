#pragma once
// The carrier of the arap trajectories (frames/shape_trajectories.h): the refined source mesh
// (every patch's start faces, glued by global ids), each vertex with its image on the target,
// turned from the source to the target by as-rigid-as-possible interpolation (Alexa, Cohen-Or &
// Levin 2000) solved in the gradient domain (Xu et al. 2005).
//
// Per carrier triangle the affine map from its source to its target triangle (normals mapped
// onto normals, scaled by the square root of the area ratio) is split by polar decomposition
// into a rotation R and a symmetric stretch S; at time t the triangle wants R(t) S(t): R(t) =
// slerp(I, R0, t) times the rest of R about its own axis by t times its angle (R0 the whole
// object's turn), S(t) = S^t (sizes blend on a log scale). The positions at t are the
// least-squares fit of those maps with cotangent weights: one sparse Cholesky factorization,
// three back-substitutions per frame; each connected component's centroid moves on its straight
// line. The fit's residuals at both ends are blended back in, so the carrier is exactly at its
// ends at t = 0 and 1. Every other morph vertex (VSO-inserted target vertices, Steiner vertices)
// is placed by its barycentric point in the carrier triangle holding its domain position plus
// its offsets from it at the two ends, carried by that triangle's rotation and size.
//
// Chords. A source triangle laid on the target is a chord of the target surface; across a thin
// part or a crease its own normal can point against the surface's (0.8-12 % of the source
// triangles of the shared pairs, docs/trajectories.md), and oriented by that normal it wants to
// turn over by about half a turn, crumpling its neighbours mid-morph. With `target_normals`, such
// a triangle is oriented by the target surface instead: its map is then a mirror in its plane,
// so it takes the rotation of the surface it lies on and the absolute value of its stretch, and
// it is fitted with a tenth of the weight (its target shape is the chord's, not the surface's);
// the blended end residual folds it into place only towards t = 1.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/SparseCholesky>
#include <array>
#include <vector>

#include "mesh/triangle_mesh.h"
#include "transform/multi_patch_transformation.h"
#include "transform/triangulation.h"

namespace metamorph {

/// Per global morph vertex: the direction of the target surface's normal at its target point.
/// `connectivity` (one per patch, local ids) is the target's: each patch's log replayed to its
/// end. A vertex of it takes its faces' area-weighted normals; any other vertex (removed on the
/// way) the barycentric blend of the normals of the triangle that holds its domain position.
std::vector<Vec3> target_surface_normals(const SurfaceMorph& morph,
                                         const std::vector<Triangulation>& connectivity);

class ArapCarrier {
 public:
  /// `connectivity`: one triangulation per patch (local ids, domain positions), whose live
  /// triangles are the carrier's faces (each patch's start triangulation). `target_normals`: the
  /// target surface's normals per global vertex (target_surface_normals), or null to orient every
  /// triangle by its own normal (morph files before version 5).
  /// \pre build_surface_transformation ran on `morph`
  /// \throw InternalError if the carrier's Laplacian cannot be factorized
  ArapCarrier(const SurfaceMorph& morph, const std::vector<Triangulation>& connectivity,
              const std::vector<Vec3>* target_normals);

  /// Every global morph vertex at time s, 0 < s < 1.
  std::vector<Vec3> positions_at(double s) const;

  int vertex_count() const { return static_cast<int>(carrier_vertex_.size()); }
  int face_count() const { return static_cast<int>(faces_.size()); }
  /// Triangles oriented by the target surface instead of their own normal.
  int reoriented_face_count() const { return reoriented_; }

 private:
  struct CarrierFace {
    std::array<int, 3> v{};          ///< carrier indices
    std::array<double, 3> weight{};  ///< of the edge opposite corner k (half its cotangent)
    Eigen::Vector3d turn = Eigen::Vector3d::Zero();  ///< rest rotation: axis * angle
    Eigen::Matrix3d stretch_axes = Eigen::Matrix3d::Identity();
    Eigen::Vector3d log_stretch = Eigen::Vector3d::Zero();
  };
  /// A morph vertex as a point of a carrier triangle plus its offsets at the two ends (the target
  /// one in the triangle's unturned, unscaled frame).
  struct Placement {
    int face = -1;
    std::array<double, 3> weight{};
    Vec3 source_offset = Vec3::Zero();
    Vec3 target_offset = Vec3::Zero();
  };

  void make_face(CarrierFace& f, const std::vector<Vec3>* target_normals);
  void make_turns_consistent();
  void factorize();
  Eigen::Matrix3d face_rotation(const CarrierFace& f, const Eigen::Matrix3d& global,
                                double s) const;
  /// The least-squares fit at s (carrier vertices, centroids on their straight lines).
  std::vector<Vec3> fit(double s) const;
  void place_free_vertices(const SurfaceMorph& morph,
                           const std::vector<Triangulation>& connectivity,
                           const std::vector<std::vector<int>>& face_of_triangle);

  std::vector<int> carrier_vertex_;  ///< carrier index -> global morph vertex
  std::vector<int> carrier_of_;      ///< global morph vertex -> carrier index, or -1
  std::vector<CarrierFace> faces_;
  std::vector<Vec3> source_, target_;  ///< carrier vertices' end points
  std::vector<int> component_;         ///< carrier index -> connected component
  std::vector<int> unknown_;           ///< carrier index -> row of the reduced system, or -1
  std::vector<Vec3> centroid_source_, centroid_target_;
  std::vector<int> component_size_;
  Eigen::Quaterniond global_rotation_ = Eigen::Quaterniond::Identity();
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver_;
  std::vector<Vec3> residual_source_, residual_target_;  ///< per carrier vertex: end - fit(end)
  std::vector<Placement> free_;  ///< per global morph vertex not on the carrier (face -1: on it)
  std::vector<Vec3> morph_source_, morph_target_;
  int reoriented_ = 0;
};

}  // namespace metamorph
