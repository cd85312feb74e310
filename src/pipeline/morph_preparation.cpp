#include "pipeline/morph_preparation.h"

#include <chrono>

#include "core/parallel.h"
#include "core/stopwatch.h"
#include "pipeline/closed_preparation.h"
#include "pipeline/disk_pair.h"
#include "pipeline/genus_pipeline.h"
#include "pipeline/open_surface.h"

namespace metamorph {
namespace {

MeshCounts mesh_counts(const MeshTopology& t) { return {t.vertices, t.edges, t.faces}; }

/// Disks: corners and embeddings (one patch, pipeline/disk_pair.h), matching. Returns when the
/// scheduling (priorities) started.
SurfacePair prepare_disk(const InputMesh& source, const InputMesh& target,
                         const PreparationOptions& options, PreparedMorph& out) {
  auto& seconds = out.stats.seconds;
  if (options.stage) options.stage("embedding");
  auto t0 = SteadyClock::now();
  SurfacePair pair = embed_disk_pair(source, target, options.pairs, options.pairs_file);
  seconds.emplace_back("embed", seconds_since(t0));

  if (options.stage) options.stage("matching vertices");
  t0 = SteadyClock::now();
  relax_patch_maps(pair, options.relax_map, options.threads);
  match_patches(pair, options.threads);
  seconds.emplace_back("match", seconds_since(t0));
  return pair;
}

void record_disk_layout(const SurfacePair& pair, LayoutResult& layout) {
  const PatchPair& patch = pair.patches.front();
  layout.corners = pair.layout.features;
  layout.corners_added = pair.corners_added;
  layout.source_steiner_vertices = pair.layout.source_steiner_vertices;
  layout.target_steiner_vertices = pair.layout.target_steiner_vertices;
  layout.corners_automatic = pair.features_automatic;
  layout.source_uniform_weights =
      patch.source_embedding.weights_used != EmbeddingWeights::mean_value;
  layout.target_uniform_weights =
      patch.target_embedding.weights_used != EmbeddingWeights::mean_value;
  layout.embeddings_with_uniform_weights =
      layout.source_uniform_weights + layout.target_uniform_weights;
}

/// `pairs_given` also for a genus-g pair, which always follows the map (its base and the loops'
/// images).
CorrespondenceSummary summarize(const Correspondence& c, bool pairs_given, bool loops) {
  CorrespondenceSummary s;
  s.method = c.method;
  for (const FeatureMatch& f : c.features) {
    s.features.push_back({f.source, f.target});
    s.feature_confidence.push_back(f.confidence);
    s.feature_labels.push_back(f.label);
  }
  s.confidence = c.confidence;
  s.unsure = c.unsure;
  s.reason = c.reason;
  s.runner_up = c.runner_up_method;
  s.corners = !c.unsure || pairs_given ? "correspondence"
              : loops                  ? "boundary loops (the map is unsure)"
              : c.reflected            ? "extrinsic fit (the map is a reflection)"
                                       : "correspondence";
  s.seconds = c.seconds;
  return s;
}

/// The map's stretch both ways (source laid on target, target on source), over every patch.
/// Each patch's two directions on their own (in parallel, largest first: at 500k this measure
/// was 2.6 s of serial work), then summed in patch order as one loop would.
std::pair<MapStretch, MapStretch> map_stretch_both_ways(const SurfacePair& closed, int threads) {
  const std::size_t count = closed.patches.size();
  std::vector<MapStretch> stretch(2 * count);
  std::vector<double> sizes(2 * count);
  for (std::size_t k = 0; k < 2 * count; ++k) {
    const PatchPair& p = closed.patches[k / 2];
    sizes[k] = static_cast<double>(p.source_mesh.num_faces() + p.target_mesh.num_faces());
  }
  parallel_for_largest_first(sizes, threads, [&](std::size_t k) {
    const PatchPair& p = closed.patches[k / 2];
    if (k % 2 == 0)
      add_map_stretch(p.source_mesh, p.matching.snapped_source, p.target_mesh,
                      p.target_embedding.positions, stretch[k]);
    else
      add_map_stretch(p.target_mesh, p.target_embedding.positions, p.source_mesh,
                      p.matching.snapped_source, stretch[k]);
  });
  MapStretch source_on_target, target_on_source;
  for (std::size_t k = 0; k < 2 * count; ++k) {
    MapStretch& sum = k % 2 == 0 ? source_on_target : target_on_source;
    sum.triangles += stretch[k].triangles;
    sum.against += stretch[k].against;
    sum.aspects.insert(sum.aspects.end(), stretch[k].aspects.begin(), stretch[k].aspects.end());
  }
  return {std::move(source_on_target), std::move(target_on_source)};
}

/// `input_vertices`: the source mesh's, so the virtual caps' cones (several loops) are no
/// corners of the result. `threads`: for the map stretch (0: one per core; same result).
void record_closed_layout(const SurfacePair& closed, int input_vertices, int threads,
                          LayoutResult& layout) {
  const PatchLayout& patches = closed.layout;
  for (const VertexPair& c : patches.features)
    if (c.source < input_vertices) layout.corners.push_back(c);
  layout.corners_automatic = closed.features_automatic;
  layout.features_dropped = closed.features_dropped;
  layout.embedding_retries = closed.embedding_retries;
  const FeatureAlignmentStats& alignment = closed.alignment;
  layout.features = alignment.features;
  layout.repartitions = alignment.repartitions;
  for (int i : alignment.features_as_corners)
    layout.feature_pairs_as_corners.push_back(closed.inside_features[i]);
  for (int i : alignment.features_unaligned)
    layout.features_unaligned.push_back(closed.inside_features[i]);
  layout.patches = patches.patches;
  layout.edges = patches.edges;
  layout.source_paths = patches.source_paths;
  layout.target_paths = patches.target_paths;
  layout.source_face_patch = patches.source_face_patch;
  layout.target_face_patch = patches.target_face_patch;
  layout.source_steiner_vertices = patches.source_steiner_vertices;
  layout.target_steiner_vertices = patches.target_steiner_vertices;
  const auto [source_on_target, target_on_source] = map_stretch_both_ways(closed, threads);
  layout.source_on_target_against = source_on_target.against;
  layout.target_on_source_against = target_on_source.against;
  layout.source_on_target_aspect = median_of(source_on_target.aspects);
  layout.target_on_source_aspect = median_of(target_on_source.aspects);
  for (const PatchPair& p : closed.patches)
    layout.embeddings_with_uniform_weights +=
        (p.source_embedding.weights_used == EmbeddingWeights::uniform) +
        (p.target_embedding.weights_used == EmbeddingWeights::uniform);
}

/// Closed meshes (and several loops, capped: open_surface.h; genus g: genus_pipeline.h):
/// layout, embeddings, feature alignment and matching (closed_preparation.h), with their
/// timings and the correspondence's warning. `caps` is set for several loops.
SurfacePair prepare_closed(const InputMesh& source, const InputMesh& target,
                           const PreparationOptions& options, PreparedMorph& out,
                           std::optional<CappedPair>& caps) {
  auto& seconds = out.stats.seconds;
  if (options.stage) options.stage("patch layout and embedding");
  const auto t0 = SteadyClock::now();
  ClosedLayoutOptions layout_options;
  layout_options.pairs = options.pairs;
  layout_options.pairs_file = options.pairs_file;
  layout_options.layout_file = options.layout_file;
  layout_options.threads = options.threads;
  layout_options.relax_map = options.relax_map;
  layout_options.side_parameterization = options.side_params;
  layout_options.inside_features = options.features;
  layout_options.features_file = options.features_file;
  const bool genus = out.kind == SurfaceKind::closed_genus || out.kind == SurfaceKind::open_genus;
  SurfacePair pair;
  if (out.kind == SurfaceKind::holed) {
    OpenPair open = prepare_open_pair(source, target, options.pairs, layout_options);
    caps = std::move(open.caps);
    pair = std::move(open.closed);
  } else if (genus) {
    pair = prepare_genus_pair(source, target, layout_options);
  } else {
    pair = prepare_closed_pair(source, target, layout_options);
  }
  seconds.emplace_back("embed", pair.embed_seconds);
  seconds.emplace_back("layout", seconds_since(t0) - pair.embed_seconds);
  seconds.emplace_back("features", pair.feature_seconds);  // part of "layout"
  if (const auto& c = pair.correspondence) {
    seconds.emplace_back("correspondence", c->seconds);  // part of "features"
    out.stats.correspondence = summarize(*c, options.pairs.has_value() || genus, caps.has_value());
    // Closed meshes take an unsure map's features all the same (docs/correspondence.md), a
    // genus-g pair always follows the map (its base and the loops' images); open ones place
    // their corners by the loops alone.
    const std::string instead = options.pairs || genus ? ""
                                : caps         ? "; only the boundary loops place the corners"
                                : c->reflected ? "; the corners come from a rigid fit instead"
                                               : "";
    if (c->unsure && options.warning)
      options.warning("the automatic correspondence is unsure (" + c->reason + instead +
                      "); check it with `metamorph match`, fix it with `metamorph pick` or a "
                      "few --pairs");
  }
  return pair;
}

/// The one morph of every surface kind: priorities, the motion plan and one problem per patch
/// (make_surface_morph); several loops drop their virtual caps' patches.
void make_morph(const SurfacePair& pair, const std::optional<CappedPair>& caps,
                const InputMesh& source, const InputMesh& target, const PreparationOptions& options,
                PreparedMorph& out) {
  out.morph = make_surface_morph(pair, options.control, options.interpolation);
  LayoutResult& layout = out.stats.layout;
  if (out.kind == SurfaceKind::disk) {
    record_disk_layout(pair, layout);
    return;
  }
  // Genus g: the cut loops and the patches inside the disks can need many Steiner vertices;
  // as for holed meshes (open_surface.h), k counts the matches less them, so that m + n - k
  // of the input files bounds every frame (the core keeps that bound for the refined meshes).
  if (out.kind == SurfaceKind::closed_genus || out.kind == SurfaceKind::open_genus)
    out.morph.matched_vertices -=
        pair.layout.source_steiner_vertices + pair.layout.target_steiner_vertices;
  if (caps) {
    drop_cap_patches(out.morph, pair, *caps, source, target);
    for (int l = 0; l < caps->loops; ++l)
      layout.loop_correspondence.push_back({l, caps->target_loop_of[l]});
    layout.loops_automatic = caps->loops_automatic;
  }
  record_closed_layout(pair, source.mesh.num_vertices(), options.threads, layout);
}

void record_counts(const SurfaceMorph& morph, MorphStats& stats) {
  const TransformationStats st = morph.stats();
  stats.matched_vertices = morph.matched_vertices;
  stats.matched_edges = st.matched_edges;
  stats.vro = st.vro;
  stats.vso = st.vso;
  stats.eso_vro = st.eso_vro;
  stats.eso_first_pass = st.eso_first_pass;
  stats.eso_refine = st.eso_refine;
  stats.forced_vro = st.forced_vro;
  stats.postponed_edges = st.postponed_edges;
  stats.deferred_vro = st.deferred_vro;
  stats.operations = static_cast<long long>(morph.operation_count());
}

}  // namespace

PreparedMorph prepare_surface_morph(const InputMesh& source, const InputMesh& target,
                                    const PreparationOptions& options) {
  if (options.method == MorphMethod::overlay && options.interpolation == Interpolation::arap)
    throw UsageError(
        "--interpolation arap needs the progressive method (--method overlay moves "
        "its common mesh on straight or rigid trajectories)");
  PreparedMorph out;
  out.kind = require_same_kind(source, target);
  out.stats.surface = out.kind == SurfaceKind::disk    ? "disk"
                      : out.kind == SurfaceKind::holed ? "open"
                      : out.kind == SurfaceKind::closed_genus
                          ? "closed genus " + std::to_string(source.topology.genus)
                      : out.kind == SurfaceKind::open_genus
                          ? "open genus " + std::to_string(source.topology.genus)
                          : "closed";
  out.stats.boundary_loops = static_cast<int>(source.topology.boundary_loops.size());
  out.stats.source = mesh_counts(source.topology);
  out.stats.target = mesh_counts(target.topology);
  std::optional<CappedPair> caps;
  out.pair = out.kind == SurfaceKind::disk ? prepare_disk(source, target, options, out)
                                           : prepare_closed(source, target, options, out, caps);
  // "priorities" and "schedule" (or "overlay") count from the start of the scheduling stage.
  if (options.stage) options.stage("scheduling the transformation");
  auto t0 = SteadyClock::now();
  make_morph(out.pair, caps, source, target, options, out);
  auto& seconds = out.stats.seconds;
  seconds.emplace_back("priorities", seconds_since(t0));
  if (options.method == MorphMethod::overlay) {
    out.overlay = build_embedding_overlay(out.morph, options.threads);
    seconds.emplace_back("overlay", seconds_since(t0));
  } else {
    build_surface_transformation(out.morph, {options.check_level}, options.threads);
    seconds.emplace_back("schedule", seconds_since(t0));
    // The glides' anchors also locate every operation for the popping measure, so they are
    // computed with geomorphs off too.
    t0 = SteadyClock::now();
    out.glides = compute_geomorphs(out.morph,
                                   {.window = options.geomorph ? options.geomorph_window : 0.0,
                                    .overlays = options.overlay_glides},
                                   options.threads);
    seconds.emplace_back("geomorph", seconds_since(t0));
    if (out.morph.motion->interpolation == Interpolation::arap) {
      t0 = SteadyClock::now();
      out.trajectories = std::make_shared<const ShapeTrajectories>(out.morph);
      seconds.emplace_back("trajectories", seconds_since(t0));
    }
  }
  record_counts(out.morph, out.stats);
  out.stats.interpolation = interpolation_name(out.morph.motion->interpolation);
  out.stats.interpolation_requested = interpolation_name(options.interpolation);
  return out;
}

}  // namespace metamorph
