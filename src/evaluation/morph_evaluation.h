#pragma once
// `metamorph eval DIR`: the quality of a morph, measured from its frame files (and morph.morph
// for which vertex is which): per frame the volume and area against the straight blend of the
// two ends, the conformal distortion against the rest shape (evaluation/rest_shapes.h), the
// self-intersecting triangle pairs, the smallest and 1st-percentile angles, and the step of the
// surface from the previous frame. docs/evaluation.md says what each number means.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "evaluation/angle_statistics.h"
#include "evaluation/conformal_distortion.h"
#include "evaluation/intersection_census.h"
#include "evaluation/rest_shapes.h"
#include "evaluation/self_intersections.h"
#include "evaluation/shape_measures.h"

namespace metamorph {

struct EvaluationOptions {
  int threads = 0;  ///< 0: one per core (the results do not depend on it)
  /// Keep every intersecting pair's face indices (the JSON's per-frame "intersecting_faces",
  /// for rendering them); else only their counts and census are kept.
  bool keep_face_pairs = false;
};

struct FrameEvaluation {
  double t = 0.0;
  std::filesystem::path file;
  int vertices = 0;
  int faces = 0;
  ShapeMeasures shape;
  std::optional<double> volume_blend;  ///< (1 - t) V(0) + t V(1); closed ends only
  double area_blend = 0.0;
  std::optional<DistortionStatistics> distortion;  ///< none without rest shapes
  SelfIntersections intersections;
  std::optional<IntersectionCensus> census;  ///< what kind they are; none without rest shapes
  AngleStatistics angles;
  /// Largest distance between this frame's surface and the previous one's, relative to the
  /// diagonal (evaluation/surface_step.h); 0 for the first frame.
  double step = 0.0;
};

struct MorphEvaluation {
  std::filesystem::path dir;
  RestSource rest = RestSource::none;
  bool ends_present = false;     ///< frames at t = 0 and t = 1 (the blends need them)
  double diagonal = 0.0;         ///< larger bounding-box diagonal of the first and last frame
  bool face_pairs_kept = false;  ///< EvaluationOptions::keep_face_pairs
  std::vector<FrameEvaluation> frames;  ///< in increasing t
};

/// \throw InputError naming the folder or the file that is wrong (frame_folder.h,
///        rest_shapes.h, unreadable frames)
MorphEvaluation evaluate_morph_folder(const std::filesystem::path& dir,
                                      const EvaluationOptions& options = {});

}  // namespace metamorph
