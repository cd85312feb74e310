#include "priority/operation_stamps.h"

#include <algorithm>
#include <future>

#include "mesh/mesh_topology.h"
#include "priority/priority_calculation.h"
#include "transform/morph_problem.h"

namespace metamorph {
namespace {

std::vector<int> all_ids(std::size_t n) {
  std::vector<int> ids(n);
  for (std::size_t i = 0; i < n; ++i) ids[i] = static_cast<int>(i);
  return ids;
}

}  // namespace

OperationStamps stamp_operations(const TriangleMesh& sm, const TriangleMesh& tm,
                                 const std::vector<int>& source_to_target,
                                 const std::vector<int>& target_to_source,
                                 const PriorityControl& control) {
  auto stamp = [](double s) { return std::max(kEarliestStamp, s); };
  OperationStamps out;

  // Vertices: source ascending (VRO order), target descending (VSO order); only unmatched
  // vertices are removed or inserted.
  auto stamp_unmatched = [&](const TriangleMesh& mesh, const std::vector<int>& partner,
                             bool ascending, const PriorityCurve& curve, double unset) {
    std::vector<double> stamps(mesh.num_vertices(), unset);
    std::vector<int> ids;
    for (int v = 0; v < mesh.num_vertices(); ++v)
      if (partner[v] < 0) ids.push_back(v);
    const std::vector<double> priority =
        normalized_priorities(vertex_feature_measure(mesh), ids, ascending);
    for (std::size_t i = 0; i < ids.size(); ++i) stamps[ids[i]] = stamp(curve(priority[i]));
    return stamps;
  };
  // The source half and the target half are independent: the source on a second thread (the
  // future rethrows its exceptions, and waits in its destructor if the target half throws).
  std::future<void> source_half = std::async(std::launch::async, [&] {
    out.removal = stamp_unmatched(sm, source_to_target, true, control.source_vertices, kNever);
    // Edges: source ascending (dissolve order), target descending (creation order).
    const std::vector<std::array<int, 2>> source_edges = unique_edges(sm);
    const std::vector<double> se_priority = normalized_priorities(
        edge_feature_measure(sm, source_edges), all_ids(source_edges.size()), true);
    out.source_dissolve = EdgeTable(source_edges.size());
    for (std::size_t e = 0; e < source_edges.size(); ++e)
      out.source_dissolve.set(source_edges[e][0], source_edges[e][1],
                              control.source_edges(se_priority[e]));
  });
  out.insertion = stamp_unmatched(tm, target_to_source, false, control.target_vertices, 0.0);

  out.target_edges = unique_edges(tm);
  const std::vector<std::array<int, 2>>& target_edges = out.target_edges;
  const std::vector<double> te_priority = normalized_priorities(
      edge_feature_measure(tm, target_edges), all_ids(target_edges.size()), false);
  out.target_creation = EdgeTable(target_edges.size());
  for (std::size_t e = 0; e < target_edges.size(); ++e) {
    const auto [a, b] = target_edges[e];
    out.target_creation.set(a, b,
                            std::max({stamp(control.target_edges(te_priority[e])), out.insertion[a],
                                      out.insertion[b]}));
  }
  source_half.get();
  return out;
}

}  // namespace metamorph
