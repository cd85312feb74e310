#include "pipeline/morph_report.h"

namespace metamorph {
namespace {

nlohmann::json counts_json(const MeshCounts& c) {
  return {{"vertices", c.vertices}, {"edges", c.edges}, {"faces", c.faces}};
}

nlohmann::json pairs_json(const std::vector<VertexPair>& pairs) {
  nlohmann::json list = nlohmann::json::array();
  for (const VertexPair& p : pairs) list.push_back({p.source, p.target});
  return list;
}

nlohmann::json correspondence_json(const CorrespondenceSummary& c) {
  nlohmann::json features = nlohmann::json::array();
  for (std::size_t i = 0; i < c.features.size(); ++i)
    features.push_back({{"source", c.features[i].source},
                        {"target", c.features[i].target},
                        {"confidence", c.feature_confidence[i]},
                        {"label", c.feature_labels[i]}});
  return {{"method", c.method},  {"features", features}, {"confidence", c.confidence},
          {"unsure", c.unsure},  {"reason", c.reason},   {"runner_up", c.runner_up},
          {"corners", c.corners}};
}

void add_layout(const std::string& surface, const LayoutResult& layout, nlohmann::json& out) {
  out["corners"] = pairs_json(layout.corners);
  out["corners_automatic"] = layout.corners_automatic;
  out["steiner_vertices"] = {{"source", layout.source_steiner_vertices},
                             {"target", layout.target_steiner_vertices}};
  if (surface == "disk") {
    out["corners_added"] = layout.corners_added;
    out["embedding_weights"] = {layout.source_uniform_weights ? "uniform" : "mean_value",
                                layout.target_uniform_weights ? "uniform" : "mean_value"};
    return;
  }
  out["features_dropped"] = layout.features_dropped;
  out["embedding_retries"] = layout.embedding_retries;
  out["features"] = layout.features;
  out["repartitions"] = layout.repartitions;
  out["features_as_corners"] = layout.feature_pairs_as_corners.size();
  out["feature_pairs_as_corners"] = pairs_json(layout.feature_pairs_as_corners);
  out["features_unaligned"] = pairs_json(layout.features_unaligned);
  out["patches"] = layout.patches.size();
  out["layout_edges"] = layout.edges.size();
  out["embeddings_with_uniform_weights"] = layout.embeddings_with_uniform_weights;
  out["map_stretch"] = {{"source_on_target_against", layout.source_on_target_against},
                        {"source_on_target_median_aspect", layout.source_on_target_aspect},
                        {"target_on_source_against", layout.target_on_source_against},
                        {"target_on_source_median_aspect", layout.target_on_source_aspect}};
  if (surface == "open") {
    nlohmann::json loops = nlohmann::json::array();
    for (const auto& l : layout.loop_correspondence) loops.push_back({l[0], l[1]});
    out["loop_correspondence"] = loops;
    out["loops_automatic"] = layout.loops_automatic;
  }
}

}  // namespace

nlohmann::json morph_stats_json(const MorphStats& stats) {
  nlohmann::json out;
  if (stats.correspondence) out["correspondence"] = correspondence_json(*stats.correspondence);
  out["source"] = counts_json(stats.source);
  out["target"] = counts_json(stats.target);
  out["surface"] = stats.surface;
  out["boundary_loops"] = stats.boundary_loops;
  out["matched_vertices"] = stats.matched_vertices;
  out["matched_edges"] = stats.matched_edges;
  out["vro"] = stats.vro;
  out["vso"] = stats.vso;
  out["eso_vro"] = stats.eso_vro;
  out["eso_first_pass"] = stats.eso_first_pass;
  out["eso_refine"] = stats.eso_refine;
  out["forced_vro"] = stats.forced_vro;
  out["postponed_edges"] = stats.postponed_edges;
  out["deferred_vro"] = stats.deferred_vro;
  out["operations"] = stats.operations;
  add_layout(stats.surface, stats.layout, out);
  out["interpolation"] = stats.interpolation;
  out["interpolation_requested"] = stats.interpolation_requested;
  return out;
}

}  // namespace metamorph
