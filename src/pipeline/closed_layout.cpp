#include "pipeline/closed_layout.h"

#include <algorithm>
#include <chrono>

#include "core/errors.h"
#include "core/stopwatch.h"
#include "io/layout_files.h"
#include "layout/feature_selection.h"
#include "mesh/mesh_topology.h"

namespace metamorph {
namespace {

/// A --features pair must not use a vertex of a layout corner (read_vertex_pairs already
/// refuses a vertex used twice within the file).
void check_inside_features(const std::vector<VertexPair>& corners,
                           const ClosedLayoutOptions& options) {
  for (std::size_t i = 0; i < options.inside_features.size(); ++i) {
    const VertexPair& f = options.inside_features[i];
    for (const VertexPair& c : corners)
      if (c.source == f.source || c.target == f.target)
        throw InputError(options.features_file,
                         describe_pair(static_cast<int>(i), f) +
                             " uses a vertex of the layout pair (" + std::to_string(c.source) +
                             " " + std::to_string(c.target) +
                             "); a feature is either a layout corner or inside a patch");
  }
}

/// \throw InputError for meshes of opposite orientation (before anything costly runs).
void require_same_orientation(const InputMesh& source, const InputMesh& target) {
  if ((signed_volume(source.mesh) > 0) != (signed_volume(target.mesh) > 0))
    throw InputError(target.file, "is oriented inside out relative to the source " +
                                      source.file.string() +
                                      " (the faces of one mesh face inwards)");
}

}  // namespace

std::optional<Correspondence> closed_pair_correspondence(const InputMesh& source,
                                                         const InputMesh& target,
                                                         const ClosedLayoutOptions& options) {
  require_same_orientation(source, target);
  const bool given = options.pairs && options.pairs->size() >= 4;
  if (given || !(options.intrinsic || options.pairs)) return std::nullopt;
  CorrespondenceOptions c = options.correspondence;
  if (options.pairs) c.seeds = *options.pairs, c.seeds_file = options.pairs_file;
  c.threads = options.threads;
  return find_correspondence(source.mesh, target.mesh, c);
}

Outcome<SurfacePair> layout_closed_pair(const InputMesh& source, const InputMesh& target,
                                        const ClosedLayoutOptions& options) {
  return layout_closed_pair(source, target, options,
                            closed_pair_correspondence(source, target, options));
}

namespace {

/// Up to `count` of the map's samples (most spread first) as corners: those sharing no vertex
/// with a corner.
void add_spread_samples(const Correspondence& correspondence, int count,
                        std::vector<VertexPair>& corners) {
  for (const FeatureMatch& s : correspondence.samples) {
    if (count == 0) return;
    if (std::any_of(corners.begin(), corners.end(), [&](const VertexPair& c) {
          return c.source == s.source || c.target == s.target;
        }))
      continue;
    corners.push_back({s.source, s.target});
    --count;
  }
}

/// The layout corners: four or more given pairs; else the map's features (unless it is
/// reflected and no seeds were given), topped up by the extrinsic choice.
std::vector<VertexPair> corner_pairs(const InputMesh& source, const InputMesh& target,
                                     const ClosedLayoutOptions& options, bool given,
                                     const std::optional<Correspondence>& correspondence,
                                     const std::optional<ExtrinsicFit>& fit) {
  if (given) return *options.pairs;
  std::vector<VertexPair> features;
  // Unsure or not, the map's features are the corners: among maps that score alike the stage
  // has already used what tells them apart (descriptors, rigid overlap), and the whole-shape
  // rigid fit it replaced was worse as a fallback on every measured case (docs/correspondence.md:
  // the remeshed near-symmetric blobby 0.42 -> 0.02, pig -> triceratops 0.147 -> 0.120). An
  // unsure map is only not followed inside the patches (below). A reflected one (nothing
  // orientation-preserving fits) gives way to the rigid fit.
  // A very large pair needs more corners than the map may give (one per 80k vertices: patches
  // of ~60k unknowns instead of ~125k, half the embedding time at 500k).
  FeatureSelectionOptions f = options.features;
  const int size_rule =
      min_features_for_size(std::max(source.mesh.num_vertices(), target.mesh.num_vertices()));
  f.min_features = std::max(f.min_features, size_rule);
  if (correspondence && (!correspondence->reflected || options.pairs)) {
    features = feature_pairs(*correspondence);
    // The tips cluster at the shape's extremities: on the generated 500k pair 7 tips left
    // patches of 267k and 190k unknowns, whose solves (growing faster than their size) and
    // re-solves after the feature alignment's rebuilds took 109 s of CPU. On a pair that large
    // (size rule above 4) a map the stage is sure of also gives the size rule's count of its
    // evenly spread samples (geodesic farthest points away from the tips) as corners: largest
    // patch 117k, 59 s (docs/benchmarks.md, "500k").
    if (size_rule > 4 && !correspondence->unsure)
      add_spread_samples(*correspondence, size_rule, features);
  }
  if (features.size() >= static_cast<std::size_t>(f.min_features)) return features;
  // Too few features agree (or the intrinsic stage is off): the extrinsic choice tops up.
  const std::vector<VertexPair> extrinsic = fit ? choose_features(source.mesh, target.mesh, *fit, f)
                                                : choose_features(source.mesh, target.mesh, f);
  for (const VertexPair& p : extrinsic) {
    if (features.size() >= static_cast<std::size_t>(f.min_features)) break;
    if (std::none_of(features.begin(), features.end(), [&](const VertexPair& q) {
          return q.source == p.source || q.target == p.target;
        }))
      features.push_back(p);
  }
  return features;
}

/// The pairs to keep inside the patches: --features, or (none given) the samples of a map the
/// stage is sure of that are not corners.
std::vector<VertexPair> inside_pairs(const ClosedLayoutOptions& options,
                                     const std::optional<Correspondence>& correspondence,
                                     const std::vector<VertexPair>& corners) {
  std::vector<VertexPair> inside = options.inside_features;
  if (!correspondence || correspondence->unsure || !inside.empty() || !options.dense_features)
    return inside;
  auto shares_a_vertex = [](const std::vector<VertexPair>& pairs, const FeatureMatch& f) {
    return std::any_of(pairs.begin(), pairs.end(), [&](const VertexPair& c) {
      return c.source == f.source || c.target == f.target;
    });
  };
  for (const FeatureMatch& f : correspondence->samples)
    if (!shares_a_vertex(corners, f) && !shares_a_vertex(inside, f))
      inside.push_back({f.source, f.target});
  return inside;
}

/// The layout of `features` into `out`; while none exists, automatic features (more than four)
/// give up the least prominent one.
Outcome<SurfacePair> lay_out_corners(const InputMesh& source, const InputMesh& target,
                                     const ClosedLayoutOptions& options, bool given,
                                     std::vector<VertexPair> features,
                                     const PatchLayoutOptions& layout_options, SurfacePair out) {
  for (;;) {
    TriangleMesh sm = source.mesh, tm = target.mesh;
    Outcome<PatchLayout> layout =
        try_patch_layout({&sm, source.file}, {&tm, target.file}, features, layout_options);
    if (layout.ok()) {
      out.layout = std::move(*layout);
      out.source = refined_input(source, std::move(sm), out.layout.source_steiner_vertices);
      out.target = refined_input(target, std::move(tm), out.layout.target_steiner_vertices);
      return out;
    }
    const Failure& failed = layout.failure();
    if (given && !options.inside_features.empty())
      return Failure{failed.file, failed.problem +
                                      " (no path may pass through a --features vertex; "
                                      "features right beside a pair can leave no room: move "
                                      "them or drop that pair)"};
    if (given || features.size() <= 4) return failed;
    features.pop_back();
    ++out.features_dropped;
  }
}

}  // namespace

Outcome<SurfacePair> layout_closed_pair(const InputMesh& source, const InputMesh& target,
                                        const ClosedLayoutOptions& options,
                                        std::optional<Correspondence> correspondence) {
  require_same_orientation(source, target);
  const auto start = std::chrono::steady_clock::now();
  // Four or more pairs are the corners; fewer seed the automatic stage.
  const bool given = options.pairs && options.pairs->size() >= 4;
  // A retry without the intrinsic stage (automatic features only) still reuses its rigid fit.
  // (moved out: the pair keeps the correspondence for the report, not a copy of every vertex).
  std::optional<ExtrinsicFit> fit;
  if (correspondence) fit = std::move(correspondence->extrinsic_fit);
  if (given || !(options.intrinsic || options.pairs)) correspondence.reset();
  std::vector<VertexPair> features =
      corner_pairs(source, target, options, given, correspondence, fit);
  std::vector<VertexPair> inside = inside_pairs(options, correspondence, features);
  PatchLayoutOptions layout_options;
  for (const VertexPair& f : inside) {
    layout_options.avoid_source.push_back(f.source);
    layout_options.avoid_target.push_back(f.target);
  }
  const auto& avoid_source = layout_options.avoid_source;
  const auto& avoid_target = layout_options.avoid_target;
  if (!given)  // an automatic corner may not take a vertex the user wants inside
    std::erase_if(features, [&](const VertexPair& c) {
      return std::count(avoid_source.begin(), avoid_source.end(), c.source) ||
             std::count(avoid_target.begin(), avoid_target.end(), c.target);
    });
  check_inside_features(features, options);
  layout_options.pairs_file = options.pairs_file;
  layout_options.seed_paths = options.seed_paths;
  layout_options.threads = options.threads;
  if (options.layout_file) {
    layout_options.required_file = *options.layout_file;
    layout_options.required_patches =
        read_layout_triangles(*options.layout_file, static_cast<int>(features.size()));
  }
  SurfacePair out;
  // The stage ran before (once per pair): its own time counts here.
  out.feature_seconds = seconds_since(start) + (correspondence ? correspondence->seconds : 0.0);
  out.features_automatic = !given;
  out.side_parameterization = options.side_parameterization;
  out.correspondence = std::move(correspondence);
  out.inside_features = std::move(inside);
  out.unrefined_source = source.mesh;
  out.unrefined_target = target.mesh;
  return lay_out_corners(source, target, options, given, std::move(features), layout_options,
                         std::move(out));
}

}  // namespace metamorph
