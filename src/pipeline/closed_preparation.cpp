#include "pipeline/closed_preparation.h"

#include <chrono>
#include <optional>

#include "core/errors.h"
#include "core/outcome.h"
#include "core/stopwatch.h"
#include "pipeline/feature_alignment.h"

namespace metamorph {

namespace {

/// One attempt: layout, embeddings, feature alignment (with --features or the automatic
/// samples) and matching; the Failure of the layout or of an embedding.
Outcome<SurfacePair> attempt_closed_pair(const InputMesh& source, const InputMesh& target,
                                         const ClosedLayoutOptions& options,
                                         const ClosedLayoutOptions& attempt,
                                         const std::optional<Correspondence>& correspondence) {
  Outcome<SurfacePair> laid_out = layout_closed_pair(source, target, attempt, correspondence);
  if (!laid_out.ok()) return laid_out;
  SurfacePair& pair = *laid_out;
  const auto start = std::chrono::steady_clock::now();
  if (Status failed = embed_patches(pair, options.threads)) return std::move(*failed);
  ClosedLayoutOptions aligned = attempt;  // --features, or the automatic samples
  aligned.inside_features = pair.inside_features;
  aligned.inside_features_optional = options.inside_features.empty();
  if (!aligned.inside_features.empty()) {
    // A rebuilt layout (features made corners) has its own lists: keep what was decided.
    std::optional<Correspondence> decided = std::move(pair.correspondence);
    if (Status failed = align_inside_features(pair, source, target, aligned))
      return std::move(*failed);
    pair.correspondence = std::move(decided);
    pair.inside_features = aligned.inside_features;
  }
  relax_patch_maps(pair, options.relax_map, options.threads);
  match_patches(pair, options.threads);
  pair.embed_seconds = seconds_since(start);
  return laid_out;
}

}  // namespace

Outcome<SurfacePair> try_closed_pair(const InputMesh& source, const InputMesh& target,
                                     const ClosedLayoutOptions& options) {
  ClosedLayoutOptions attempt = options;
  // The correspondence is decided once: a retry changes how features are chosen, not the map.
  const std::optional<Correspondence> correspondence =
      closed_pair_correspondence(source, target, options);
  const bool seeded = options.pairs && options.pairs->size() < 4;
  // Automatic features that no layout or embedding takes are chosen again with more
  // extremity samples (a different set), up to kRetries times; the user's pairs or layout
  // are not changed.
  const bool may_retry = !(options.pairs && !seeded) && !options.layout_file;
  constexpr int kRetries = 3;
  for (int retry = 0;; ++retry) {
    Outcome<SurfacePair> pair =
        attempt_closed_pair(source, target, options, attempt, correspondence);
    if (pair.ok()) pair->embedding_retries = retry;
    if (pair.ok() || !may_retry || retry == kRetries) return pair;
    // Seeds keep the intrinsic stage; automatic features fall back to the extrinsic choice
    // with more extremity samples (a different set).
    if (!seeded) attempt.intrinsic = false;
    attempt.dense_features = false;
    attempt.features.extremity_samples += 6;
  }
}

SurfacePair prepare_closed_pair(const InputMesh& source, const InputMesh& target,
                                const ClosedLayoutOptions& options) {
  return try_closed_pair(source, target, options).take();
}

}  // namespace metamorph
