#pragma once
// A deformation-aware refinement of a chosen map: the source proxy, moved by the
// orientation-preserving similarity that best takes it onto the map's images, is deformed onto
// the target proxy by a smooth displacement field, and the refined map is where each deformed
// vertex lands. After the deformation step of Smooth Shells (Eisenberger, Laehner & Cremers,
// CVPR 2020) and non-rigid ICP (Amberg, Romdhani & Vetter 2007): the displacement is a sum of
// the source's lowest Laplace-Beltrami eigenfunctions (coarse to fine: a few first, so the body
// aligns before the limbs), each penalized by its Dirichlet energy; the data term pulls every
// source vertex to its nearest target vertex that faces the same way, and every target vertex
// pulls its nearest such source vertex (so limbs reach the feet instead of shrinking into the
// body). A spectral map fixes which part goes where; this step fixes where inside the part, where
// the two shapes differ in proportion (a cow's and a horse's legs, a pig's snout and a
// triceratops' beak).
#include <limits>
#include <vector>

#include "correspondence/spectral_shape.h"

namespace metamorph {

struct NonrigidOptions {
  /// Eigenfunctions of the displacement field, stage by stage (coarse to fine); the last is at
  /// most the basis size.
  std::vector<int> levels = {6, 10, 20, 30, 45, 60};
  int rounds = 3;  ///< ICP rounds per stage (nearest points, then one least-squares solve)
  /// Dirichlet energy weight: eigenfunction k of a stage of K functions costs
  /// stiffness * lambda_k / lambda_K per unit of squared displacement, against a data term of
  /// about 1 per unit (mass-weighted mean squared distance, both directions). Small: the
  /// eigenfunction cut-off already keeps the field smooth; the weight damps the top of each band.
  double stiffness = 0.1;
  /// Two vertices face the same way when their normals make less than this angle's cosine
  /// (0.3: about 73 degrees), so the front of a thin leg is not pulled onto its back.
  double facing = 0.3;
  int neighbours = 8;  ///< nearest vertices searched for one that faces the same way
  /// The rounds pull this many evenly drawn vertices of each proxy (as ZoomOut's sampled
  /// variant: a thousand points pin a 60-function field); the final map is for every vertex.
  int samples = 1000;
  /// The landmarks (pairs the stage has decided: the user's seeds, the matched extremities)
  /// together weigh this many times one direction's data term, as the landmark term of Amberg
  /// et al.'s non-rigid ICP. 1: the few tips weigh as much as the whole surface's nearest
  /// points, so a tail that has come near the tail it was matched to is pulled onto it instead of
  /// sliding onto the leg next to it, and the smooth field carries the rest of the part along.
  double landmark_weight = 1.0;
  /// The landmarks pull from the stage of this many eigenfunctions on: the coarse stages place
  /// the parts by the surfaces alone (a tip assignment can swap two hooves that the surfaces put
  /// right), the fine stages bring each tip onto its partner.
  int landmark_level = 30;
};

/// A pair of proxy vertices the deformation brings together, in the rounds that start with the
/// deformed source vertex within `reach` of the target vertex (Euclidean, target units) and
/// nearer to it than to any of the `rivals` (other target vertices): a matched tip pulls only
/// once the deformation agrees which part it is on, not when it has put a hoof on the other hoof
/// of the pair (the user's own pairs: always).
struct Landmark {
  int source = 0, target = 0;
  double reach = std::numeric_limits<double>::infinity();
  std::vector<int> rivals;
};

/// Per source proxy vertex the target proxy vertex it lands on: `map` after every stage,
/// `unpulled` before the first stage the landmarks pull in (where the surfaces alone put it:
/// what a test of the map's parts must read, the landmarks bring their tips onto tips by
/// construction).
struct RefinedMap {
  std::vector<int> map, unpulled;
  /// The source proxy's vertices after the similarity start and after the last stage: what a
  /// score of the deformation reads (refinement_score.h).
  std::vector<Vec3> start, deformed;
};

/// The refined map. `landmarks` pull as options.landmark_weight says; may be empty.
/// \pre map has one target proxy vertex per source proxy vertex; both spectra hold at least
///      options.levels.back() eigenfunctions (fewer: the basis size is used); every landmark's
///      vertices are vertices of the proxies
RefinedMap refine_nonrigid(const SpectralShape& source, const SpectralShape& target,
                           const std::vector<int>& map, const std::vector<Landmark>& landmarks = {},
                           const NonrigidOptions& options = {});

}  // namespace metamorph
