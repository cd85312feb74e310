#pragma once
// The non-rigid refinement (nonrigid_refinement.h) used as a score: a candidate map and its
// turned twin (head to tail, one alike arm for the other) can be rated alike by every intrinsic
// score (geodesic distortion, descriptors) and by a rigid fit; deforming the source onto the
// target from each of them and reading what the deformation leaves and what it took tells them
// apart where the twin's "deformation" has to carry one part onto another (after Smooth Shells,
// Eisenberger, Laehner & Cremers 2020, whose energy of the deformed shape is what ranks its
// hypotheses; and non-rigid ICP, Amberg, Romdhani & Vetter 2007, whose stiffness term is the
// deformation's energy).

#include <vector>

#include "correspondence/nonrigid_refinement.h"
#include "correspondence/spectral_shape.h"

namespace metamorph {

/// What a refinement leaves and what it took, each in units whose meaning is stated.
struct RefinementScore {
  /// How far the deformed source lies from the target: the mass-weighted mean point-to-plane
  /// distance of each deformed source proxy vertex to the nearest target proxy vertex's tangent
  /// plane and of each target vertex to the nearest deformed source vertex's (the two averaged),
  /// in target vertex spacings (the target proxy's mean edge length).
  double residual = 0.0;
  /// How much the deformation stretched the surface: the mean |log(l / l0)| over the source
  /// proxy's edges, l0 after the similarity start, l after the deformation, weighted by l0
  /// (0.1: edges 10 % longer or shorter on average).
  double strain = 0.0;
  /// How far the deformation moved the surface: the mass-weighted RMS of the displacement after
  /// the similarity start, over the target proxy's RMS radius.
  double displacement = 0.0;
};

/// \pre refined.start and refined.deformed hold one position per source proxy vertex
RefinementScore refinement_score(const SpectralShape& source, const SpectralShape& target,
                                 const RefinedMap& refined);

/// Which of the scores decides among near-tied contenders (refined_choice.h):
/// `fit_then_strain`: the smaller residual, except that contenders whose deformed source lies on
/// the target (residual below RefinedChoiceOptions::fitted) come first and among them the smaller
/// strain wins: where both deformations reach the target (a deformed copy), what they took to get
/// there tells a map from its twin; where neither does (two different animals), how near they got.
enum class RefinedMeasure { fit_then_strain, residual, strain, displacement };

/// The value of `measure` in `score` (fit_then_strain: the residual).
double measured(const RefinementScore& score, RefinedMeasure measure);

/// Whether `a` is a better refinement than `b` by options.measure.
struct RefinedChoiceOptions;
bool better_refinement(const RefinementScore& a, const RefinementScore& b,
                       const RefinedChoiceOptions& options);

/// Whether `a` is better than `b` by more than options.margin (relative, in the measure that
/// decides between them): what it takes to overrule the ranking.
bool clearly_better(const RefinementScore& a, const RefinementScore& b,
                    const RefinedChoiceOptions& options);

struct RefinedChoiceOptions {
  RefinedMeasure measure = RefinedMeasure::fit_then_strain;
  /// The deformed source lies on the target when its residual is below this many vertex
  /// spacings: 0.03-0.07 measured on deformed copies of one shape (bent, jointed, remeshed
  /// blobby), 0.22-0.54 on pairs of different animals and on busts (docs/correspondence.md,
  /// "Near-ties decided by the refinement").
  double fitted = 0.1;
  /// The refinement overrules the ranking's best only when it scores better by more than this
  /// fraction: two right maps of one pair differ by up to 6 % in strain (blobby1 bent) and 1 %
  /// in residual (max-planck -> venus), the twins that were told apart by 13-30 %.
  double margin = 0.1;
  /// At most this many near-tied, mutually different candidates are refined (the best included):
  /// each costs one refinement (~0.04 s CPU on the ~2500-vertex proxies).
  int contenders = 3;
  /// Two candidates are one map when their images at the extremity samples lie closer than this
  /// (mean, over the target's diagonal; as the runner-up's test): refining both says nothing.
  double different = 0.1;
};

}  // namespace metamorph
