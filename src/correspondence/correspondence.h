#pragma once
// The automatic correspondence between two meshes of the same kind of object (two quadrupeds,
// two heads, two busts), in any position, orientation, scale and pose:
//   1. a proxy of each mesh (mesh_proxy.h) with its Laplace-Beltrami basis, wave kernel
//      signatures and geodesic extremities (spectral_shape.h);
//   2. candidate maps (candidate_maps.h): a functional map from descriptor preservation,
//      Laplacian commutativity and orientation preservation (functional_map.h,
//      orientation_operator.h); the best rigid starts of the extrinsic fit
//      (layout/feature_selection.h); functional maps seeded by the two best tip assignments
//      (tip_matching.h); each refined by ZoomOut (zoomout.h) into a point-to-point map; and
//      the rigid starts brought on by affine ICP (affine_alignment.h) where the target is then
//      an affine image of the source (a stretched copy, which ZoomOut does not follow);
//   3. the candidates that turn triangles over are reflections and never chosen
//      (map_orientation.h); of the others the one whose geodesic distances agree best wins,
//      the extrinsic fit breaking near-ties; the runner-up (a different map) is kept;
//   4. the winner's map is refined by deforming the source onto the target
//      (nonrigid_refinement.h); its tips become the feature pairs, its dense map is carried to
//      the full meshes, and its farthest-point samples are offered as inside features.
// 1-3 seed pairs (--pairs) become landmark descriptors and fixed features.

#include <filesystem>
#include <string>
#include <vector>

#include "correspondence/bilateral_cues.h"
#include "correspondence/nonrigid_refinement.h"
#include "correspondence/refinement_score.h"
#include "correspondence/spectral_shape.h"
#include "correspondence/start_screen_options.h"
#include "correspondence/symmetric_alignment.h"
#include "correspondence/tip_matching.h"
#include "correspondence/zoomout.h"
#include "embedding/disk_corners.h"
#include "layout/feature_selection.h"
#include "mesh/triangle_mesh.h"

namespace metamorph {

struct CorrespondenceOptions {
  SpectralShapeOptions shape;
  int initial_basis = 20;    ///< eigenfunctions of the first functional map
  int extrinsic_starts = 2;  ///< best rigid alignments (of 24) refined as candidates
  /// More rigid starts: of all 24, up to this many whose nearest-point maps on the proxies
  /// distort the geodesic distances less than those of every one of the `extrinsic_starts`
  /// (start_screen.h: seen through ZoomOut's first steps), refined as candidates too. The extrinsic
  /// residual alone prefers the wrong pose when the shapes differ in proportion (a camel's raised
  /// neck fits a cow's back).
  int intrinsic_starts = 2;
  /// Use the shapes' planes of mirror symmetry (symmetry_plane.h): when both have one, the best
  /// `symmetric_starts` plane-preserving alignments (symmetric_alignment.h) become candidates and
  /// every map keeps the distance to the plane (`symmetry_weight`). Off by default: measured
  /// neutral on ground truth and on the shared pairs no better (pig -> triceratops worse), for
  /// about 0.1 s more CPU (docs/correspondence.md, "Mirror symmetry").
  bool symmetry = false;
  int symmetric_starts = 2;
  SymmetricAlignmentOptions symmetric;
  /// When both shapes are mirror symmetric, every map keeps the distance to the symmetry plane
  /// (profile onto profile, flank onto flank): it is added to the spectral embedding of the
  /// nearest-neighbour searches, weighing like this many eigenfunctions (0: not used).
  double symmetry_weight = 4.0;
  /// Paired parts of two mirror-symmetric shapes (bilateral_cues.h: the flattest distinct mirror
  /// pair of patches, and which way the surface in front of them reaches farther): a rigid start
  /// that puts them on each other, and among maps within 20 % of the lowest distortion the one
  /// that keeps the patches on the patches first. Off by default: measured against a corrected
  /// max-planck -> venus reference it makes the map worse (docs/correspondence.md, "Bilateral
  /// cues"): the flattest patches are not the same part on two heads.
  bool bilateral = false;
  BilateralCueOptions cues;
  /// The cue start's aligned coordinates weigh like this many eigenfunctions in its ZoomOut
  /// (anchored_candidate): without them ZoomOut turns it back into the elongations' pose.
  double cue_weight = 4.0;
  ZoomOutOptions zoomout;
  /// The candidates' ZoomOut in two stages (zoomout.h, ZoomOutStaging; off by default:
  /// docs/correspondence.md, "Staged ZoomOut").
  ZoomOutStaging staged;
  StartScreenOptions screen;  ///< how the rigid starts are screened (start_screen.h)
  /// Deform the source onto the target from the chosen map and take where it lands
  /// (nonrigid_refinement.h): the map then follows differences in proportion inside each part.
  bool refine = true;
  NonrigidOptions nonrigid;
  /// The winner's matched tips pull the refinement too (the user's seeds always do): tips land
  /// on tips on pairs of different animals (16 cross pairs: 14 -> 15 with landmark median <=
  /// 0.05), but on copies of one shape the target's tip is only as exact as the extremity
  /// detection (a maximum of the average geodesic distance, flat on a head) and the pull drags
  /// the map there (remeshed Venus: dense max 0.036 -> 0.105). Off (docs/correspondence.md,
  /// "Round 5").
  bool tip_landmarks = false;
  /// Among the valid candidates whose distortion is within the ranking's noise of the lowest
  /// and that are different maps (a map and its turned twin), the one whose non-rigid refinement
  /// leaves the smaller score wins (refined_choice.h; with refine, no seeds, not an affine copy).
  bool refined_choice = false;
  RefinedChoiceOptions refined;
  /// Benchmarks (with report_candidates): refine every valid candidate and report its scores.
  bool score_every_refinement = false;
  TipMatchingOptions tips;
  std::vector<VertexPair> seeds;     ///< 1-3 user pairs (full mesh vertices)
  std::filesystem::path seeds_file;  ///< named in the error when the seeds contradict
  int threads = 0;                   ///< the two meshes are prepared in parallel (0: per core)
  bool report_candidates = false;    ///< keep every candidate's scores and map (benchmarks)
};

struct FeatureMatch {
  int source = -1, target = -1;  ///< full mesh vertices
  double confidence = 0.0;       ///< in [0, 1]
  std::string label;             ///< "extremity 3", "your pair 1", "dense map sample 2"
};

struct Correspondence {
  std::string method;
  std::vector<FeatureMatch> features;  ///< most prominent first
  std::vector<int> dense;              ///< per full source vertex: the target vertex it maps to
  /// Evenly spread source points (geodesic farthest-point samples away from the features) and
  /// their dense images: inside features that make a morph follow the dense map.
  std::vector<FeatureMatch> samples;
  double confidence = 0.0;       ///< in [0, 1]
  std::string runner_up_method;  ///< the second-best candidate ("" when none)
  std::vector<int> runner_up;    ///< its dense map (empty when none)
  double runner_up_confidence = 0.0;
  bool unsure = false;
  std::string reason;  ///< why unsure
  /// Every candidate map turns the surface over (unsure too): its features are no guide.
  bool reflected = false;
  /// The best of the 24 rigid starts with its affine refinement, on the full meshes: what
  /// choose_features would fit again (corners from the fit when unsure, layout retries).
  ExtrinsicFit extrinsic_fit;
  double seconds = 0.0;
  /// Every candidate, in the order made, when options.report_candidates.
  struct CandidateReport {
    std::string method;
    double flipped = 0, distortion = 0, descriptor_error = 0, rigid_residual = 0;
    double affine_residual = 0;
    double cue_error = -1;
    /// Its refinement's scores (refinement_score.h), when it was refined; else negative.
    double refined_residual = -1, refined_strain = -1, refined_displacement = -1;
    std::vector<int> dense;          ///< per full source vertex (nearest proxy vertex's image)
    std::vector<int> refined_dense;  ///< the same of its refinement, when it was refined
    /// Staged ZoomOut (options.staged): its distortion after the first stage (negative: not
    /// staged) and the eigenfunctions of its final functional map.
    double stage_distortion = -1;
    int basis = 0;
  };
  std::vector<CandidateReport> candidates;
  bool source_symmetric = false, target_symmetric = false;
  double source_symmetry_residual = 1.0, target_symmetry_residual = 1.0;
  bool cues = false;  ///< both shapes had bilateral cues (they constrained the choice)
  BilateralCues source_cues, target_cues;
};

/// \pre both meshes valid, connected, of the same kind, at least 100 vertices
/// \throw InputError naming options.seeds_file when the seeds contradict each
///        other or ask for a reflected map
Correspondence find_correspondence(const TriangleMesh& source, const TriangleMesh& target,
                                   const CorrespondenceOptions& options = {});

/// The features as layout pairs (distinct vertices on both sides).
std::vector<VertexPair> feature_pairs(const Correspondence& correspondence);

/// The same source features sent by the runner-up map (the alternative `metamorph pick` offers:
/// the mirrored map, the head turned round), distinct vertices on both sides; empty when there
/// is no runner-up.
std::vector<VertexPair> runner_up_pairs(const Correspondence& correspondence);

}  // namespace metamorph
