#pragma once
// Matching feature points within corresponding embeddings (paper section 3.2), for closed
// meshes with --features:
//   1. every feature pair must lie inside corresponding patches (no layout path touches it);
//   2. per patch, the source embedding is warped by a thin-plate spline so that each source
//      feature lands exactly on its partner's domain point (embedding/feature_warp.h);
//   3. a warp that folds (exact orientation test) repartitions the patch pair at one of its
//      features (layout/patch_split.h): the subpatches are embedded and warped again;
//   4. a feature that no repartition places becomes a corner of a rebuilt layout
//      (features_as_corners) if that keeps the others inside their patches; else it is left
//      unaligned and reported (features_unaligned): dense features in one small region can
//      leave no room for partition paths, and a folded embedding is never the answer.
// Every round ends the loop or takes one feature out of the patches (or refines a patch, at
// most twice each), so the loop ends; every patch is fold-over free after it.

#include "pipeline/patch_pipeline.h"

namespace metamorph {

/// Runs steps 1-4 on an embedded pair; leaves each patch's source embedding warped and its
/// `inside_features` set (matched first by match_patches). Records what it did in
/// `pair.alignment`.
/// \pre embed_patches(pair) ran; `options` are the ones the pair was laid out with
/// Returns the Failure, for the caller to lay out again, when a feature's two vertices lie in
/// different patches of an automatic layout that no rebuild with the feature as a corner can
/// realize (naming the features file), or an embedding after a repartition or rebuild folds
/// (as embed_patches).
/// \throw InputError naming the features file when a feature's two vertices lie in different
///        patches of a layout the user gave (--pairs, --layout).
Status align_inside_features(SurfacePair& pair, const InputMesh& source, const InputMesh& target,
                             const ClosedLayoutOptions& options);

}  // namespace metamorph
