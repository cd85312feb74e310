#pragma once
// The candidate maps of the correspondence (correspondence.h) and how they are judged: each is
// a functional map (descriptors, optionally seeds) or a rigid start, refined by ZoomOut into a
// point-to-point map on the proxies, then scored by its reflection test (map_orientation.h),
// its geodesic distortion and, among the maps whose distortion is alike, its descriptor error.

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "correspondence/correspondence.h"
#include "layout/feature_selection.h"

namespace metamorph {

/// One candidate map on the proxies.
struct Candidate {
  std::string method;
  Eigen::MatrixXd fmap;     ///< the functional map after ZoomOut
  std::vector<int> map;     ///< source proxy vertex -> target proxy vertex
  double flipped = 0.5;     ///< fraction of turned-over image triangles
  double distortion = 1.0;  ///< mean geodesic disagreement between samples (/ diameter)
  /// How unlike the wave kernel signatures at each vertex and its image are (mass-weighted RMS,
  /// relative to the signatures' own RMS): the descriptor term of the functional map, read on
  /// the point map; decides among maps the geodesic distortion cannot tell apart.
  double descriptor_error = 1.0;
  /// How far the map is from a similarity (point-to-plane residual after Procrustes and ICP,
  /// over the target's RMS radius): decides among the alike when the descriptors cannot.
  double rigid_residual = 1.0;
  /// How far the map is from an affine map (no ICP; over the target's RMS radius): about the
  /// target's vertex spacing when the target is the source stretched along some axes (and
  /// moved) and the map is that stretch.
  double affine_residual = 1.0;
  /// `map` is the map itself on every target vertex (an extrinsic alignment's nearest points),
  /// not ZoomOut's reading of `fmap` on the target samples.
  bool pointwise = false;
  double seed_error = 0.0;  ///< mean distance of the seeds' images to their partners
  /// The user's seeds are terms of its functional map (seeded_candidate): it bends to keep them,
  /// mirrored ones too, so it cannot say whether they ask for a reflection (seed_checks.h).
  bool seeded = false;
  /// A rigid start that only the intrinsic screen chose (start_screen.h): it must beat the
  /// others by more than the distortion's noise, a tie goes to them (rank).
  bool screened = false;
  /// When both shapes have bilateral cues (bilateral_cues.h): how far the map sends the source's
  /// patches from the target's (mean, in target RMS radii); decides first among the maps whose
  /// distortion is within 20 % of the lowest (rank). Negative: no cues.
  double cue_error = -1.0;
  /// Coordinates of its own added to the spectral embedding of its nearest-neighbour searches
  /// (empty: the context's), e.g. the bilateral cue frame that keeps the map near its start.
  Eigen::MatrixXd source_extra, target_extra;
  /// The candidates' ZoomOut samples and least-squares factorizations, made once (zoomout.h).
  ZoomOutPlan plan;
  /// Staged ZoomOut (ZoomOutStaging): of the plan's steps, those done so far (all of them: refined
  /// to the final size), and the geodesic distortion of the map after the first stage's steps at
  /// the distortion's samples (negative: not staged). A staged candidate whose `map` is still
  /// empty waits for finish_candidates.
  std::size_t zoom_steps = 0;
  double stage_distortion = -1.0;
};

/// What every candidate map shares: the two shapes, the fit, the basis sizes, the samples and
/// the orientation operators.
struct MapContext {
  const SpectralShape& src;
  const SpectralShape& tgt;
  std::vector<std::array<int, 2>> user_seeds;  ///< proxy vertices
  int k = 20;
  ZoomOutOptions zoom;
  std::vector<int> source_rows, target_rows;  ///< every source vertex, the target samples
  std::vector<Eigen::MatrixXd> source_operators, target_operators;
  /// affine_floor(target proxy): how affine a map of a stretched copy is by the snap alone.
  double affine_floor = 0.0;
  /// Coordinates added to the spectral embedding in every nearest-neighbour search (empty, or
  /// the distance to the symmetry plane when both shapes are mirror symmetric).
  Eigen::MatrixXd source_extra, target_extra;
  /// The candidates' ZoomOut samples and least-squares factorizations, made once (zoomout.h).
  ZoomOutPlan plan;
  ZoomOutStaging staging;  ///< the candidates' (off in anchored_candidate's own context)
};

MapContext map_context(const SpectralShape& src, const SpectralShape& tgt,
                       std::vector<std::array<int, 2>> user_seeds,
                       const CorrespondenceOptions& options);

/// A functional map from the descriptors (and the seeds: the user's and `more`), refined.
Candidate seeded_candidate(const MapContext& ctx, const std::vector<std::array<int, 2>>& more,
                           double orientation_sign, std::string method);

/// A rigid start: nearest aligned target vertex, its functional map, refined.
Candidate extrinsic_candidate(const MapContext& ctx, const ExtrinsicFit& start, std::string method);

/// An extrinsic fit brought on by affine ICP (affine_alignment.h), its map the nearest aligned
/// target vertex, no ZoomOut; only when the target is then an affine image of the source to
/// within ctx.affine_floor (a stretched copy), else none. The Laplace-Beltrami basis is not
/// kept by a stretch (eigenfunctions mix and swap), an affine fit is: on a stretched copy this
/// map is right where ZoomOut's drifts.
std::optional<Candidate> aligned_candidate(const MapContext& ctx, const ExtrinsicFit& start,
                                           std::string method);

/// A rigid start whose aligned coordinates stay in the embedding of every nearest-neighbour
/// search, weighing like `weight` eigenfunctions: ZoomOut refines the map without leaving the
/// start's pose (the bilateral cues' start, which every whole-shape score would turn away).
Candidate anchored_candidate(const MapContext& ctx, const ExtrinsicFit& start, double weight,
                             std::string method);

/// Staged ZoomOut (ctx.staging): maps and scores the candidates left after the first stage.
/// Those whose stage distortion is within ctx.staging.bands noise bands of the lowest distortion
/// known (theirs and the scored valid candidates') are refined to the final size first; then,
/// as long as a valid candidate left at the stage size is within the bands of the lowest valid
/// distortion (among the maps that keep the seeds, as rank() judges), it is refined too. So every
/// map that rank() can call alike to the best, or runner_margin() near it, is at the final size.
void finish_candidates(const MapContext& ctx, std::vector<Candidate>& candidates);

/// How much two maps' geodesic distortions may differ by noise alone: a tenth of it, and at
/// least a hundredth of the diameter (edge-graph geodesics of two different meshes disagree by
/// that much even for the true map of a remeshed copy). Maps closer than this are *alike*.
double distortion_noise(double distortion);

/// Valid candidates (not reflections), best first: by geodesic distortion; within 10 % of each
/// other the descriptors or the rigid fit decide; with bilateral cues, the cue error decides
/// first among the maps within 20 % of the lowest distortion. Seeds, when given, are a hard
/// preference: the candidates that keep them (image within a tenth of the diameter) come first.
/// With `snap_floor` > 0 (affine_floor): when an alike map is affine to within it, the
/// affine residual decides among the alike first (a stretched copy).
std::vector<const Candidate*> rank(const std::vector<Candidate>& candidates,
                                   double snap_floor = 0.0);

/// How far a right map's images may lie from an exact affine image by the snap to the vertices
/// of `target` alone: half the mean distance from a vertex to its nearest neighbour, over the
/// RMS radius (the units of Candidate::affine_residual).
double affine_floor(const TriangleMesh& target);

/// 1 at no geodesic distortion, 1/e at a tenth of the diameter, 0 for a map that turns half of
/// the triangles over.
double map_confidence(const Candidate& c);

/// Mean distance between the images of two maps at the samples, relative to the target's
/// bounding-box diagonal.
double map_difference(const SpectralShape& tgt, const std::vector<int>& a,
                      const std::vector<int>& b, const std::vector<int>& samples);

}  // namespace metamorph
